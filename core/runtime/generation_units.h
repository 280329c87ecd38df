#pragma once
// How long-form generation cuts speech into units and joins what the network makes of them
// (core/generate/long_form_generation.h has the whole account), without libtorch: the rules the
// runtime and the libtorch generator share.
//   • Units of 34 frames start every 30 frames (unit u covers [30u, 30u + 34)); the last one may
//     run past the end and is cut.
//   • Each unit's 34 words are the transcript's word per frame (pads where silent).
//   • Joins cross-fade the 4 overlapping frames with smoothstep weights 3x² − 2x³,
//     x = (j + 1) / 5 on the new unit for overlap frame j.
#include <cstddef>
#include <string>
#include <vector>

#include "core/model/model_config.h"
#include "core/skeleton/pose_sequence.h"
#include "core/text/text_featuriser.h"
#include "core/text/timed_word.h"

namespace gesturegen {

constexpr int kGenerationStride = 30;  // frames between unit starts
constexpr int kCrossFadeFrames = 4;    // = l_seed

// Units of 34 frames at stride 30 that cover `frames` frames: the last one reaches the final frame.
int unit_count(int frames);

// Frames generated for `sample_count` samples at 16 kHz: ceil(duration · 15), at least 1.
int generated_frame_count(size_t sample_count);

// How an input is cut into units: frame counts, and each unit's 34 words (one per frame).
struct UnitPlan {
  int frames = 0, units = 0;
  int covered_frames = 0;  // what the units reach, past the end of the speech for the last one
  std::vector<std::vector<std::string>> words;
};

// Throws InputError("audio", …) for no samples.
UnitPlan plan_units(size_t sample_count, const Transcript& words);

// The speech padded with silence to cover the last unit's window, so every unit's mel slice is
// real spectrogram (silence is the honest answer for speech that has ended).
std::vector<float> samples_covering(const std::vector<float>& samples, const UnitPlan& plan);

// Each unit's text feature (zeros for a model that reads none). Batched: every unit at once, with
// `words_alone` featurised alone in the same pass and kept for the per-frame word features
// (word_alone_features.h); else unit by unit, as a lone unit is featurised. Throws
// InputError("model", "text_features", …) for a featuriser that is not the one the model was
// trained with (naming both).
std::vector<TextFeature> unit_text_features(const ModelConfig& config, const TextFeaturiser& featuriser,
                                            const UnitPlan& plan, bool batched,
                                            const std::vector<std::string>& words_alone = {});

// The join rule on its own, in the model's mean-subtracted space: units (each 34 × 27) placed at
// stride 30 with the 4-frame smoothstep cross-fade; the result has `frames` rows.
PoseSequence blend_units(const std::vector<PoseSequence>& units, int frames);
// The new unit's weight in overlap frame j = 0..kCrossFadeFrames − 1.
float cross_fade_weight(int overlap_frame);

}  // namespace gesturegen
