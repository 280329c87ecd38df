#pragma once
// Text features X ∈ R^384 for a segment's words (the dictionary network's query input).
// Two featurisers fill this one interface, picked by the model config's "text_features"
// (model_config.h; core/model_inputs/text_featuriser_choice.h makes them):
//   "minilm"  the paper's sentence encoder, all-MiniLM-L6-v2 (sentence_encoder_featuriser.h
//             holds its rules; libtorch runs it in core/model/minilm_text_featuriser.h, the
//             torch-free runtime in core/runtime/minilm_text_featuriser.h): words of like
//             meaning give nearby vectors;
//   "hashed"  below: words and word bigrams hashed into 384 signed buckets and L2-normalised;
//             deterministic, needs no download; the same words give the same vector and
//             segments sharing words give nearby vectors (cosine grows with the shared words),
//             but "big" and "gigantic" are as far apart as any two words.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gesturegen {

constexpr int kTextFeatureDims = 384;
using TextFeature = std::array<float, kTextFeatureDims>;

class TextFeaturiser {
 public:
  virtual ~TextFeaturiser() = default;
  // words: one per frame (pads are kPadToken and ignored). An all-pad segment gives zeros.
  virtual TextFeature featurise(const std::vector<std::string>& words) const = 0;
  // Many segments at once, in order (a featuriser that runs a network batches them).
  virtual std::vector<TextFeature> featurise_all(const std::vector<std::vector<std::string>>& segments) const;
  // Each word of each phrase in its phrase's context (the gesture memory's keys,
  // core/gesture_memory/): MiniLM pools the token states of the word's own pieces with the whole
  // phrase as context and normalises; this default, which the hashed featuriser keeps, has no
  // context and gives featurise({word}). Result: one row per word, phrases in order.
  virtual std::vector<TextFeature> words_in_context(const std::vector<std::vector<std::string>>& phrases) const;
  // The config's name of this featuriser: "hashed" or "minilm".
  virtual const char* name() const = 0;
};

// The exact rule (changing any step changes every feature, so trained models depend on it):
//  1. Each frame's word is lower-cased (lower_case in utf8_text.h: ASCII, Latin-1, Latin
//     Extended-A, Greek, Cyrillic; no locale).
//  2. Runs of equal consecutive frames collapse to one token, so a word spoken over 5 frames
//     counts once; runs of pad frames collapse to one pad. The result is the token sequence
//     t_1 … t_n, in which no two neighbours are equal.
//  3. Unigrams: every non-pad token t_i adds weight 1 (a word said twice, apart, counts twice).
//     Bigrams: every pair of neighbours (t_i, t_{i+1}) that are both non-pad adds weight 0.5;
//     a pause (pad) between two words breaks the pair.
//  4. A unigram is hashed over its UTF-8 bytes, a bigram over the bytes of t_i, one 0xFF byte
//     (which never occurs in UTF-8, so a bigram can never hash like a word), then t_{i+1}:
//     h = fnv1a_64(bytes) (fnv1a_hash.h). Its bucket is ((h >> 32) XOR (h & 0xFFFFFFFF)) mod 384
//     (the fold brings FNV's well-mixed high bits into the low ones) and its sign is + when
//     bit 63 of h is 0, − when it is 1. The weight × sign is added to that bucket (in double).
//  5. The vector is divided by its Euclidean length, then stored as float. When the length is
//     0 (no word at all, or every weight cancelled) the feature is all zeros.
class HashedTextFeaturiser : public TextFeaturiser {
 public:
  TextFeature featurise(const std::vector<std::string>& words) const override;
  const char* name() const override { return "hashed"; }

  struct Bucket {
    int index;   // 0 … kTextFeatureDims − 1
    float sign;  // +1 or −1
  };
  // Step 4 for one hash key (a word's bytes, or a bigram's bytes with the 0xFF separator).
  static Bucket bucket_of(std::string_view key);
};

}  // namespace gesturegen
