#include "core/gesture_dictionary/entry_motion.h"

#include <cmath>

#include "core/common/input_error.h"
#include "core/data/bvh_import.h"
#include "core/data/clip.h"
#include "core/gesture_dictionary/gesture_dictionary.h"
#include "core/metrics/semantic_error.h"
#include "core/skeleton/coordinate_frame.h"

namespace gesturegen {

namespace {

bool ends_with(const std::string& text, const std::string& ending) {
  return text.size() >= ending.size() && text.compare(text.size() - ending.size(), ending.size(), ending) == 0;
}

int parse_whole(const std::string& text, const std::string& who, const std::string& whole) {
  size_t used = 0;
  int value = 0;
  try {
    value = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size())
    throw InputError(who, "", "\"" + whole + "\" is not FIRST:END, two whole frame numbers (END exclusive)");
  return value;
}

// Cuts frames [begin, end) of motion at 15 fps, the stroke given as a frame of the same motion.
EntryMotion cut(const PoseSequence& motion, int begin, int end, std::optional<int> stroke, const std::string& who) {
  if (end - begin < kMinEntryFrames)
    throw InputError(who, "--frames", "covers " + std::to_string(end - begin) + " frames at 15 fps; an entry needs at least " +
                                          std::to_string(kMinEntryFrames));
  EntryMotion out;
  out.dir_vecs = motion.middleRows(begin, end - begin);
  out.stroke = stroke ? *stroke - begin : default_stroke(out.dir_vecs);
  return out;
}

void check_range(const std::optional<FrameRange>& frames, int count, const std::string& who, const std::string& unit) {
  if (frames && (frames->begin < 0 || frames->end > count))
    throw InputError(who, "--frames",
                     std::to_string(frames->begin) + ":" + std::to_string(frames->end) + " lies outside the motion's " +
                         std::to_string(count) + " frames" + unit);
}

void check_stroke(const std::optional<int>& stroke, FrameRange range, const std::string& who) {
  if (stroke && (*stroke < range.begin || *stroke >= range.end))
    throw InputError(who, "--stroke",
                     "frame " + std::to_string(*stroke) + " lies outside the range " + std::to_string(range.begin) + ":" +
                         std::to_string(range.end));
}

}  // namespace

FrameRange parse_frame_range(const std::string& text, const std::string& who) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos)
    throw InputError(who, "", "\"" + text + "\" is not FIRST:END, two whole frame numbers (END exclusive)");
  const FrameRange range{parse_whole(text.substr(0, colon), who, text), parse_whole(text.substr(colon + 1), who, text)};
  if (range.end <= range.begin) throw InputError(who, "", "\"" + text + "\" ends before it begins (END is exclusive)");
  return range;
}

int default_stroke(const PoseSequence& dir_vecs) {
  int best = 0;
  double farthest = -1;
  const PoseFrame first = dir_vecs.row(0);
  for (Eigen::Index f = 0; f < dir_vecs.rows(); ++f) {
    const double d = arm_angle_deg(first, PoseFrame(dir_vecs.row(f)));
    if (d > farthest + 1e-9) {
      farthest = d;
      best = int(f);
    }
  }
  return best;
}

EntryMotion entry_motion_from_dir_vecs(PoseSequence dir_vecs, const EntryMotionRequest& request, nlohmann::json source,
                                       const std::string& who) {
  if (dir_vecs.rows() == 0) throw InputError(who, "dir_vecs", "has no frames");
  validate_dir_vecs(dir_vecs, who);
  const int count = int(dir_vecs.rows());
  check_range(request.frames, count, who, " (at 15 fps)");
  const FrameRange range = request.frames.value_or(FrameRange{0, count});
  check_stroke(request.stroke, range, who);
  EntryMotion out = cut(dir_vecs, range.begin, range.end, request.stroke, who);
  source["frames"] = {range.begin, range.end};
  source["stroke"] = range.begin + out.stroke;
  source["fps"] = kDictionaryFps;
  out.source = std::move(source);
  return out;
}

EntryMotion entry_motion_from_file(const std::filesystem::path& path, const EntryMotionRequest& request) {
  const std::string who = path.string();
  const std::string file = std::filesystem::absolute(path).lexically_normal().string();
  if (!ends_with(path.string(), ".bvh") && !ends_with(path.string(), ".BVH")) {
    if (request.bone_map) throw InputError(who, "--bonemap", "applies to a BVH file only; this is a clip");
    const Clip clip = read_clip(path);
    if (std::abs(clip.fps - kDictionaryFps) > 1e-6)
      throw InputError(who, "fps", "is " + std::to_string(clip.fps) +
                                       "; dictionary entries are 15 fps clips (gesturegen import-bvh --fps 15 makes one)");
    return entry_motion_from_dir_vecs(convert_frame(clip.dir_vecs, clip.frame, CoordinateFrame::Dataset), request,
                                      {{"file", file}, {"kind", "clip"}}, who);
  }
  const BvhMotion motion = read_bvh(path);
  check_range(request.frames, motion.frame_count(), who, " (BVH frames, " + std::to_string(motion.fps()) + " fps)");
  const FrameRange range = request.frames.value_or(FrameRange{0, motion.frame_count()});
  check_stroke(request.stroke, range, who);
  BvhImportOptions options;
  options.fps = kDictionaryFps;
  options.bone_map = request.bone_map;
  BvhImport imported;
  try {
    imported = import_bvh(motion, options, who);
  } catch (const InputError& error) {
    // A mapping the file does not fit is the bone map's fault: name the option.
    if (request.bone_map) throw InputError(who, "--bonemap " + request.bone_map_source, error.problem());
    throw;
  }
  // BVH frame f is at f · frame_time; 15-fps frame k at k / 15. The range keeps the frames whose
  // time lies in [begin, end) of the BVH's; the stroke is the 15-fps frame nearest its time.
  const double to_15 = motion.frame_time_s * kDictionaryFps;
  const int imported_count = int(imported.clip.dir_vecs.rows());
  const int begin = std::min(imported_count, int(std::ceil(range.begin * to_15 - 1e-6)));
  const int end = std::min(imported_count, int(std::ceil(range.end * to_15 - 1e-6)));
  std::optional<int> stroke;
  if (request.stroke) stroke = std::clamp(int(std::lround(*request.stroke * to_15)), begin, std::max(begin, end - 1));
  EntryMotion out = cut(imported.clip.dir_vecs, begin, end, stroke, who);
  out.source = {{"file", file}, {"kind", "bvh"}, {"frames", {range.begin, range.end}}, {"fps", motion.fps()},
                {"stroke", request.stroke ? nlohmann::json(*request.stroke) : nlohmann::json(nullptr)}};
  if (request.bone_map) out.source["bone_map"] = request.bone_map_source;
  return out;
}

}  // namespace gesturegen
