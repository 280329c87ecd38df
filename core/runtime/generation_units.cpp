#include "core/runtime/generation_units.h"

#include <cmath>

#include "core/audio/audio_io.h"
#include "core/common/input_error.h"
#include "core/data/dataset.h"
#include "core/skeleton/ted10.h"
#include "core/text/frame_alignment.h"
#include "core/text/word_alone_features.h"

namespace gesturegen {

int generated_frame_count(size_t sample_count) {
  const double seconds = double(sample_count) / kModelSampleRate;
  return std::max(1, int(std::ceil(seconds * 15.0 - 1e-9)));
}

int unit_count(int frames) {
  if (frames <= kSegmentFrames) return 1;
  return 1 + int(std::ceil(double(frames - kSegmentFrames) / kGenerationStride));
}

float cross_fade_weight(int overlap_frame) {
  const float x = float(overlap_frame + 1) / float(kCrossFadeFrames + 1);
  return x * x * (3.f - 2.f * x);
}

PoseSequence blend_units(const std::vector<PoseSequence>& units, int frames) {
  PoseSequence out = PoseSequence::Zero(frames, ted10::kPoseDims);
  for (size_t u = 0; u < units.size(); ++u) {
    const int start = int(u) * kGenerationStride;
    for (int f = 0; f < kSegmentFrames && start + f < frames; ++f) {
      if (u > 0 && f < kCrossFadeFrames) {
        const float w = cross_fade_weight(f);
        out.row(start + f) = (1.f - w) * out.row(start + f) + w * units[u].row(f);
      } else {
        out.row(start + f) = units[u].row(f);
      }
    }
  }
  return out;
}

UnitPlan plan_units(size_t sample_count, const Transcript& transcript) {
  if (sample_count == 0) throw InputError("audio", "", "is empty: there is no speech to gesture to");
  UnitPlan plan;
  plan.frames = generated_frame_count(sample_count);
  plan.units = unit_count(plan.frames);
  plan.covered_frames = (plan.units - 1) * kGenerationStride + kSegmentFrames;
  const std::vector<std::string> words = words_per_frame(transcript, plan.covered_frames);
  plan.words.resize(size_t(plan.units));
  for (int u = 0; u < plan.units; ++u)
    plan.words[size_t(u)].assign(words.begin() + u * kGenerationStride, words.begin() + u * kGenerationStride + kSegmentFrames);
  return plan;
}

std::vector<float> samples_covering(const std::vector<float>& samples, const UnitPlan& plan) {
  std::vector<float> padded = samples;
  padded.resize(std::max(padded.size(), size_t(std::ceil(plan.covered_frames / 15.0 * kModelSampleRate))), 0.f);
  return padded;
}

std::vector<TextFeature> unit_text_features(const ModelConfig& config, const TextFeaturiser& featuriser,
                                            const UnitPlan& plan, bool batched,
                                            const std::vector<std::string>& words_alone) {
  if (reads_text_features(config) && to_string(config.text_features) != featuriser.name())
    throw InputError("model", "text_features",
                     "was trained with the \"" + to_string(config.text_features) + "\" text featuriser; it cannot run with \"" +
                         featuriser.name() + "\" features");
  std::vector<TextFeature> features(size_t(plan.units), TextFeature{});
  if (!reads_text_features(config)) return features;
  if (batched) return featurise_all_with_words_alone(featuriser, plan.words, words_alone);
  for (int u = 0; u < plan.units; ++u) features[size_t(u)] = featuriser.featurise(plan.words[size_t(u)]);
  return features;
}

}  // namespace gesturegen
