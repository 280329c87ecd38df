#include "core/data/dataset_build.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <unistd.h>

#include "core/audio/log_mel.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/data/dataset.h"
#include "core/data/dataset_sources.h"
#include "core/data/segment_filters.h"
#include "core/data/synthetic_random.h"
#include "core/text/frame_alignment.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

namespace fs = std::filesystem;

namespace {

static_assert(sizeof(float) == 4, "float32 arrays");

bool little_endian() {
  const uint16_t probe = 1;
  return *reinterpret_cast<const uint8_t*>(&probe) == 1;
}


int64_t segment_first_sample(int first_frame) { return std::llround(first_frame * double(kModelSampleRate) / 15.0); }

// One raw array file, appended to as segments come.
class ArrayWriter {
 public:
  ArrayWriter(const fs::path& folder, std::string file, std::string dtype)
      : file_(std::move(file)), dtype_(std::move(dtype)), out_(folder / file_, std::ios::binary) {
    if (!out_) throw std::runtime_error("cannot write " + (folder / file_).string());
  }
  template <typename T>
  void append(const T* values, size_t count) {
    out_.write(reinterpret_cast<const char*>(values), static_cast<std::streamsize>(count * sizeof(T)));
    count_ += count;
  }
  void finish() {
    out_.close();
    if (!out_) throw std::runtime_error("writing " + file_ + " failed (disk full?)");
  }
  nlohmann::json describe(std::vector<int64_t> shape) const { return {{"file", file_}, {"dtype", dtype_}, {"shape", shape}}; }
  size_t count() const { return count_; }

 private:
  std::string file_, dtype_;
  std::ofstream out_;
  size_t count_ = 0;
};

// Clip index → split: a seeded shuffle of the sorted clips; the first ⌊test·n + ½⌋ go to test,
// the next ⌊val·n + ½⌋ to val, the rest (at least one) to train.
std::vector<Split> split_clips(int clips, double val, double test, uint64_t seed) {
  std::vector<int> order(clips);
  for (int i = 0; i < clips; ++i) order[i] = i;
  SyntheticRandom random = SyntheticRandom::stream(seed, 3, 0);
  for (int i = clips - 1; i > 0; --i) std::swap(order[i], order[random.below(i + 1)]);  // Fisher–Yates
  int n_test = static_cast<int>(std::floor(test * clips + 0.5));
  int n_val = static_cast<int>(std::floor(val * clips + 0.5));
  while (n_test + n_val >= clips && (n_test > 0 || n_val > 0)) (n_val >= n_test ? n_val : n_test)--;
  std::vector<Split> split(clips, Split::Train);
  for (int i = 0; i < n_test; ++i) split[order[i]] = Split::Test;
  for (int i = n_test; i < n_test + n_val; ++i) split[order[i]] = Split::Val;
  return split;
}

}  // namespace

nlohmann::json build_dataset(const DatasetBuildOptions& options) {
  if (!little_endian()) throw std::runtime_error("dataset arrays are little-endian; this machine is not");
  for (double fraction : {options.val_fraction, options.test_fraction})
    if (!(fraction >= 0 && fraction < 1)) throw InputError("--val/--test", "", "fractions must be in [0, 1)");
  if (options.val_fraction + options.test_fraction >= 1) throw InputError("--val/--test", "", "must leave clips for training");
  const DatasetSource source = find_dataset_source(options.source, options.format);
  const int clip_count = static_cast<int>(source.clips.size());
  const std::vector<Split> clip_split = split_clips(clip_count, options.val_fraction, options.test_fraction, options.seed);

  const fs::path out = fs::absolute(options.out);
  const fs::path temp = out.parent_path() / (out.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(temp);
  fs::create_directories(temp);
  try {
    ArrayWriter poses(temp, "poses.f32", "float32"), mel(temp, "log_mel.f32", "float32"),
        text(temp, "text.f32", "float32"), word_ids(temp, "word_ids.i32", "int32"), speaker_ids(temp, "speaker.i32", "int32"),
        clip_ids(temp, "clip.i32", "int32"), first_frames(temp, "first_frame.i32", "int32"),
        audio_offsets(temp, "audio_offset.i64", "int64"), audio(temp, "audio.f32", "float32");
    const int audio_per_segment = kSegmentAudioSamples;
    const int mel_frames = log_mel_frames_per_segment(kSegmentFrames, 15.0);
    if (mel_frames != kSegmentMelFrames) throw std::logic_error("log-Mel frames per segment disagree with dataset.h");
    const HashedTextFeaturiser featuriser;

    std::vector<std::string> vocabulary = {kPadToken};
    std::map<std::string, int> word_id;
    std::vector<std::string> speakers;
    std::map<std::string, int> speaker_id;
    std::map<std::string, int64_t> filter_counts = {{"segments", 0}, {"kept", 0}, {"too_few_words", 0},
                                                    {"static", 0}, {"spine_tilted", 0}, {"wrists_frozen", 0}};
    nlohmann::json clip_entries = nlohmann::json::array();
    nlohmann::json splits = nlohmann::json::object();
    int64_t total_frames = 0, segments = 0;
    int done = 0;
    for (Split split : {Split::Train, Split::Val, Split::Test}) {
      const int64_t split_first = segments;
      int split_clips_count = 0;
      int64_t split_frames = 0;
      for (int c = 0; c < clip_count; ++c) {
        if (clip_split[c] != split) continue;
        if (options.interrupted && options.interrupted()) throw BuildInterrupted();
        const SourceClipRef& ref = source.clips[c];
        const LoadedClip clip = load_source_clip(source, ref);
        const int frames = static_cast<int>(clip.dir_vecs.rows());
        if (!speaker_id.count(ref.speaker)) {
          speaker_id[ref.speaker] = static_cast<int>(speakers.size());
          speakers.push_back(ref.speaker);
        }
        const int32_t speaker = speaker_id[ref.speaker];
        const int32_t clip_index = static_cast<int32_t>(clip_entries.size());
        const std::vector<std::string> frame_words = words_per_frame(clip.transcript, frames, 15.0);
        const LogMelSpectrogram clip_mel = log_mel(clip.audio.samples);

        // The clip's audio, padded so the last segment's window is whole.
        const int64_t audio_base = static_cast<int64_t>(audio.count());
        const int count = segment_count(frames);
        std::vector<float> samples = clip.audio.samples;
        if (count > 0)
          samples.resize(std::max<size_t>(samples.size(), segment_first_sample((count - 1) * kSegmentStride) + audio_per_segment), 0.0f);
        audio.append(samples.data(), samples.size());

        int kept = 0;
        for (int s = 0; s < count; ++s) {
          const int first = s * kSegmentStride;
          const SegmentVerdict verdict = judge_segment(clip.dir_vecs, first, clip.transcript);
          ++filter_counts["segments"];
          ++filter_counts[segment_verdict_name(verdict)];
          if (verdict != SegmentVerdict::Kept) continue;
          ++kept;
          poses.append(clip.dir_vecs.row(first).data(), static_cast<size_t>(kSegmentFrames) * ted10::kPoseDims);
          const LogMelSpectrogram slice = log_mel_frames_for_segment(clip_mel, first, frames, kSegmentFrames, 15.0);
          mel.append(slice.values.data(), slice.values.size());
          const std::vector<std::string> words(frame_words.begin() + first, frame_words.begin() + first + kSegmentFrames);
          const TextFeature feature = featuriser.featurise(words);
          text.append(feature.data(), feature.size());
          int32_t ids[kSegmentFrames];
          for (int f = 0; f < kSegmentFrames; ++f) {
            if (words[f] == kPadToken) {
              ids[f] = 0;
              continue;
            }
            auto [it, inserted] = word_id.emplace(words[f], static_cast<int>(vocabulary.size()));
            if (inserted) vocabulary.push_back(words[f]);
            ids[f] = it->second;
          }
          word_ids.append(ids, kSegmentFrames);
          speaker_ids.append(&speaker, 1);
          clip_ids.append(&clip_index, 1);
          const int32_t first32 = first;
          first_frames.append(&first32, 1);
          const int64_t offset = audio_base + segment_first_sample(first);
          audio_offsets.append(&offset, 1);
          ++segments;
        }
        clip_entries.push_back({{"name", ref.name}, {"speaker", speaker}, {"split", split_name(split)},
                                {"frames", frames}, {"segments", count}, {"kept", kept}});
        total_frames += frames;
        split_frames += frames;
        ++split_clips_count;
        ++done;
        if (options.progress) options.progress(done, clip_count, ref.name);
      }
      splits[split_name(split)] = {{"first", split_first}, {"segments", segments - split_first},
                                   {"clips", split_clips_count}, {"frames", split_frames}};
    }
    for (ArrayWriter* writer : {&poses, &mel, &text, &word_ids, &speaker_ids, &clip_ids, &first_frames, &audio_offsets, &audio})
      writer->finish();

    nlohmann::json filters = filter_counts;
    const nlohmann::json manifest = {
        {"format", kDatasetFormat},
        {"version", kDatasetFormatVersion},
        {"source", {{"folder", fs::absolute(options.source).string()}, {"format", source.format}}},
        {"fps", 15},
        {"frame", "dataset"},
        {"skeleton", "ted10"},
        {"segment_frames", kSegmentFrames},
        {"stride", kSegmentStride},
        {"sample_rate", kModelSampleRate},
        {"audio_samples", audio_per_segment},
        {"mels", kMels},
        {"mel_frames", kSegmentMelFrames},
        {"text_dims", kTextFeatureDims},
        {"text_featuriser", "hashed"},
        {"split", {{"seed", options.seed}, {"val", options.val_fraction}, {"test", options.test_fraction}, {"by", "clip"}}},
        {"segments", segments},
        {"splits", splits},
        {"frames", total_frames},
        {"hours", total_frames / 15.0 / 3600.0},
        {"filters", filters},
        {"vocabulary", vocabulary},
        {"speakers", speakers},
        {"clips", clip_entries},
        {"arrays",
         {{"poses", poses.describe({segments, kSegmentFrames, ted10::kPoseDims})},
          {"log_mel", mel.describe({segments, kMels, kSegmentMelFrames})},
          {"text_feature", text.describe({segments, kTextFeatureDims})},
          {"word_ids", word_ids.describe({segments, kSegmentFrames})},
          {"speaker", speaker_ids.describe({segments})},
          {"clip", clip_ids.describe({segments})},
          {"first_frame", first_frames.describe({segments})},
          {"audio_offset", audio_offsets.describe({segments})},
          {"audio", audio.describe({static_cast<int64_t>(audio.count())})}}}};
    write_text_atomically(temp / "manifest.json", manifest.dump(1) + "\n");

    // Swap the finished folder in; an older dataset at `out` goes only once the new one is there.
    const fs::path old = out.parent_path() / (out.filename().string() + ".old-" + std::to_string(::getpid()));
    if (fs::exists(out)) fs::rename(out, old);
    fs::rename(temp, out);
    fs::remove_all(old);
    return manifest;
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(temp, ignored);
    throw;
  }
}

}  // namespace gesturegen
