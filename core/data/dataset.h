#pragma once
// A training dataset on disk (DESIGN §7): a folder with manifest.json
// (assets_schema/dataset_manifest.schema.json) and memory-mapped little-endian arrays, one
// record per 34-frame segment. Reading a batch parses no text and copies nothing it need not:
// every accessor returns a pointer into the mapped file.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace gesturegen {

constexpr int kSegmentFrames = 34;     // l_seg at 15 fps
constexpr int kSegmentMelFrames = 70;  // log-Mel frames per segment (hop 512 at 16 kHz)
constexpr int kMels = 128;
constexpr int kSegmentAudioSamples = 36267;  // raw 16 kHz samples per segment: ceil(34 / 15 s × 16,000)

enum class Split { Train = 0, Val = 1, Test = 2 };
const char* split_name(Split split);  // "train" | "val" | "test", as in the manifest

// One segment, viewed in place. Poses are ted10 direction vectors in the dataset frame
// (up −y), NOT mean-subtracted; times are frames at 15 fps.
struct SegmentView {
  const float* poses;         // kSegmentFrames × 27
  const float* log_mel;       // kMels × kSegmentMelFrames, row-major (mel-major), dB ≤ 0
  const float* text_feature;  // 384 (HashedTextFeaturiser of the segment's words)
  const int32_t* word_ids;    // kSegmentFrames; 0 = pad, else index into vocabulary()
  const float* audio;         // raw 16 kHz samples covering the segment (audio_samples() long)
  int32_t speaker;
  int32_t clip;               // index into clip_names()
  int32_t first_frame;        // the segment's first frame within its clip
};

class Dataset {
 public:
  // Throws InputError naming the folder and the file/field for a missing or inconsistent dataset.
  static std::unique_ptr<Dataset> open(const std::filesystem::path& folder);
  virtual ~Dataset() = default;

  virtual int64_t size(Split split) const = 0;
  virtual SegmentView segment(Split split, int64_t index) const = 0;
  virtual int audio_samples() const = 0;                   // samples per segment (36,267 at 16 kHz)
  virtual const std::vector<std::string>& vocabulary() const = 0;  // word id → word; id 0 = pad
  virtual const std::vector<std::string>& clip_names() const = 0;
  virtual int speaker_count() const = 0;
  virtual const nlohmann::json& manifest() const = 0;
};

}  // namespace gesturegen
