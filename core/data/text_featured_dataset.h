#pragma once
// A dataset whose segments carry another text featuriser's features. A dataset is built without
// libtorch, so its text.f32 holds the hashed features (manifest "text_featuriser": "hashed");
// a model that reads MiniLM features gets them from this view instead, computed once, for every
// segment of every split, from the segment's per-frame words (word_ids → vocabulary), in
// batches (TextFeaturiser::featurise_all). Everything else is the underlying dataset's, in
// place; `base` must outlive the view.
#include <array>
#include <ostream>
#include <vector>

#include "core/data/dataset.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

// The segment's 34 per-frame words (kPadToken in silence).
std::vector<std::string> segment_frame_words(const Dataset& data, const SegmentView& view);

class TextFeaturedDataset : public Dataset {
 public:
  // progress: one line when done (segments, seconds), or nullptr.
  TextFeaturedDataset(const Dataset& base, const TextFeaturiser& featuriser, std::ostream* progress);

  int64_t size(Split split) const override { return base_.size(split); }
  SegmentView segment(Split split, int64_t index) const override;
  int audio_samples() const override { return base_.audio_samples(); }
  const std::vector<std::string>& vocabulary() const override { return base_.vocabulary(); }
  const std::vector<std::string>& clip_names() const override { return base_.clip_names(); }
  int speaker_count() const override { return base_.speaker_count(); }
  const nlohmann::json& manifest() const override { return manifest_; }

 private:
  const Dataset& base_;
  nlohmann::json manifest_;  // the base's, with "text_featuriser" naming the featuriser used
  std::array<std::vector<TextFeature>, 3> features_;  // per split
};

}  // namespace gesturegen
