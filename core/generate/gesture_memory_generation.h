#pragma once
// The gesture memory at generation (docs/model.md "The gesture memory"): each spoken word of the
// speech, keyed by the model's featuriser in its phrase, takes its nearest entry of the model's
// gesture memory, and the entries' motion is laid on a track at the words' onsets
// (core/gesture_memory/gesture_track.h) that the decoder follows.
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "core/generate/long_form_generation.h"
#include "core/gesture_memory/gesture_retrieval.h"
#include "core/gesture_memory/spoken_words.h"

namespace gesturegen {

struct SpokenGesture {
  SpokenWord word;                       // frames at 15 fps from the speech's start
  std::vector<RetrievedEntry> entries;   // the top_k entries followed, nearest first; none below
                                         // gesture_memory.min_similarity
};

// The spoken words of `input` as generation cuts them (the frames its units cover).
std::vector<SpokenWord> spoken_words_of(const GenerationInput& input);

// Each spoken word with its top_k nearest entries. The network must have a gesture memory.
std::vector<SpokenGesture> retrieve_spoken_gestures(GestureNetwork& network, const GenerationInput& input,
                                                    const TextFeaturiser& featuriser);

// The track over `frames` frames as the decoder reads it, frames × kGestureTrackDims: the entries
// of input.gesture_entries when given (a list per spoken word, empty: none), else the words' own
// retrievals, placed with input.memory_strength.
torch::Tensor generation_gesture_track(GestureNetwork& network, const GenerationInput& input,
                                       const TextFeaturiser& featuriser, int frames);

// What a clip's provenance says was followed: [{"word", "frame" (its onset), "entries":
// [{"similarity", "from_clip", "from_word", "from_frame"}]}] for every word that took entries.
nlohmann::json followed_gestures_json(GestureNetwork& network, const std::vector<SpokenGesture>& gestures);

}  // namespace gesturegen
