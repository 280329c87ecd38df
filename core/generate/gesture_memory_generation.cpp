#include "core/generate/gesture_memory_generation.h"

#include <cstring>
#include <stdexcept>

#include "core/generate/network_weights.h"
#include "core/gesture_memory/gesture_track.h"
#include "core/model/gesture_memory_store.h"

namespace gesturegen {

std::vector<SpokenWord> spoken_words_of(const GenerationInput& input) {
  return spoken_words_of(input.samples.size(), input.words);
}

GestureMemoryEntries gesture_memory_entries(GestureNetwork& network) {
  if (!network->gesture_memory()) throw std::invalid_argument("gesture_memory_entries: the network has no gesture memory");
  return GestureMemoryEntries(network_weights(*network->gesture_memory(), "model " + network->config().name),
                              network->config().gesture_memory);
}

std::vector<SpokenGesture> retrieve_spoken_gestures(GestureNetwork& network, const GenerationInput& input,
                                                    const TextFeaturiser& featuriser) {
  return gesture_memory_entries(network).retrieve(spoken_words_of(input), featuriser);
}

torch::Tensor generation_gesture_track(GestureNetwork& network, const GenerationInput& input,
                                       const TextFeaturiser& featuriser, int frames) {
  const GestureMemoryEntries entries = gesture_memory_entries(network);
  std::vector<SpokenWord> words;
  std::vector<std::vector<int64_t>> lists;
  if (input.gesture_entries) {
    words = spoken_words_of(input);
    lists = *input.gesture_entries;
  } else {
    for (const SpokenGesture& g : entries.retrieve(spoken_words_of(input), featuriser)) {
      words.push_back(g.word);
      auto& list = lists.emplace_back();
      for (const RetrievedEntry& e : g.entries) list.push_back(e.entry);
    }
  }
  const std::vector<float> values = entries.track(words, lists, frames, input.memory_strength);
  torch::Tensor track = torch::empty({frames, kGestureTrackDims});
  std::memcpy(track.data_ptr<float>(), values.data(), values.size() * sizeof(float));
  return track;
}

nlohmann::json followed_gestures_json(GestureNetwork& network, const std::vector<SpokenGesture>& gestures) {
  return gesture_memory_entries(network).followed_json(gestures);
}

}  // namespace gesturegen
