#include "core/runtime/runtime_long_form.h"

#include <cmath>

#include "core/audio/audio_io.h"
#include "core/audio/log_mel.h"
#include "core/data/dataset.h"
#include "core/gesture_memory/gesture_track.h"
#include "core/runtime/generation_units.h"
#include "core/runtime/retrieved_motion.h"
#include "core/runtime/word_features.h"
#include "core/skeleton/normalisation.h"
#include "core/skeleton/ted10.h"
#include "core/text/word_token.h"

namespace gesturegen::runtime {

namespace {

// Every unit's 70 log-Mel frames, as the dataset builder slices a segment: 128 × (units · 70).
Sequences unit_log_mels(const std::vector<float>& samples, const UnitPlan& plan) {
  const LogMelSpectrogram clip = log_mel(samples);
  Sequences mel{Matrix(kMels, int64_t(plan.units) * kSegmentMelFrames), plan.units, kSegmentMelFrames};
  for (int u = 0; u < plan.units; ++u) {
    const LogMelSpectrogram unit =
        log_mel_frames_for_segment(clip, u * kGenerationStride, plan.covered_frames, kSegmentFrames, 15.0);
    // mels × frames row-major: frame-contiguous rows, the transpose of a column per frame.
    mel.sample(u) = Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
        unit.values.data(), kMels, kSegmentMelFrames);
  }
  return mel;
}

std::vector<int64_t> unit_word_tokens(const UnitPlan& plan) {
  std::vector<int64_t> tokens;
  for (const auto& unit : plan.words)
    for (const auto& word : unit) tokens.push_back(word_token(word));
  return tokens;
}

// Frames [first, first + count) of every sample.
Sequences frame_window(const Sequences& x, int64_t first, int64_t count) {
  Sequences window{Matrix(x.channels(), x.batch * count), x.batch, count};
  for (int64_t b = 0; b < x.batch; ++b) window.sample(b) = x.sample(b).middleCols(first, count);
  return window;
}

Sequences one_sample(const Sequences& x, int64_t b) { return {x.sample(b), 1, x.frames}; }

// The gesture track over the frames the units cover, each unit its 34 frames: 28 × (units · 34).
Sequences unit_gesture_track(const GestureMemoryEntries& entries, const std::vector<float>& samples, const Transcript& words,
                             const TextFeaturiser& featuriser, const GestureMemoryInput& memory, const UnitPlan& plan) {
  std::vector<SpokenWord> spoken = spoken_words_of(samples.size(), words);
  std::vector<std::vector<int64_t>> lists;
  if (memory.entries) {
    lists = *memory.entries;
  } else {
    const std::vector<SpokenGesture> gestures = entries.retrieve(spoken, featuriser);
    for (const SpokenGesture& g : gestures) {
      auto& list = lists.emplace_back();
      for (const RetrievedEntry& e : g.entries) list.push_back(e.entry);
    }
  }
  const std::vector<float> track = entries.track(spoken, lists, plan.covered_frames, memory.strength);
  const Eigen::Map<const Matrix> frames(track.data(), kGestureTrackDims, plan.covered_frames);
  Sequences out{Matrix(kGestureTrackDims, int64_t(plan.units) * kSegmentFrames), plan.units, kSegmentFrames};
  for (int u = 0; u < plan.units; ++u) out.sample(u) = frames.middleCols(u * kGenerationStride, kSegmentFrames);
  return out;
}

// A baseline reads the seed everywhere, so each unit runs whole after the one before, its seed
// the last seed_frames frames of that unit's poses.
std::vector<PoseSequence> baseline_units(const BaselineNetwork& baseline, const ModelConfig& config,
                                         const std::vector<float>& covering, const Sequences& log_mel_db,
                                         const std::vector<TextFeature>& text_features, const UnitPlan& plan) {
  const int64_t seed_frames = config.generator.seed_frames;
  const std::vector<int64_t> tokens = unit_word_tokens(plan);
  std::vector<PoseSequence> outputs;
  Sequences previous;
  for (int u = 0; u < plan.units; ++u) {
    SegmentBatch unit;
    unit.batch = 1;
    unit.log_mel = one_sample(log_mel_db, u);
    unit.text_feature = Eigen::Map<const Matrix>(text_features[size_t(u)].data(), kTextFeatureDims, 1);
    unit.word_tokens.assign(tokens.begin() + u * kSegmentFrames, tokens.begin() + (u + 1) * kSegmentFrames);
    // The same window of raw speech the dataset builder stores with a segment.
    const size_t audio_start = size_t(std::llround(u * kGenerationStride * double(kModelSampleRate) / 15.0));
    unit.audio = Eigen::Map<const Matrix>(covering.data() + audio_start, kSegmentAudioSamples, 1);
    unit.speaker = {-1};
    unit.seed = {Matrix::Zero(ted10::kPoseDims, seed_frames), 1, seed_frames};
    unit.seed_mask = Vector::Zero(1);
    if (u > 0) {
      unit.seed.values = previous.values.rightCols(seed_frames);
      unit.seed_mask[0] = 1.f;
    }
    previous = baseline.poses(unit);
    outputs.emplace_back(previous.values.transpose());
  }
  return outputs;
}

}  // namespace

PoseSequence generate_gestures(const RuntimeModel& model, const std::vector<float>& samples, const Transcript& words,
                               const TextFeaturiser& featuriser, const GestureMemoryInput& memory) {
  const ModelConfig& config = model.config();
  const UnitPlan plan = plan_units(samples.size(), words);
  const int64_t units = plan.units;
  // The per-frame words' own features come in the units' pass: one MiniLM pass, not two.
  const bool per_frame_words = config.generator.word_feature_dims > 0 && !model.baseline();
  const std::vector<TextFeature> text_features = unit_text_features(
      config, featuriser, plan, true,
      per_frame_words ? words_featurised_alone(plan.words, model.word_retrieval()) : std::vector<std::string>{});
  const std::vector<float> covering = samples_covering(samples, plan);
  const Sequences log_mel_db = unit_log_mels(covering, plan);
  if (const BaselineNetwork* baseline = model.baseline())
    return add_mean_pose(blend_units(baseline_units(*baseline, config, covering, log_mel_db, text_features, plan), plan.frames));

  Sequences word_features;
  if (config.generator.word_feature_dims > 0) {
    const std::vector<float> values = frame_word_feature_values(featuriser, plan.words, model.word_retrieval());
    word_features = {Eigen::Map<const Matrix>(values.data(), kTextFeatureDims, units * kSegmentFrames), units, kSegmentFrames};
  }
  // The dictionary's read for every unit at once, and the retrieved motion moved to its words.
  Matrix values;
  Sequences retrieved;
  if (const DictionaryMemory* dictionary = model.dictionary()) {
    Matrix queries(kTextFeatureDims, units);
    for (int64_t u = 0; u < units; ++u)
      queries.col(u) = Eigen::Map<const Vector>(text_features[size_t(u)].data(), kTextFeatureDims);
    MemoryRead read = dictionary->read(queries);
    values = std::move(read.values);
    if (const PoseAutoencoderDecoder* decoder = model.pose_decoder())
      retrieved = aligned_retrieved_motion(decoder->decode(values), unit_word_tokens(plan), read.words);
  }
  if (const GestureMemoryEntries* entries = model.gesture_memory())
    retrieved = unit_gesture_track(*entries, samples, words, featuriser, memory, plan);
  const PoseGeneratorRuntime& generator = *model.generator();
  const Sequences unseeded =
      generator.unseeded_input(generator.encode_audio(log_mel_db), values, retrieved, word_features);

  // The chain: unit u's seed is the last seed_frames frames of unit u − 1, which the decoder gives
  // from that unit's last decoder_reach(seed_frames) frames alone.
  const int64_t seed_frames = generator.seed_frames();
  const int64_t window = std::min<int64_t>(generator.decoder_reach(seed_frames), kSegmentFrames);
  const Sequences tails = frame_window(unseeded, kSegmentFrames - window, window);
  Sequences seeds{Matrix::Zero(ted10::kPoseDims, units * seed_frames), units, seed_frames};
  Vector masks = Vector::Zero(units);
  for (int64_t u = 1; u < units; ++u) {
    const Sequences previous_seed = one_sample(seeds, u - 1);
    const Sequences previous_tail =
        generator.decode_input(one_sample(tails, u - 1), generator.seed_features(previous_seed, masks.segment(u - 1, 1)));
    seeds.sample(u) = previous_tail.values.rightCols(seed_frames);
    masks[u] = 1.f;
  }
  // Then every unit whole, with its seed, in one batch.
  const Sequences poses = generator.decode_input(unseeded, generator.seed_features(seeds, masks));
  std::vector<PoseSequence> outputs;
  for (int64_t u = 0; u < units; ++u) outputs.emplace_back(poses.sample(u).transpose());
  return add_mean_pose(blend_units(outputs, plan.frames));
}

}  // namespace gesturegen::runtime
