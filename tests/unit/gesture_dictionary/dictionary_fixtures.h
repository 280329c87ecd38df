#pragma once
// Entries and spoken words the dictionary tests build by hand.
#include <cmath>
#include <functional>
#include <map>
#include <string>

#include "core/gesture_dictionary/gesture_dictionary.h"
#include "core/text/text_featuriser.h"
#include "test_support/wobbling_poses.h"

namespace gesturegen::test {

// An entry of `frames` frames of wobbling motion (each phase its own motion), stroke at `stroke`.
inline DictionaryEntry wobbling_entry(const std::string& phrase, int frames, int stroke, double phase = 0.5) {
  DictionaryEntry entry;
  entry.phrase = phrase;
  entry.dir_vecs = wobbling_poses(frames, phase, 0.6);
  entry.stroke = stroke;
  return entry;
}

// A featuriser whose word features are known: a listed word is axis `axis` plus `lean` along axis
// 300 + axis, normalised, so two words on one axis with leans a and b have the cosine
// (1 + ab) / sqrt((1 + a²)(1 + b²)), and words on different axes 0. Any other word gets an axis of
// its own among 100–299. It has no context: words_in_context is featurise of the word alone.
struct AxisWord {
  int axis;
  float lean;
};
class AxisFeaturiser : public TextFeaturiser {
 public:
  explicit AxisFeaturiser(std::map<std::string, AxisWord> words) : words_(std::move(words)) {}
  TextFeature featurise(const std::vector<std::string>& words) const override {
    TextFeature f{};
    for (const std::string& word : words) {
      if (word.empty()) continue;
      const auto it = words_.find(word);
      if (it == words_.end()) {
        f[size_t(100 + std::hash<std::string>()(word) % 200)] += 1.f;
        continue;
      }
      f[size_t(it->second.axis)] += 1.f;
      f[size_t(300 + it->second.axis)] += it->second.lean;
    }
    float norm = 0;
    for (float v : f) norm += v * v;
    if (norm > 0)
      for (float& v : f) v /= std::sqrt(norm);
    return f;
  }
  const char* name() const override { return "axes"; }

 private:
  std::map<std::string, AxisWord> words_;
};

}  // namespace gesturegen::test
