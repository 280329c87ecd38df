#pragma once
// The gesture memory at generation for a libtorch network (training's evaluation; the rules
// and the work: core/runtime/gesture_memory_entries.h, which the runtime's generation uses).
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "core/generate/long_form_generation.h"
#include "core/runtime/gesture_memory_entries.h"

namespace gesturegen {

// The spoken words of `input` as generation cuts them (the frames its units cover).
std::vector<SpokenWord> spoken_words_of(const GenerationInput& input);

// The network's entries as the runtime reads them. The network must have a gesture memory.
GestureMemoryEntries gesture_memory_entries(GestureNetwork& network);

// Each spoken word with its top_k nearest entries.
std::vector<SpokenGesture> retrieve_spoken_gestures(GestureNetwork& network, const GenerationInput& input,
                                                    const TextFeaturiser& featuriser);

// The track over `frames` frames as the decoder reads it, frames × kGestureTrackDims: the entries
// of input.gesture_entries when given (a list per spoken word, empty: none), else the words' own
// retrievals, placed with input.memory_strength.
torch::Tensor generation_gesture_track(GestureNetwork& network, const GenerationInput& input,
                                       const TextFeaturiser& featuriser, int frames);

// What a clip's provenance says was followed (GestureMemoryEntries::followed_json).
nlohmann::json followed_gestures_json(GestureNetwork& network, const std::vector<SpokenGesture>& gestures);

}  // namespace gesturegen
