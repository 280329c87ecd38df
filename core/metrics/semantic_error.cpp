#include "core/metrics/semantic_error.h"

#include <algorithm>
#include <cmath>

#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/metrics/vector_angle.h"

namespace gesturegen {

namespace {

Eigen::Vector3d bone_of(const PoseFrame& frame, int bone) {
  return Eigen::Vector3d(frame[3 * bone], frame[3 * bone + 1], frame[3 * bone + 2]);
}

// A time of the gesture phrase, as a frame index clamped to [-1, frames] before any cast to int.
int frame_at(double seconds, double fps, int frames, bool round_up) {
  const double frame = round_up ? std::ceil(seconds * fps - 1e-9) : std::floor(seconds * fps + 1e-9);
  return int(std::clamp(frame, -1.0, double(frames)));
}

}  // namespace

std::vector<HoldWindow> hold_windows(const nlohmann::json& provenance, int frames, double fps,
                                     const std::string& source) {
  std::vector<HoldWindow> windows;
  if (!provenance.is_object() || !provenance.contains("gestures")) return windows;
  const nlohmann::json& gestures = provenance["gestures"];
  if (!gestures.is_array()) throw InputError(source, "provenance.gestures", "must be an array of gesture phrases");
  for (size_t i = 0; i < gestures.size(); ++i) {
    const JsonFields g(gestures[i], source, "provenance.gestures[" + std::to_string(i) + "]");
    const std::string gesture = g.text("gesture", "");
    if (gesture.empty()) throw InputError(source, g.field("gesture"), "must be the gesture's class name");
    if (gesture == "beat") continue;
    const std::string arms = g.text("arms", "both");
    if (arms != "left" && arms != "right" && arms != "both")
      throw InputError(source, g.field("arms"), "is '" + arms + "'; use left, right or both");
    const double start = g.required_number("stroke_end"), end = g.required_number("hold_end");
    if (end < start) throw InputError(source, g.field("hold_end"), "is before stroke_end");
    HoldWindow w;
    w.gesture = gesture;
    w.one_handed = arms != "both";
    w.first_frame = std::max(0, frame_at(start, fps, frames, true));
    w.last_frame = std::min(frames - 1, frame_at(end, fps, frames, false));
    if (w.first_frame <= w.last_frame) windows.push_back(w);
  }
  return windows;
}

double arm_angle_deg(const PoseFrame& a, const PoseFrame& b) {
  double sum = 0;
  // A zero vector has no direction: as far as orthogonal.
  for (int bone : ted10::kArmBones) sum += angle_between_deg(bone_of(a, bone), bone_of(b, bone), 90.0);
  return sum / 4.0;
}

PoseFrame mirrored(const PoseFrame& frame) {
  // Bones 0–2 (spine, neck→nose, nose→head) stay; 3–5 (left) and 6–8 (right) swap.
  static const int partner[ted10::kBoneCount] = {0, 1, 2, 6, 7, 8, 3, 4, 5};
  PoseFrame out;
  for (int bone = 0; bone < ted10::kBoneCount; ++bone) {
    const int from = partner[bone];
    out[3 * bone] = -frame[3 * from];
    out[3 * bone + 1] = frame[3 * from + 1];
    out[3 * bone + 2] = frame[3 * from + 2];
  }
  return out;
}

SemanticErrorAccumulator::SemanticErrorAccumulator(const PoseFrame& still_pose) : still_(still_pose) {}

void SemanticErrorAccumulator::add(const PoseSequence& generated, const PoseSequence& truth,
                                   const std::vector<HoldWindow>& windows, int offset, int first_scored) {
  if (generated.rows() != truth.rows())
    throw InputError("generated", "frames",
                     std::to_string(generated.rows()) + " frames against " + std::to_string(truth.rows()) +
                         " in the ground truth; lengths must be equal");
  const int first = offset + first_scored, end = offset + int(truth.rows());
  for (const HoldWindow& w : windows) {
    const int a = std::max(w.first_frame, first), b = std::min(w.last_frame, end - 1);
    if (a > b) continue;
    double direct = 0, mirror = 0, still = 0, still_mirror = 0;
    for (int f = a; f <= b; ++f) {
      const PoseFrame g = generated.row(f - offset), t = truth.row(f - offset);
      direct += arm_angle_deg(g, t);
      still += arm_angle_deg(still_, t);
      if (w.one_handed) {
        const PoseFrame m = mirrored(t);
        mirror += arm_angle_deg(g, m);
        still_mirror += arm_angle_deg(still_, m);
      }
    }
    const int n = b - a + 1;
    // Either hand may make a one-handed gesture: the better of the two readings counts, for
    // the model and for the still pose alike.
    const double error = (w.one_handed ? std::min(direct, mirror) : direct) / n;
    const double still_error = (w.one_handed ? std::min(still, still_mirror) : still) / n;
    for (SemanticClassError* c : {&report_.overall, &report_.classes[w.gesture]}) {
      c->windows += 1;
      c->frames += n;
      c->error_deg += error;
      c->still_error_deg += still_error;
    }
  }
}

SemanticErrorReport SemanticErrorAccumulator::report() const {
  SemanticErrorReport out = report_;
  auto divide = [](SemanticClassError& c) {
    if (c.windows) c.error_deg /= c.windows, c.still_error_deg /= c.windows;
  };
  divide(out.overall);
  for (auto& [name, c] : out.classes) divide(c);
  return out;
}

namespace {
nlohmann::json class_json(const SemanticClassError& c) {
  return {{"error_deg", c.error_deg}, {"mean_pose_error_deg", c.still_error_deg}, {"ratio", c.ratio()},
          {"windows", c.windows}, {"frames", c.frames}};
}
}  // namespace

nlohmann::json to_json(const SemanticErrorReport& report) {
  nlohmann::json out = class_json(report.overall);
  nlohmann::json classes = nlohmann::json::object();
  for (const auto& [name, c] : report.classes) classes[name] = class_json(c);
  out["classes"] = classes;
  return out;
}

PoseFrame mean_pose_of(const std::vector<const PoseSequence*>& sequences) {
  Eigen::Matrix<double, 1, ted10::kPoseDims> sum = Eigen::Matrix<double, 1, ted10::kPoseDims>::Zero();
  for (const PoseSequence* s : sequences) sum += s->cast<double>().colwise().sum();
  PoseFrame out;
  for (int bone = 0; bone < ted10::kBoneCount; ++bone) {
    Eigen::Vector3d v = sum.segment<3>(3 * bone).transpose();
    if (v.norm() > 0) v.normalize();
    for (int c = 0; c < 3; ++c) out[3 * bone + c] = float(v[c]);
  }
  return out;
}

}  // namespace gesturegen
