#include "core/model/minilm_text_featuriser.h"

#include <algorithm>
#include <cstring>
#include <functional>
#include <map>
#include <numeric>

#include "core/text/segment_sentence.h"

namespace gesturegen {

MiniLmTextFeaturiser::MiniLmTextFeaturiser(MiniLmEncoder encoder, std::shared_ptr<const WordPieceTokenizer> tokenizer,
                                           int64_t batch_size)
    : encoder_(std::move(encoder)), tokenizer_(std::move(tokenizer)), batch_size_(std::max<int64_t>(1, batch_size)) {}

TextFeature MiniLmTextFeaturiser::featurise(const std::vector<std::string>& words) const {
  return embed({segment_sentence(words)}).front();
}

std::vector<TextFeature> MiniLmTextFeaturiser::featurise_all(const std::vector<std::vector<std::string>>& segments) const {
  std::vector<std::string> sentences;
  sentences.reserve(segments.size());
  for (const auto& words : segments) sentences.push_back(segment_sentence(words));
  return embed(sentences);
}

void MiniLmTextFeaturiser::for_each_batch(const std::vector<std::vector<int64_t>>& ids,
                                          const std::function<void(const std::vector<size_t>&, const torch::Tensor&,
                                                                   const torch::Tensor&)>& encode) const {
  // Sorted by length, so a batch pads little.
  std::vector<size_t> order(ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ids[a].size() < ids[b].size(); });
  torch::NoGradGuard no_grad;
  for (size_t start = 0; start < order.size(); start += size_t(batch_size_)) {
    const std::vector<size_t> rows(order.begin() + long(start),
                                   order.begin() + long(std::min(order.size(), start + size_t(batch_size_))));
    int64_t length = 0;
    for (const size_t r : rows) length = std::max<int64_t>(length, int64_t(ids[r].size()));
    torch::Tensor batch_ids = torch::full({int64_t(rows.size()), length}, tokenizer_->pad_id(), torch::kInt64);
    torch::Tensor mask = torch::zeros({int64_t(rows.size()), length}, torch::kInt64);
    for (size_t j = 0; j < rows.size(); ++j) {
      const auto& row = ids[rows[j]];
      std::memcpy(batch_ids[int64_t(j)].data_ptr<int64_t>(), row.data(), row.size() * sizeof(int64_t));
      mask[int64_t(j)].narrow(0, 0, int64_t(row.size())).fill_(1);
    }
    encode(rows, batch_ids, mask);
  }
}

std::vector<TextFeature> MiniLmTextFeaturiser::embed(const std::vector<std::string>& sentences) const {
  std::vector<TextFeature> features(sentences.size(), TextFeature{});
  // Each distinct non-empty sentence is encoded once.
  std::map<std::string, std::vector<size_t>> where;
  for (size_t i = 0; i < sentences.size(); ++i)
    if (!sentences[i].empty()) where[sentences[i]].push_back(i);
  std::vector<std::vector<int64_t>> ids;
  std::vector<const std::vector<size_t>*> targets;
  for (const auto& [sentence, indices] : where) {
    ids.push_back(tokenizer_->encode(sentence));
    targets.push_back(&indices);
  }
  for_each_batch(ids, [&](const std::vector<size_t>& rows, const torch::Tensor& batch_ids, const torch::Tensor& mask) {
    const torch::Tensor embeddings = encoder_->forward(batch_ids, mask).to(torch::kFloat32).contiguous();
    for (size_t j = 0; j < rows.size(); ++j) {
      TextFeature feature;
      std::memcpy(feature.data(), embeddings[int64_t(j)].data_ptr<float>(), sizeof(float) * kTextFeatureDims);
      for (const size_t index : *targets[rows[j]]) features[index] = feature;
    }
  });
  return features;
}

}  // namespace gesturegen

namespace gesturegen {

namespace {

// One phrase as ids, and where each word's pieces sit among them.
struct PhraseTokens {
  std::vector<int64_t> ids;                     // [CLS] pieces… [SEP]
  std::vector<std::pair<int64_t, int64_t>> spans;  // per word: [first, end) into ids; empty span: no piece kept
};

}  // namespace

std::vector<TextFeature> MiniLmTextFeaturiser::words_in_context(const std::vector<std::vector<std::string>>& phrases) const {
  const WordPieceSettings& settings = tokenizer_->settings();
  const int64_t cls = tokenizer_->id_of(settings.cls_token), sep = tokenizer_->id_of(settings.sep_token);
  std::vector<PhraseTokens> tokens(phrases.size());
  std::vector<size_t> first_row(phrases.size() + 1, 0);
  for (size_t p = 0; p < phrases.size(); ++p) {
    PhraseTokens& t = tokens[p];
    t.ids.push_back(cls);
    for (const std::string& word : phrases[p]) {
      // The word's pieces as the whole tokenizer cuts it alone (encode adds [CLS] and [SEP]).
      const std::vector<int64_t> own = tokenizer_->encode(word);
      const int64_t begin = int64_t(t.ids.size());
      for (size_t i = 1; i + 1 < own.size() && int64_t(t.ids.size()) < settings.max_length - 1; ++i) t.ids.push_back(own[i]);
      t.spans.emplace_back(begin, int64_t(t.ids.size()));
    }
    t.ids.push_back(sep);
    first_row[p + 1] = first_row[p] + phrases[p].size();
  }
  std::vector<TextFeature> features(first_row.back(), TextFeature{});
  std::vector<std::vector<int64_t>> ids;
  for (const PhraseTokens& t : tokens) ids.push_back(t.ids);
  for_each_batch(ids, [&](const std::vector<size_t>& rows, const torch::Tensor& batch_ids, const torch::Tensor& mask) {
    const torch::Tensor states = encoder_->token_states(batch_ids, mask).to(torch::kFloat32).contiguous();
    for (size_t j = 0; j < rows.size(); ++j) {
      const size_t p = rows[j];
      for (size_t w = 0; w < tokens[p].spans.size(); ++w) {
        const auto [begin, end] = tokens[p].spans[w];
        if (end <= begin) continue;  // cut off by max_length: no piece, zeros
        const torch::Tensor pooled = states[int64_t(j)].narrow(0, begin, end - begin).mean(0);
        const torch::Tensor unit = (pooled / pooled.norm().clamp_min(1e-12)).contiguous();
        std::memcpy(features[first_row[p] + w].data(), unit.data_ptr<float>(), sizeof(float) * kTextFeatureDims);
      }
    }
  });
  return features;
}

}  // namespace gesturegen
