#pragma once
// Long-form generation (DESIGN §4–5, paper eq. 15): speech of any length → one ted10 pose
// sequence at 15 fps in the DATASET frame (up −y), unit dir-vecs.
//   • The clip is cut into 34-frame units starting every 30 frames (unit u covers frames
//     [30u, 30u + 34)); the last unit may run past the end and is cut.
//   • Audio: the log-Mel of the whole input (dB relative to its max, as the dataset builder
//     computes it), each unit's 70 frames sliced with log_mel_frames_for_segment — the same
//     numbers the model trained on.
//   • Text: one word per frame from the transcript (pads where silent or with no transcript),
//     each unit's 34 words → the text featuriser → the dictionary's query.
//   • Seeds: unit 0 has none (mask 0); unit u > 0 gets the last 4 frames of unit u − 1.
//   • Joins: the 4 overlapping frames are cross-faded with smoothstep weights, 3x² − 2x³ with
//     x = (j + 1) / 5 on the new unit for overlap frame j = 0..3 (0.104, 0.352, 0.648, 0.896), so
//     no frame jumps from one unit to the next and the fade starts and ends gently. (A linear
//     fade, 0.2 … 0.8, starts and stops moving towards the new unit at once: measured on
//     seed-7 clips, the frames where it began and ended reversed bone velocity 2.7× as often as
//     the others, a hitch every 2 s.)
// Deterministic: the network runs in eval mode without dropout and the memory is only read.
// Schedule: only the seed chains the units, so by default everything else — the log-Mel slices,
// text features and words of every unit, the audio encoder, the dictionary read and the decoder
// input the seed does not reach — runs once for all units as one batch. The chain itself needs
// only the last seed_frames frames of each unit, which the decoder gives from the unit's last
// decoder_reach frames alone (7 of 34 for the presets): that window runs unit by unit, and then
// the decoder runs on every unit whole, with its seed, in one batch (a baseline family, whose
// whole network reads the seed, runs each unit whole). The sequential
// schedule (every unit through the whole network at batch 1) is the reference the batched one
// is tested against (tests/unit/generate/test_long_form_generation.cpp) and benchmarked beside:
// the clips agree to kScheduleTolerance, not bit for bit, because a batched convolution or GEMM
// sums in another order than a batch-1 one, which moves the last bit or two of a float (measured
// differences ≤ 4e-7; the tolerance is 25× that, 0.0006° on a unit vector).
#include <optional>
#include <vector>

#include "core/model/gesture_network.h"
#include "core/runtime/generation_units.h"
#include "core/skeleton/pose_sequence.h"
#include "core/text/text_featuriser.h"
#include "core/text/timed_word.h"

namespace gesturegen {

constexpr float kScheduleTolerance = 1e-5f;  // largest |batched − sequential| of a unit dir-vec

enum class UnitSchedule { Batched, Sequential };

struct GenerationInput {
  std::vector<float> samples;     // 16 kHz mono speech
  Transcript words;               // may be empty: the text side then sees pads only
  // The memory ablation (evaluate --memory, memory_readout.h): given to the generator INSTEAD of
  // each unit's own dictionary read — units × value_dims values and units × 34 int64 word tokens
  // (a row per unit, unit_count rows). Undefined: the units' own reads.
  torch::Tensor value_override, value_words_override;
  // A gesture-memory model (gesture_memory_generation.h): the entries each spoken word follows
  // (spoken_words_of order; empty: none) instead of its own retrieval — the memory ablation and a
  // caller that retrieved already; and how strongly the track is followed (0: audio only, 1: as
  // trained; the confidence is scaled by it).
  std::optional<std::vector<std::vector<int64_t>>> gesture_entries;
  float memory_strength = 1.f;
};

// The text featuriser whose features `network` reads (its dictionary's queries): the one place
// generation and long-form evaluation get it from. The config's "text_features"
// (core/model_inputs/text_featuriser_choice.h); hashed for a network that reads none. Throws InputError
// naming the config for a MiniLM model without MiniLM weights. Lives as long as the process.
const TextFeaturiser& text_featuriser_for(const GestureNetwork& network);

// What the dictionary returns for every unit of `input` (a row per unit), read exactly as
// generate_gestures reads it (memory-gan with a dictionary only; never changes the memory).
// Throws as generate_gestures does.
DictionaryLookup read_unit_memory(GestureNetwork& network, const GenerationInput& input,
                                  const TextFeaturiser& featuriser);

// Throws InputError("audio", …) for empty audio, and for a featuriser that is not the one the
// network was trained with (naming both).
PoseSequence generate_gestures(GestureNetwork& network, const GenerationInput& input,
                               const TextFeaturiser& featuriser, UnitSchedule schedule = UnitSchedule::Batched);


}  // namespace gesturegen
