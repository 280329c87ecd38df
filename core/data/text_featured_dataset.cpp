#include "core/data/text_featured_dataset.h"

#include <chrono>

#include "core/text/frame_alignment.h"

namespace gesturegen {

std::vector<std::string> segment_frame_words(const Dataset& data, const SegmentView& view) {
  const auto& vocabulary = data.vocabulary();
  std::vector<std::string> words(kSegmentFrames, kPadToken);
  for (int f = 0; f < kSegmentFrames; ++f) {
    const int32_t id = view.word_ids[f];
    if (id > 0 && size_t(id) < vocabulary.size()) words[size_t(f)] = vocabulary[size_t(id)];
  }
  return words;
}

TextFeaturedDataset::TextFeaturedDataset(const Dataset& base, const TextFeaturiser& featuriser, std::ostream* progress)
    : base_(base), manifest_(base.manifest()) {
  manifest_["text_featuriser"] = featuriser.name();
  const auto start = std::chrono::steady_clock::now();
  int64_t total = 0;
  for (Split split : {Split::Train, Split::Val, Split::Test}) {
    std::vector<std::vector<std::string>> segments;
    for (int64_t i = 0; i < base.size(split); ++i) segments.push_back(segment_frame_words(base, base.segment(split, i)));
    features_[size_t(split)] = featuriser.featurise_all(segments);
    total += int64_t(segments.size());
  }
  if (progress)
    *progress << "text features: " << featuriser.name() << " for " << total << " segments in "
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() << " s\n"
              << std::flush;
}

SegmentView TextFeaturedDataset::segment(Split split, int64_t index) const {
  SegmentView view = base_.segment(split, index);
  view.text_feature = features_[size_t(split)].at(size_t(index)).data();
  return view;
}

}  // namespace gesturegen
