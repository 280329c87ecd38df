#include "core/data/dataset_sources.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "core/common/json_fields.h"
#include "core/common/json_known_keys.h"
#include "core/common/json_file.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/data/bvh_import.h"
#include "core/data/clip.h"
#include "core/text/transcript_io.h"

namespace gesturegen {

namespace fs = std::filesystem;

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}


// Transcript beside a WAV: STEM.TextGrid, else STEM.json (which is not a clip).
std::optional<fs::path> transcript_for(const fs::path& folder, const std::string& stem) {
  for (const char* extension : {".TextGrid", ".textgrid", ".json"})
    if (fs::exists(folder / (stem + extension))) return folder / (stem + extension);
  return std::nullopt;
}

// Every WAV needs a transcript: a WAV alone cannot make a training segment's text.
void check_every_wav_has_a_transcript(const fs::path& folder) {
  for (const auto& entry : fs::directory_iterator(folder)) {
    const std::string file = entry.path().filename().string();
    if (!ends_with(file, ".wav") && !ends_with(file, ".WAV")) continue;
    const std::string stem = entry.path().stem().string();
    if (!transcript_for(folder, stem))
      throw InputError(entry.path().string(), "", "has no transcript beside it (" + stem + ".TextGrid or " + stem + ".json)");
  }
}

// The clip list of an index file (corpus.json / ted_export.json): {"clips": [{"name", "speaker"}]}.
// `known_keys`: every top-level key the format's writer has written.
std::vector<SourceClipRef> clips_of_index(const fs::path& index_path, const char* expected_format,
                                          const std::set<std::string>& known_keys) {
  const nlohmann::json index = read_json_file(index_path);
  check_format(JsonFields(index, index_path.string(), ""), expected_format, 1);
  refuse_unknown_keys(index, known_keys, index_path.string(), "");
  if (!index.contains("clips") || !index["clips"].is_array())
    throw InputError(index_path.string(), "clips", "must be a list of {\"name\", \"speaker\"}");
  std::vector<SourceClipRef> clips;
  for (size_t i = 0; i < index["clips"].size(); ++i) {
    const nlohmann::json& entry = index["clips"][i];
    const std::string field = "clips[" + std::to_string(i) + "]";
    if (!entry.is_object() || !entry.contains("name") || !entry["name"].is_string())
      throw InputError(index_path.string(), field, "must have a \"name\" string");
    refuse_unknown_keys(entry, {"name", "speaker"}, index_path.string(), field);
    const nlohmann::json speaker = entry.contains("speaker") ? entry["speaker"] : nlohmann::json("unknown");
    clips.push_back({entry["name"].get<std::string>(),
                     speaker.is_string() ? speaker.get<std::string>() : speaker.dump()});
  }
  return clips;
}

std::vector<SourceClipRef> bvh_clips(const fs::path& folder) {
  std::map<std::string, std::string> speakers;
  if (fs::exists(folder / "speakers.json")) {
    const nlohmann::json table = read_json_file(folder / "speakers.json");
    if (!table.is_object()) throw InputError((folder / "speakers.json").string(), "", "must map file stems to speaker names");
    for (const auto& [stem, who] : table.items()) speakers[stem] = who.is_string() ? who.get<std::string>() : who.dump();
  }
  std::vector<SourceClipRef> clips;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.path().extension() != ".bvh") continue;
    const std::string stem = entry.path().stem().string();
    const auto it = speakers.find(stem);
    clips.push_back({stem, it != speakers.end() ? it->second : stem.substr(0, stem.find('_'))});
  }
  return clips;
}

}  // namespace

DatasetSource find_dataset_source(const fs::path& folder, const std::string& format) {
  if (!fs::is_directory(folder)) throw InputError(folder.string(), "", "is not a folder");
  DatasetSource source;
  source.folder = folder;
  source.format = format;
  if (format == "auto") {
    bool any_bvh = false;
    for (const auto& entry : fs::directory_iterator(folder)) any_bvh = any_bvh || entry.path().extension() == ".bvh";
    if (fs::exists(folder / "corpus.json")) source.format = "synth";
    else if (fs::exists(folder / "ted_export.json")) source.format = "ted-export";
    else if (any_bvh) source.format = "bvh-wav";
    else
      throw InputError(folder.string(), "", "is none of the dataset source forms (no corpus.json, ted_export.json or .bvh files)");
  }
  // corpus.json as write_synthetic_corpus writes it; ted_export.json as scripts/export_ted.py does.
  if (source.format == "synth")
    source.clips = clips_of_index(folder / "corpus.json", "gesturegen-synthetic-corpus",
                                  {"format", "version", "seed", "words", "clips", "speakers"});
  else if (source.format == "ted-export")
    source.clips = clips_of_index(folder / "ted_export.json", "gesturegen-ted-export", {"format", "version", "clips"});
  else if (source.format == "bvh-wav") source.clips = bvh_clips(folder);
  else throw InputError("--format", "", "must be auto, synth, bvh-wav or ted-export, not \"" + format + "\"");
  check_every_wav_has_a_transcript(folder);
  std::sort(source.clips.begin(), source.clips.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::set<std::string> names;
  for (const SourceClipRef& clip : source.clips) {
    if (!names.insert(clip.name).second) throw InputError(folder.string(), clip.name, "is listed twice");
    if (!fs::exists(folder / (clip.name + ".wav")))
      throw InputError((folder / clip.name).string(), "", "has motion but no " + clip.name + ".wav");
  }
  if (source.clips.empty()) throw InputError(folder.string(), "", "has no clips");
  return source;
}

LoadedClip load_source_clip(const DatasetSource& source, const SourceClipRef& ref) {
  const fs::path stem = source.folder / ref.name;
  LoadedClip loaded;
  std::string motion_file;
  if (source.format == "bvh-wav") {
    motion_file = stem.string() + ".bvh";
    BvhImportOptions options;
    if (fs::exists(source.folder / "bonemap.json")) options.bone_map = read_bone_map(source.folder / "bonemap.json");
    loaded.dir_vecs = import_bvh_file(motion_file, options).clip.dir_vecs;
  } else {
    motion_file = stem.string() + ".clip.json";
    const Clip clip = read_clip(motion_file);
    if (std::abs(clip.fps - 15.0) > 1e-9)
      throw InputError(motion_file, "fps", "is " + std::to_string(clip.fps) + "; dataset clips must be at 15 fps");
    loaded.dir_vecs = convert_frame(clip.dir_vecs, clip.frame, CoordinateFrame::Dataset);
  }
  const fs::path wav = stem.string() + ".wav";
  loaded.audio = load_audio(wav);
  const auto transcript_path = transcript_for(source.folder, ref.name);
  if (!transcript_path) throw InputError(wav.string(), "", "has no transcript beside it");
  const TranscriptFile transcript = read_transcript(*transcript_path);
  if (!transcript.has_times())
    throw InputError(transcript_path->string(), "", "has no word times; a dataset needs a timed transcript");
  check_transcript_within(transcript.words, loaded.audio.duration_s(), transcript_path->string());
  loaded.transcript = transcript.words;

  const double motion_s = loaded.dir_vecs.rows() / 15.0, audio_s = loaded.audio.duration_s();
  if (std::abs(motion_s - audio_s) > kMaxLengthMismatchS)
    throw InputError(motion_file, "",
                     "lasts " + std::to_string(motion_s) + " s but " + wav.filename().string() + " lasts " +
                         std::to_string(audio_s) + " s; motion and audio must be the same length (±" +
                         std::to_string(kMaxLengthMismatchS) + " s)");
  return loaded;
}

}  // namespace gesturegen
