#pragma once
// The gesture memory at generation (docs/model.md "The gesture memory"), without libtorch: each
// spoken word of the speech, keyed by the model's featuriser in its phrase, takes its nearest
// entries of the model's gesture memory, and the entries' motion is laid on a track at the words'
// onsets (core/gesture_memory/gesture_track.h) that the decoder follows. The entries are read
// from the model file's gesture_memory.* tensors (keys and motion float16 there, float here).
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/gesture_memory/gesture_retrieval.h"
#include "core/gesture_memory/spoken_words.h"
#include "core/model/model_config.h"
#include "core/runtime/model_weights.h"
#include "core/text/text_featuriser.h"
#include "core/text/timed_word.h"

namespace gesturegen {

struct SpokenGesture {
  SpokenWord word;                       // frames at 15 fps from the speech's start
  std::vector<RetrievedEntry> entries;   // the top_k entries followed, nearest first; none below
                                         // gesture_memory.min_similarity
};

// The spoken words of speech of `sample_count` samples as generation cuts it (the frames its
// units cover).
std::vector<SpokenWord> spoken_words_of(size_t sample_count, const Transcript& words);

class GestureMemoryEntries {
 public:
  // `weights` scoped to "gesture_memory.".
  GestureMemoryEntries(const ModelWeights& weights, const GestureMemoryConfig& config);

  int64_t count() const { return int64_t(weight_.size()); }

  // Each spoken word with its top_k nearest entries (none below min_similarity).
  std::vector<SpokenGesture> retrieve(const std::vector<SpokenWord>& words, const TextFeaturiser& featuriser) const;

  // The track over `frames` frames as the decoder reads it, frames × kGestureTrackDims row-major:
  // `entries[w]` (entry indices) placed at words[w]'s onset, with `strength`. Throws
  // std::invalid_argument for lists that do not match the words or an entry out of range.
  std::vector<float> track(const std::vector<SpokenWord>& words, const std::vector<std::vector<int64_t>>& entries,
                           int frames, float strength) const;

  // What a clip's provenance says was followed: [{"word", "frame" (its onset), "entries":
  // [{"similarity", "from_clip", "from_word", "from_frame"}]}] for every word that took entries.
  nlohmann::json followed_json(const std::vector<SpokenGesture>& gestures) const;

 private:
  GestureMemoryConfig config_;
  std::vector<float> keys_, motion_, weight_;
  std::vector<int32_t> clip_, word_, onset_;
};

}  // namespace gesturegen
