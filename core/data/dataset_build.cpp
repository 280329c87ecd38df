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

// The arrays of a dataset folder (dataset_build.h), appended to segment by segment.
struct DatasetArrays {
  explicit DatasetArrays(const fs::path& folder)
      : poses(folder, "poses.f32", "float32"), mel(folder, "log_mel.f32", "float32"), text(folder, "text.f32", "float32"),
        word_ids(folder, "word_ids.i32", "int32"), speaker_ids(folder, "speaker.i32", "int32"),
        clip_ids(folder, "clip.i32", "int32"), first_frames(folder, "first_frame.i32", "int32"),
        audio_offsets(folder, "audio_offset.i64", "int64"), audio(folder, "audio.f32", "float32") {}

  void finish() {
    for (ArrayWriter* writer : {&poses, &mel, &text, &word_ids, &speaker_ids, &clip_ids, &first_frames, &audio_offsets, &audio})
      writer->finish();
  }
  // The manifest's "arrays": each file, its dtype and shape for `segments` segments.
  nlohmann::json describe(int64_t segments) const {
    return {{"poses", poses.describe({segments, kSegmentFrames, ted10::kPoseDims})},
            {"log_mel", mel.describe({segments, kMels, kSegmentMelFrames})},
            {"text_feature", text.describe({segments, kTextFeatureDims})},
            {"word_ids", word_ids.describe({segments, kSegmentFrames})},
            {"speaker", speaker_ids.describe({segments})},
            {"clip", clip_ids.describe({segments})},
            {"first_frame", first_frames.describe({segments})},
            {"audio_offset", audio_offsets.describe({segments})},
            {"audio", audio.describe({static_cast<int64_t>(audio.count())})}};
  }

  ArrayWriter poses, mel, text, word_ids, speaker_ids, clip_ids, first_frames, audio_offsets, audio;
};

// What one clip brings to each of its segments.
struct ClipInputs {
  const LoadedClip& clip;
  std::vector<std::string> frame_words;  // one per frame, kPadToken for silence
  LogMelSpectrogram mel;                 // of the whole clip
  int32_t speaker = 0, clip_index = 0;
  int64_t audio_base = 0;                // the clip's first sample in audio.f32
};

// Writes the segments of clip after clip, split after split, and keeps what the manifest says
// of them: the vocabulary and the speakers in order of first use, the filters' counts, an entry
// per clip and per split.
class DatasetWriter {
 public:
  explicit DatasetWriter(const fs::path& folder) : arrays_(folder) {}

  void begin_split() {
    split_first_ = segments_;
    split_clips_ = 0;
    split_frames_ = 0;
  }
  void end_split(Split split) {
    splits_[split_name(split)] = {{"first", split_first_}, {"segments", segments_ - split_first_},
                                  {"clips", split_clips_}, {"frames", split_frames_}};
  }
  void add_clip(const SourceClipRef& ref, const LoadedClip& clip, Split split);
  // Closes the arrays and returns the manifest of everything written.
  nlohmann::json finish(const DatasetBuildOptions& options, const DatasetSource& source);

 private:
  int32_t speaker_index(const std::string& speaker);
  int32_t word_index(const std::string& word);
  // Appends the clip's audio, zero-padded so its last segment's window is whole; returns where it starts.
  int64_t append_padded_audio(const std::vector<float>& samples, int segments);
  void add_segment(const ClipInputs& inputs, int first);

  DatasetArrays arrays_;
  const HashedTextFeaturiser featuriser_{};
  std::vector<std::string> vocabulary_ = {kPadToken};
  std::map<std::string, int> word_id_;
  std::vector<std::string> speakers_;
  std::map<std::string, int> speaker_id_;
  std::map<std::string, int64_t> filter_counts_ = {{"segments", 0}, {"kept", 0}, {"too_few_words", 0},
                                                   {"static", 0}, {"spine_tilted", 0}, {"wrists_frozen", 0}};
  nlohmann::json clip_entries_ = nlohmann::json::array();
  nlohmann::json splits_ = nlohmann::json::object();
  int64_t total_frames_ = 0, segments_ = 0;
  int64_t split_first_ = 0, split_frames_ = 0;
  int split_clips_ = 0;
};

int32_t DatasetWriter::speaker_index(const std::string& speaker) {
  if (!speaker_id_.count(speaker)) {
    speaker_id_[speaker] = static_cast<int>(speakers_.size());
    speakers_.push_back(speaker);
  }
  return speaker_id_[speaker];
}

int32_t DatasetWriter::word_index(const std::string& word) {
  if (word == kPadToken) return 0;
  auto [it, inserted] = word_id_.emplace(word, static_cast<int>(vocabulary_.size()));
  if (inserted) vocabulary_.push_back(word);
  return it->second;
}

int64_t DatasetWriter::append_padded_audio(const std::vector<float>& clip_samples, int segments) {
  const int64_t base = static_cast<int64_t>(arrays_.audio.count());
  std::vector<float> samples = clip_samples;
  if (segments > 0)
    samples.resize(std::max<size_t>(samples.size(),
                                    segment_first_sample((segments - 1) * kSegmentStride) + kSegmentAudioSamples),
                   0.0f);
  arrays_.audio.append(samples.data(), samples.size());
  return base;
}

void DatasetWriter::add_clip(const SourceClipRef& ref, const LoadedClip& clip, Split split) {
  const int frames = static_cast<int>(clip.dir_vecs.rows());
  const int count = segment_count(frames);
  const int32_t speaker = speaker_index(ref.speaker);
  const int32_t clip_index = static_cast<int32_t>(clip_entries_.size());
  const ClipInputs inputs{clip, words_per_frame(clip.transcript, frames, 15.0), log_mel(clip.audio.samples), speaker,
                          clip_index, append_padded_audio(clip.audio.samples, count)};
  int kept = 0;
  for (int s = 0; s < count; ++s) {
    const int first = s * kSegmentStride;
    const SegmentVerdict verdict = judge_segment(clip.dir_vecs, first, clip.transcript);
    ++filter_counts_["segments"];
    ++filter_counts_[segment_verdict_name(verdict)];
    if (verdict != SegmentVerdict::Kept) continue;
    ++kept;
    add_segment(inputs, first);
  }
  clip_entries_.push_back({{"name", ref.name}, {"speaker", speaker}, {"split", split_name(split)},
                           {"frames", frames}, {"segments", count}, {"kept", kept}});
  total_frames_ += frames;
  split_frames_ += frames;
  ++split_clips_;
}

void DatasetWriter::add_segment(const ClipInputs& inputs, int first) {
  const PoseSequence& dir_vecs = inputs.clip.dir_vecs;
  arrays_.poses.append(dir_vecs.row(first).data(), static_cast<size_t>(kSegmentFrames) * ted10::kPoseDims);
  const LogMelSpectrogram slice =
      log_mel_frames_for_segment(inputs.mel, first, static_cast<int>(dir_vecs.rows()), kSegmentFrames, 15.0);
  arrays_.mel.append(slice.values.data(), slice.values.size());
  const std::vector<std::string> words(inputs.frame_words.begin() + first,
                                       inputs.frame_words.begin() + first + kSegmentFrames);
  const TextFeature feature = featuriser_.featurise(words);
  arrays_.text.append(feature.data(), feature.size());
  int32_t ids[kSegmentFrames];
  for (int f = 0; f < kSegmentFrames; ++f) ids[f] = word_index(words[f]);
  arrays_.word_ids.append(ids, kSegmentFrames);
  arrays_.speaker_ids.append(&inputs.speaker, 1);
  arrays_.clip_ids.append(&inputs.clip_index, 1);
  const int32_t first32 = first;
  arrays_.first_frames.append(&first32, 1);
  const int64_t offset = inputs.audio_base + segment_first_sample(first);
  arrays_.audio_offsets.append(&offset, 1);
  ++segments_;
}

nlohmann::json DatasetWriter::finish(const DatasetBuildOptions& options, const DatasetSource& source) {
  arrays_.finish();
  nlohmann::json filters = filter_counts_;
  return {{"format", kDatasetFormat},
          {"version", kDatasetFormatVersion},
          {"source", {{"folder", fs::absolute(options.source).string()}, {"format", source.format}}},
          {"fps", 15},
          {"frame", "dataset"},
          {"skeleton", "ted10"},
          {"segment_frames", kSegmentFrames},
          {"stride", kSegmentStride},
          {"sample_rate", kModelSampleRate},
          {"audio_samples", kSegmentAudioSamples},
          {"mels", kMels},
          {"mel_frames", kSegmentMelFrames},
          {"text_dims", kTextFeatureDims},
          {"text_featuriser", "hashed"},
          {"split", {{"seed", options.seed}, {"val", options.val_fraction}, {"test", options.test_fraction}, {"by", "clip"}}},
          {"segments", segments_},
          {"splits", splits_},
          {"frames", total_frames_},
          {"hours", total_frames_ / 15.0 / 3600.0},
          {"filters", filters},
          {"vocabulary", vocabulary_},
          {"speakers", speakers_},
          {"clips", clip_entries_},
          {"arrays", arrays_.describe(segments_)}};
}

void check_build_options(const DatasetBuildOptions& options) {
  if (!little_endian()) throw std::runtime_error("dataset arrays are little-endian; this machine is not");
  for (double fraction : {options.val_fraction, options.test_fraction})
    if (!(fraction >= 0 && fraction < 1)) throw InputError("--val/--test", "", "fractions must be in [0, 1)");
  if (options.val_fraction + options.test_fraction >= 1) throw InputError("--val/--test", "", "must leave clips for training");
  if (log_mel_frames_per_segment(kSegmentFrames, 15.0) != kSegmentMelFrames)
    throw std::logic_error("log-Mel frames per segment disagree with dataset.h");
}

// Swaps the finished folder in; an older dataset at `out` goes only once the new one is there.
void move_into_place(const fs::path& temp, const fs::path& out) {
  const fs::path old = out.parent_path() / (out.filename().string() + ".old-" + std::to_string(::getpid()));
  if (fs::exists(out)) fs::rename(out, old);
  fs::rename(temp, out);
  fs::remove_all(old);
}

}  // namespace

nlohmann::json build_dataset(const DatasetBuildOptions& options) {
  check_build_options(options);
  const DatasetSource source = find_dataset_source(options.source, options.format);
  const int clip_count = static_cast<int>(source.clips.size());
  const std::vector<Split> clip_split = split_clips(clip_count, options.val_fraction, options.test_fraction, options.seed);

  const fs::path out = fs::absolute(options.out);
  const fs::path temp = out.parent_path() / (out.filename().string() + ".partial-" + std::to_string(::getpid()));
  fs::remove_all(temp);
  fs::create_directories(temp);
  try {
    DatasetWriter writer(temp);
    int done = 0;
    for (Split split : {Split::Train, Split::Val, Split::Test}) {
      writer.begin_split();
      for (int c = 0; c < clip_count; ++c) {
        if (clip_split[c] != split) continue;
        if (options.interrupted && options.interrupted()) throw BuildInterrupted();
        const SourceClipRef& ref = source.clips[c];
        writer.add_clip(ref, load_source_clip(source, ref), split);
        ++done;
        if (options.progress) options.progress(done, clip_count, ref.name);
      }
      writer.end_split(split);
    }
    const nlohmann::json manifest = writer.finish(options, source);
    write_text_atomically(temp / "manifest.json", manifest.dump(1) + "\n");
    move_into_place(temp, out);
    return manifest;
  } catch (...) {
    std::error_code ignored;
    fs::remove_all(temp, ignored);
    throw;
  }
}

}  // namespace gesturegen
