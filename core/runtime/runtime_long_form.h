#pragma once
// Long-form generation on the runtime (the rules: core/generate/long_form_generation.h and
// generation_units.h): speech of any length and its words → one ted10 pose sequence at 15 fps in
// the dataset frame (up −y), unit dir-vecs, with the batched schedule — everything the seed does
// not reach runs once for all units as one batch (the front end, the text features, the audio
// encoder, the dictionary read, the decoder input), then only the decoder's last
// decoder_reach(seed_frames) frames run unit by unit to chain the seeds, and the decoder runs on
// every unit whole in one batch. The same clip as libtorch's batched schedule within 1e-4
// (tests/unit/model/test_runtime_golden.cpp).
#include <optional>
#include <vector>

#include "core/runtime/runtime_model.h"
#include "core/skeleton/pose_sequence.h"
#include "core/text/text_featuriser.h"
#include "core/text/timed_word.h"

namespace gesturegen::runtime {

// A gesture-memory model's track: the entries each spoken word follows (spoken_words_of order),
// or none given (each word's own retrieval); and how strongly the track is followed (0: audio
// only, 1: as trained).
struct GestureMemoryInput {
  std::optional<std::vector<std::vector<int64_t>>> entries;
  float strength = 1.f;
};

// samples: 16 kHz mono; words may be empty (pads only). Throws InputError("audio", …) for no
// samples, and for a featuriser that is not the one the model was trained with.
PoseSequence generate_gestures(const RuntimeModel& model, const std::vector<float>& samples, const Transcript& words,
                               const TextFeaturiser& featuriser, const GestureMemoryInput& memory = {});

}  // namespace gesturegen::runtime
