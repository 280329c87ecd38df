#include "core/generate/gesture_memory_generation.h"

#include <stdexcept>

#include "core/data/dataset.h"
#include "core/gesture_memory/gesture_retrieval.h"
#include "core/gesture_memory/gesture_track.h"
#include "core/model/gesture_memory_store.h"
#include "core/text/frame_alignment.h"

namespace gesturegen {

std::vector<SpokenWord> spoken_words_of(const GenerationInput& input) {
  const int frames = generated_frame_count(input.samples.size());
  const int covered = (unit_count(frames) - 1) * kGenerationStride + kSegmentFrames;
  return spoken_words(words_per_frame(input.words, covered));
}

std::vector<SpokenGesture> retrieve_spoken_gestures(GestureNetwork& network, const GenerationInput& input,
                                                    const TextFeaturiser& featuriser) {
  if (!network->gesture_memory()) throw std::invalid_argument("retrieve_spoken_gestures: the network has no gesture memory");
  std::vector<SpokenGesture> gestures;
  const std::vector<SpokenWord> words = spoken_words_of(input);
  if (words.empty()) return gestures;
  std::vector<std::vector<std::string>> phrases;
  for (const WordRange& range : context_phrases(words)) {
    auto& phrase = phrases.emplace_back();
    for (size_t w = range.begin; w < range.end; ++w) phrase.push_back(words[w].word);
  }
  const std::vector<TextFeature> keys = featuriser.words_in_context(phrases);
  const GestureMemoryTables tables = tables_of(network->gesture_memory());
  const GestureMemoryConfig& config = network->config().gesture_memory;
  const auto found = nearest_entries(tables.key_view(), keys.front().data(), int64_t(keys.size()), {}, int(config.top_k));
  for (size_t w = 0; w < words.size(); ++w) {
    SpokenGesture& g = gestures.emplace_back();
    g.word = words[w];
    for (const RetrievedEntry& e : found[w])
      if (e.similarity >= config.min_similarity) g.entries.push_back(e);
  }
  return gestures;
}

torch::Tensor generation_gesture_track(GestureNetwork& network, const GenerationInput& input,
                                       const TextFeaturiser& featuriser, int frames) {
  std::vector<SpokenWord> words;
  std::vector<std::vector<int64_t>> entries;
  if (input.gesture_entries) {
    words = spoken_words_of(input);
    entries = *input.gesture_entries;
    if (entries.size() != words.size())
      throw std::invalid_argument("generation_gesture_track: " + std::to_string(entries.size()) + " entries for " +
                                  std::to_string(words.size()) + " spoken words");
  } else {
    for (const SpokenGesture& g : retrieve_spoken_gestures(network, input, featuriser)) {
      words.push_back(g.word);
      auto& list = entries.emplace_back();
      for (const RetrievedEntry& e : g.entries) list.push_back(e.entry);
    }
  }
  const GestureMemoryTables tables = tables_of(network->gesture_memory());
  const int64_t count = tables.weight.size(0);
  std::vector<PlacedGesture> placed;
  const float* weights = tables.weight.data_ptr<float>();
  for (size_t w = 0; w < words.size(); ++w)
    for (const int64_t e : entries[w]) {
      if (e < 0 || e >= count)
        throw std::invalid_argument("generation_gesture_track: entry " + std::to_string(e) + " of " + std::to_string(count));
      placed.push_back({tables.motion_of(e), weights[e], words[w].onset});
    }
  torch::Tensor track = torch::zeros({frames, kGestureTrackDims});
  write_generator_track(place_gestures(placed, 0, frames, input.memory_strength), track.data_ptr<float>());
  return track;
}

nlohmann::json followed_gestures_json(GestureNetwork& network, const std::vector<SpokenGesture>& gestures) {
  const GestureMemoryConfig& config = network->config().gesture_memory;
  const GestureMemoryStore& store = network->gesture_memory();
  const torch::Tensor clips = store->clip().cpu(), words = store->word().cpu(), onsets = store->onset().cpu();
  auto name = [](const std::vector<std::string>& names, int64_t i) {
    return i >= 0 && size_t(i) < names.size() ? nlohmann::json(names[size_t(i)]) : nlohmann::json(nullptr);
  };
  nlohmann::json out = nlohmann::json::array();
  for (const SpokenGesture& g : gestures) {
    if (g.entries.empty()) continue;
    nlohmann::json entries = nlohmann::json::array();
    for (const RetrievedEntry& e : g.entries)
      entries.push_back({{"similarity", e.similarity},
                         {"from_clip", name(config.clips, clips[e.entry].item<int32_t>())},
                         {"from_word", name(config.words, words[e.entry].item<int32_t>())},
                         {"from_frame", onsets[e.entry].item<int32_t>()}});
    out.push_back({{"word", g.word.word}, {"frame", g.word.onset}, {"entries", std::move(entries)}});
  }
  return out;
}

}  // namespace gesturegen
