#pragma once
// Text features X ∈ R^384 for a segment's words (the dictionary network's query input).
// The default featuriser hashes words and word bigrams into 384 signed buckets and
// L2-normalises: deterministic, needs no download; the same words give the same vector and
// segments sharing words give nearby vectors (cosine grows with the shared words).
#include <array>
#include <string>
#include <vector>

namespace gesturegen {

constexpr int kTextFeatureDims = 384;
using TextFeature = std::array<float, kTextFeatureDims>;

class TextFeaturiser {
 public:
  virtual ~TextFeaturiser() = default;
  // words: one per frame (pads are kPadToken and ignored). An all-pad segment gives zeros.
  virtual TextFeature featurise(const std::vector<std::string>& words) const = 0;
};

class HashedTextFeaturiser : public TextFeaturiser {
 public:
  TextFeature featurise(const std::vector<std::string>& words) const override;
};

}  // namespace gesturegen
