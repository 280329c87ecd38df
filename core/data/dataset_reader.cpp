// Dataset::open: the manifest is parsed once; every array is memory-mapped read-only and
// segments are views into the mappings (dataset.h, dataset_build.h for the layout).
#include <map>
#include <memory>

#include "core/common/json_file.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_known_keys.h"
#include "core/common/mapped_file.h"
#include "core/data/dataset.h"
#include "core/data/dataset_build.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

const char* split_name(Split split) { return split == Split::Train ? "train" : (split == Split::Val ? "val" : "test"); }

namespace fs = std::filesystem;

namespace {

// An array file mapped read-only, of exactly the size the manifest's shape needs.
std::unique_ptr<MappedFile> map_array(const fs::path& path, size_t expected_bytes, const std::string& folder,
                                      const std::string& name) {
  if (!fs::is_regular_file(path)) throw InputError(folder, name, "array file " + path.filename().string() + " is missing");
  auto file = std::make_unique<MappedFile>(path);
  if (file->size() != expected_bytes)
    throw InputError(folder, name,
                     path.filename().string() + " has " + std::to_string(file->size()) +
                         " bytes; the manifest's shape needs " + std::to_string(expected_bytes) +
                         " (truncated or from another build?)");
  return file;
}

size_t dtype_size(const std::string& dtype) {
  if (dtype == "float32" || dtype == "int32") return 4;
  if (dtype == "int64") return 8;
  return 0;
}

class MappedDataset : public Dataset {
 public:
  explicit MappedDataset(const fs::path& folder) {
    const std::string where = folder.string();
    const fs::path manifest_path = folder / "manifest.json";
    if (!fs::exists(manifest_path)) throw InputError(where, "manifest.json", "is missing: not a gesturegen dataset");
    manifest_ = read_json_file(manifest_path);
    const std::string source = manifest_path.string();
    const JsonFields fields(manifest_, source, "");
    check_format(fields, kDatasetFormat, kDatasetFormatVersion);
    // Every key DatasetWriter::finish has written; the ones not read here (source, split, filters,
    // hours, ...) describe the build for people and `gesturegen dataset info`.
    refuse_unknown_keys(manifest_,
                        {"format", "version", "source", "fps", "frame", "skeleton", "segment_frames", "stride",
                         "sample_rate", "audio_samples", "mels", "mel_frames", "text_dims", "text_featuriser", "split",
                         "segments", "splits", "frames", "hours", "filters", "vocabulary", "speakers", "clips", "arrays"},
                        source, "");
    auto expect_int = [&](const char* key, int64_t value) {
      if (fields.required_integer(key, INT64_MIN, INT64_MAX) != value) throw InputError(source, key, "must be " + std::to_string(value));
    };
    expect_int("segment_frames", kSegmentFrames);
    expect_int("mels", kMels);
    expect_int("mel_frames", kSegmentMelFrames);
    expect_int("text_dims", kTextFeatureDims);
    // Bounds that keep every byte size below computed from them far from overflow.
    constexpr int64_t kMaxSegments = int64_t(1) << 32, kMaxSamples = int64_t(1) << 32;
    segments_ = fields.required_integer("segments", 0, kMaxSegments);
    audio_samples_ = int(fields.required_integer("audio_samples", 1, 1 << 24));
    const JsonFields splits = fields.fields("splits");
    for (const char* split : {"train", "val", "test"}) {
      splits.require(split);
      const JsonFields entry = splits.fields(split);
      split_first_.push_back(entry.required_integer("first", 0, kMaxSegments));
      split_size_.push_back(entry.required_integer("segments", 0, kMaxSegments));
      refuse_unknown_keys(splits.object(split), {"first", "segments", "clips", "frames"}, source, splits.field(split));
    }
    splits.refuse_unknown_keys();
    for (const char* key : {"splits", "vocabulary", "speakers", "clips", "arrays"}) fields.require(key);
    for (const auto& word : fields.array("vocabulary")) {
      if (!word.is_string()) throw InputError(source, "vocabulary", "must hold strings only, not " + std::string(word.type_name()));
      vocabulary_.push_back(word.get<std::string>());
    }
    speaker_count_ = static_cast<int>(fields.array("speakers").size());
    const nlohmann::json& clips = fields.array("clips");
    for (size_t c = 0; c < clips.size(); ++c)
      clip_names_.push_back(JsonFields(clips[c], source, "clips[" + std::to_string(c) + "]").required_text("name"));
    for (size_t s = 0; s < 3; ++s)
      if (split_first_[s] < 0 || split_size_[s] < 0 || split_first_[s] + split_size_[s] > segments_)
        throw InputError(source, "splits", "ranges run outside the segments");

    const std::map<std::string, std::pair<std::string, int64_t>> expected = {
        {"poses", {"float32", int64_t(kSegmentFrames) * 27}}, {"log_mel", {"float32", int64_t(kMels) * kSegmentMelFrames}},
        {"text_feature", {"float32", kTextFeatureDims}},      {"word_ids", {"int32", kSegmentFrames}},
        {"speaker", {"int32", 1}},                            {"clip", {"int32", 1}},
        {"first_frame", {"int32", 1}},                        {"audio_offset", {"int64", 1}}};
    const JsonFields arrays = fields.fields("arrays");
    for (const auto& [name, spec] : expected) {
      if (!arrays.has(name)) throw InputError(source, "arrays." + name, "is missing");
      const JsonFields array = arrays.fields(name);
      refuse_unknown_keys(arrays.object(name), {"file", "dtype", "shape"}, source, arrays.field(name));
      if (array.text("dtype", "") != spec.first) throw InputError(source, array.field("dtype"), "must be " + spec.first);
      maps_[name] = map_array(folder / array.text("file", ""),
                              static_cast<size_t>(segments_ * spec.second) * dtype_size(spec.first), where, array.field("file"));
    }
    if (!arrays.has("audio")) throw InputError(source, "arrays.audio", "is missing");
    const JsonFields audio = arrays.fields("audio");
    refuse_unknown_keys(arrays.object("audio"), {"file", "dtype", "shape"}, source, arrays.field("audio"));
    arrays.refuse_unknown_keys();
    const nlohmann::json& shape = audio.array("shape");
    if (shape.size() != 1 || !shape[0].is_number_integer() || shape[0].get<int64_t>() < 0 ||
        shape[0].get<int64_t>() > kMaxSamples * 64)
      throw InputError(source, audio.field("shape"), "must be [samples], a whole number of samples");
    const int64_t audio_total = shape[0].get<int64_t>();
    maps_["audio"] = map_array(folder / audio.text("file", ""), static_cast<size_t>(audio_total) * 4, where, audio.field("file"));
    // Each segment's audio window must lie inside the audio array (checked once, not per batch).
    const int64_t* offsets = maps_["audio_offset"]->as<int64_t>();
    for (int64_t i = 0; i < segments_; ++i)
      if (offsets[i] < 0 || offsets[i] + audio_samples_ > audio_total)
        throw InputError(where, "audio_offset.i64", "segment " + std::to_string(i) + "'s audio runs outside audio.f32");
    poses_ = maps_["poses"]->as<float>();
    mel_ = maps_["log_mel"]->as<float>();
    text_ = maps_["text_feature"]->as<float>();
    words_ = maps_["word_ids"]->as<int32_t>();
    speaker_ = maps_["speaker"]->as<int32_t>();
    clip_ = maps_["clip"]->as<int32_t>();
    first_frame_ = maps_["first_frame"]->as<int32_t>();
    offsets_ = offsets;
    audio_ = maps_["audio"]->as<float>();
  }

  int64_t size(Split split) const override { return split_size_[static_cast<int>(split)]; }

  SegmentView segment(Split split, int64_t index) const override {
    const int s = static_cast<int>(split);
    if (index < 0 || index >= split_size_[s])
      throw std::out_of_range("segment " + std::to_string(index) + " of a split of " + std::to_string(split_size_[s]));
    const int64_t i = split_first_[s] + index;
    return {poses_ + i * kSegmentFrames * 27, mel_ + i * kMels * kSegmentMelFrames, text_ + i * kTextFeatureDims,
            words_ + i * kSegmentFrames,     audio_ + offsets_[i],                 speaker_[i],
            clip_[i],                        first_frame_[i]};
  }
  int audio_samples() const override { return audio_samples_; }
  const std::vector<std::string>& vocabulary() const override { return vocabulary_; }
  const std::vector<std::string>& clip_names() const override { return clip_names_; }
  int speaker_count() const override { return speaker_count_; }
  const nlohmann::json& manifest() const override { return manifest_; }

 private:
  nlohmann::json manifest_;
  int64_t segments_ = 0;
  int audio_samples_ = 0;
  std::vector<int64_t> split_first_, split_size_;
  std::vector<std::string> vocabulary_, clip_names_;
  int speaker_count_ = 0;
  std::map<std::string, std::unique_ptr<MappedFile>> maps_;
  const float *poses_ = nullptr, *mel_ = nullptr, *text_ = nullptr, *audio_ = nullptr;
  const int32_t *words_ = nullptr, *speaker_ = nullptr, *clip_ = nullptr, *first_frame_ = nullptr;
  const int64_t* offsets_ = nullptr;
};

}  // namespace

std::unique_ptr<Dataset> Dataset::open(const fs::path& folder) { return std::make_unique<MappedDataset>(folder); }

}  // namespace gesturegen
