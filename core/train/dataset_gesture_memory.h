#pragma once
// The gesture memory over a dataset (docs/model.md "The gesture memory"): every clip's spoken
// words read back from its segments' per-frame word ids (spoken_words.h), keyed in their phrases
// by the model's featuriser; the train split's words with a whole window of motion inside one
// segment become the entries; and every word of every split knows its nearest entries, so a
// segment's gesture track is placed from them (the trainer's batches, validation, `evaluate
// --data`). Entries point into the memory-mapped dataset: no motion is copied until a model file
// is written (store_into).
#include <cstdint>
#include <string>
#include <vector>

#include <torch/torch.h>

#include "core/data/dataset.h"
#include "core/gesture_memory/gesture_retrieval.h"
#include "core/gesture_memory/spoken_words.h"
#include "core/model/gesture_memory_store.h"
#include "core/model/model_config.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

class DatasetGestureMemory {
 public:
  // Reads every clip's words and keys them (the featuriser runs once over all phrases).
  DatasetGestureMemory(const Dataset& data, const TextFeaturiser& featuriser);

  // The train split's entries, and for every spoken word its training_top_k nearest entries said
  // in other clips (the leave-one-out rule). Returns the entry count.
  int64_t use_training_entries(int top_k);
  // The entries of a model file (evaluate --data): every spoken word's top_k nearest entries, no
  // clip left out (the dataset's clips are not the model's).
  void use_model_entries(const GestureMemoryStore& store, int top_k);

  // The share of spoken words whose first candidate is an entry of the same word (lower-cased
  // text): how often retrieval by meaning in context finds the word itself (after
  // use_training_entries). The trainer logs it.
  double same_word_share() const;
  int64_t entry_count() const { return int64_t(entry_weight_.size()); }
  // The training entries' distinct words and the dataset's clip names into `config` (before the
  // network is built, so every file of the run records them), and their keys and motion into
  // `store` (sized entry_count()).
  void record_names(GestureMemoryConfig& config) const;
  void store_into(GestureMemoryStore& store) const;

  // B × 34 × kGestureTrackDims tracks of the segments `indices` of `split`, each word placing all
  // its candidates. With `config` (the trainer's batches) words are dropped with config.dropout
  // and whole segments with config.segment_dropout, drawn from libtorch's global generator;
  // without it (validation, evaluation) nothing is dropped.
  torch::Tensor tracks(Split split, const std::vector<int64_t>& indices, const GestureMemoryConfig* config) const;

  // For tests: the candidates of clip `clip`'s word `word` (an index into that clip's spoken words).
  const std::vector<RetrievedEntry>& candidates_of(int32_t clip, size_t word) const;
  int32_t entry_clip(int64_t entry) const { return entry_clip_[size_t(entry)]; }

 private:
  struct ClipWords {
    std::vector<SpokenWord> words;
    std::vector<SegmentView> segments;  // the clip's segments, any split
    int64_t first_word = 0;             // index (and keys_ row) of its first word among all words
  };
  const float* motion_of(int64_t entry) const { return entry_motion_[size_t(entry)]; }

  const Dataset& data_;
  std::vector<ClipWords> clips_;          // by dataset clip index
  std::vector<Split> clip_split_;         // the split each clip's segments are in
  std::vector<float> keys_;               // all words × 384, clip by clip
  std::vector<float> entry_keys_;         // training entries × 384 (use_training_entries)
  std::vector<std::vector<RetrievedEntry>> candidates_;  // per word (all clips)
  // Entries: from the train split (use_training_entries) or a model file (use_model_entries).
  std::vector<const float*> entry_motion_;  // kGestureWindowFrames × 27 raw dir-vecs each
  std::vector<float> entry_weight_;
  std::vector<int32_t> entry_clip_, entry_onset_;
  std::vector<int32_t> entry_word_id_;      // index into entry_words_
  std::vector<int64_t> entry_word_index_;   // training entries: the spoken word (index into all words)
  std::vector<std::string> entry_words_;    // the training entries' distinct words, first seen first
  GestureMemoryTables model_tables_;      // a model file's entries, owned here
};

}  // namespace gesturegen
