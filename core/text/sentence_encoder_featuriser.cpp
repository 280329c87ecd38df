#include "core/text/sentence_encoder_featuriser.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

#include "core/text/segment_sentence.h"

namespace gesturegen {

SentenceEncoderFeaturiser::SentenceEncoderFeaturiser(std::shared_ptr<const WordPieceTokenizer> tokenizer, int64_t batch_size)
    : tokenizer_(std::move(tokenizer)), batch_size_(std::max<int64_t>(1, batch_size)) {
  if (!tokenizer_) throw std::invalid_argument("SentenceEncoderFeaturiser: no tokenizer");
}

TextFeature SentenceEncoderFeaturiser::featurise(const std::vector<std::string>& words) const {
  return embed({segment_sentence(words)}).front();
}

std::vector<TextFeature> SentenceEncoderFeaturiser::featurise_all(const std::vector<std::vector<std::string>>& segments) const {
  std::vector<std::string> sentences;
  sentences.reserve(segments.size());
  for (const auto& words : segments) sentences.push_back(segment_sentence(words));
  return embed(sentences);
}

void SentenceEncoderFeaturiser::for_each_batch(
    const std::vector<std::vector<int64_t>>& ids,
    const std::function<void(const std::vector<size_t>&, const WordPieceBatch&)>& encode) const {
  std::vector<size_t> order(ids.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return ids[a].size() < ids[b].size(); });
  for (size_t start = 0; start < order.size(); start += size_t(batch_size_)) {
    const std::vector<size_t> rows(order.begin() + long(start),
                                   order.begin() + long(std::min(order.size(), start + size_t(batch_size_))));
    WordPieceBatch batch;
    batch.rows = int64_t(rows.size());
    for (const size_t r : rows) batch.length = std::max<int64_t>(batch.length, int64_t(ids[r].size()));
    batch.ids.assign(size_t(batch.rows * batch.length), tokenizer_->pad_id());
    for (size_t j = 0; j < rows.size(); ++j) {
      const auto& row = ids[rows[j]];
      std::copy(row.begin(), row.end(), batch.ids.begin() + long(j) * batch.length);
      batch.lengths.push_back(int64_t(row.size()));
    }
    encode(rows, batch);
  }
}

std::vector<TextFeature> SentenceEncoderFeaturiser::embed(const std::vector<std::string>& sentences) const {
  std::vector<TextFeature> features(sentences.size(), TextFeature{});
  std::map<std::string, std::vector<size_t>> where;
  for (size_t i = 0; i < sentences.size(); ++i)
    if (!sentences[i].empty()) where[sentences[i]].push_back(i);
  std::vector<std::vector<int64_t>> ids;
  std::vector<const std::vector<size_t>*> targets;
  for (const auto& [sentence, indices] : where) {
    ids.push_back(tokenizer_->encode(sentence));
    targets.push_back(&indices);
  }
  for_each_batch(ids, [&](const std::vector<size_t>& rows, const WordPieceBatch& batch) {
    const std::vector<float> embeddings = sentence_embeddings(batch);
    for (size_t j = 0; j < rows.size(); ++j) {
      TextFeature feature;
      std::copy_n(embeddings.begin() + long(j) * kTextFeatureDims, kTextFeatureDims, feature.begin());
      for (const size_t index : *targets[rows[j]]) features[index] = feature;
    }
  });
  return features;
}

namespace {

// One phrase as ids, and where each word's pieces sit among them.
struct PhraseTokens {
  std::vector<int64_t> ids;                        // [CLS] pieces… [SEP]
  std::vector<std::pair<int64_t, int64_t>> spans;  // per word: [first, end) into ids; empty span: no piece kept
};

}  // namespace

std::vector<TextFeature> SentenceEncoderFeaturiser::words_in_context(const std::vector<std::vector<std::string>>& phrases) const {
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
  for_each_batch(ids, [&](const std::vector<size_t>& rows, const WordPieceBatch& batch) {
    const std::vector<float> states = token_states(batch);
    for (size_t j = 0; j < rows.size(); ++j) {
      const size_t p = rows[j];
      for (size_t w = 0; w < tokens[p].spans.size(); ++w) {
        const auto [begin, end] = tokens[p].spans[w];
        if (end <= begin) continue;  // cut off by max_length: no piece, zeros
        std::array<double, kTextFeatureDims> pooled{};
        for (int64_t t = begin; t < end; ++t) {
          const float* state = states.data() + (int64_t(j) * batch.length + t) * kTextFeatureDims;
          for (int d = 0; d < kTextFeatureDims; ++d) pooled[size_t(d)] += state[d];
        }
        double length = 0;
        for (double& v : pooled) {
          v /= double(end - begin);
          length += v * v;
        }
        const double scale = 1.0 / std::max(std::sqrt(length), 1e-12);
        TextFeature& feature = features[first_row[p] + w];
        for (int d = 0; d < kTextFeatureDims; ++d) feature[size_t(d)] = float(pooled[size_t(d)] * scale);
      }
    }
  });
  return features;
}

}  // namespace gesturegen
