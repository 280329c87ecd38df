#include "core/runtime/gesture_memory_entries.h"

#include <stdexcept>
#include <string>

#include "core/data/dataset.h"
#include "core/gesture_memory/gesture_track.h"
#include "core/gesture_memory/gesture_window.h"
#include "core/runtime/generation_units.h"
#include "core/skeleton/ted10.h"
#include "core/text/frame_alignment.h"

namespace gesturegen {

namespace {

std::vector<int32_t> narrowed(const std::vector<int64_t>& values) { return {values.begin(), values.end()}; }

}  // namespace

std::vector<SpokenWord> spoken_words_of(size_t sample_count, const Transcript& words) {
  const int frames = generated_frame_count(sample_count);
  const int covered = (unit_count(frames) - 1) * kGenerationStride + kSegmentFrames;
  return spoken_words(words_per_frame(words, covered));
}

GestureMemoryEntries::GestureMemoryEntries(const ModelWeights& weights, const GestureMemoryConfig& config)
    : config_(config) {
  const std::vector<int64_t> keys_shape = weights.shape_of("keys");
  const int64_t entries = keys_shape.empty() ? config.entries : keys_shape[0];
  keys_ = weights.floats("keys", {entries, kTextFeatureDims}).values;
  motion_ = weights.floats("motion", {entries, kGestureWindowFrames, ted10::kPoseDims}).values;
  weight_ = weights.floats("weight", {entries}).values;
  clip_ = narrowed(weights.whole_numbers("clip", {entries}).values);
  word_ = narrowed(weights.whole_numbers("word", {entries}).values);
  onset_ = narrowed(weights.whole_numbers("onset", {entries}).values);
}

std::vector<SpokenGesture> GestureMemoryEntries::retrieve(const std::vector<SpokenWord>& words,
                                                          const TextFeaturiser& featuriser) const {
  std::vector<SpokenGesture> gestures;
  if (words.empty()) return gestures;
  std::vector<std::vector<std::string>> phrases;
  for (const WordRange& range : context_phrases(words)) {
    auto& phrase = phrases.emplace_back();
    for (size_t w = range.begin; w < range.end; ++w) phrase.push_back(words[w].word);
  }
  const std::vector<TextFeature> keys = featuriser.words_in_context(phrases);
  const GestureKeys memory{keys_.data(), clip_.data(), count()};
  const auto found = nearest_entries(memory, keys.front().data(), int64_t(keys.size()), {}, int(config_.top_k));
  for (size_t w = 0; w < words.size(); ++w) {
    SpokenGesture& g = gestures.emplace_back();
    g.word = words[w];
    for (const RetrievedEntry& e : found[w])
      if (e.similarity >= config_.min_similarity) g.entries.push_back(e);
  }
  return gestures;
}

std::vector<float> GestureMemoryEntries::track(const std::vector<SpokenWord>& words,
                                               const std::vector<std::vector<int64_t>>& entries, int frames,
                                               float strength) const {
  if (entries.size() != words.size())
    throw std::invalid_argument("gesture track: " + std::to_string(entries.size()) + " entry lists for " +
                                std::to_string(words.size()) + " spoken words");
  std::vector<PlacedGesture> placed;
  for (size_t w = 0; w < words.size(); ++w)
    for (const int64_t e : entries[w]) {
      if (e < 0 || e >= count())
        throw std::invalid_argument("gesture track: entry " + std::to_string(e) + " of " + std::to_string(count()));
      placed.push_back({motion_.data() + e * kGestureWindowFrames * ted10::kPoseDims, weight_[size_t(e)], words[w].onset});
    }
  std::vector<float> out(size_t(frames) * kGestureTrackDims, 0.f);
  write_generator_track(place_gestures(placed, 0, frames, strength), out.data());
  return out;
}

nlohmann::json GestureMemoryEntries::followed_json(const std::vector<SpokenGesture>& gestures) const {
  auto name = [](const std::vector<std::string>& names, int64_t i) {
    return i >= 0 && size_t(i) < names.size() ? nlohmann::json(names[size_t(i)]) : nlohmann::json(nullptr);
  };
  nlohmann::json out = nlohmann::json::array();
  for (const SpokenGesture& g : gestures) {
    if (g.entries.empty()) continue;
    nlohmann::json entries = nlohmann::json::array();
    for (const RetrievedEntry& e : g.entries)
      entries.push_back({{"similarity", e.similarity},
                         {"from_clip", name(config_.clips, clip_[size_t(e.entry)])},
                         {"from_word", name(config_.words, word_[size_t(e.entry)])},
                         {"from_frame", onset_[size_t(e.entry)]}});
    out.push_back({{"word", g.word.word}, {"frame", g.word.onset}, {"entries", std::move(entries)}});
  }
  return out;
}

}  // namespace gesturegen
