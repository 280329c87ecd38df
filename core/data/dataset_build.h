#pragma once
// Building a training dataset (DESIGN §7, docs/datasets.md) from a source folder
// (dataset_sources.h): clips are split into train/val/test BY CLIP (a seeded shuffle of the
// sorted clip names), cut into 34-frame segments at stride 10, filtered (segment_filters.h), and
// written as manifest.json + raw little-endian arrays (dataset.h reads them memory-mapped):
//   poses.f32        N × 34 × 27   dir-vecs, dataset frame (not mean-subtracted)
//   log_mel.f32      N × 128 × 70  dB ≤ 0, sliced from the clip's log-Mel (log_mel.h rule)
//   text.f32         N × 384       HashedTextFeaturiser of the segment's per-frame words
//   word_ids.i32     N × 34        0 = pad, else vocabulary index
//   speaker.i32, clip.i32, first_frame.i32   N
//   audio_offset.i64 N             first sample of the segment in audio.f32
//   audio.f32        every clip's 16 kHz audio, zero-padded so each segment has 36,267 samples
// Segments are stored train first, then val, then test. The folder is built under a temporary
// name beside the target and renamed at the end, so an interrupted build leaves no dataset.
#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

namespace gesturegen {

constexpr const char* kDatasetFormat = "gesturegen-dataset";
constexpr int kDatasetFormatVersion = 1;

struct DatasetBuildOptions {
  std::filesystem::path source;
  std::filesystem::path out;
  std::string format = "auto";
  double val_fraction = 0.1;
  double test_fraction = 0.1;
  uint64_t seed = 1;
  // (clips done, clips total, clip name), after each clip.
  std::function<void(int, int, const std::string&)> progress;
  // Polled between clips; returning true abandons the build (the temporary folder is removed
  // and BuildInterrupted is thrown).
  std::function<bool()> interrupted;
};

struct BuildInterrupted : std::runtime_error {
  BuildInterrupted() : std::runtime_error("dataset build interrupted; nothing was written") {}
};

// Returns the manifest written. Throws InputError for bad sources or options; an existing
// `out` is replaced only after the new dataset is complete.
nlohmann::json build_dataset(const DatasetBuildOptions& options);

}  // namespace gesturegen
