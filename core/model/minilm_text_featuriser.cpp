#include "core/model/minilm_text_featuriser.h"

#include <stdexcept>

namespace gesturegen {

namespace {

// The batch as the encoder reads it: ids and the mask of real tokens, B × T int64.
std::pair<torch::Tensor, torch::Tensor> batch_tensors(const WordPieceBatch& batch) {
  const torch::Tensor ids = torch::tensor(batch.ids, torch::kInt64).view({batch.rows, batch.length});
  const torch::Tensor lengths = torch::tensor(batch.lengths, torch::kInt64).unsqueeze(1);
  const torch::Tensor mask = (torch::arange(batch.length, torch::kInt64).unsqueeze(0) < lengths).to(torch::kInt64);
  return {ids, mask};
}

std::vector<float> values_of(const torch::Tensor& t) {
  const torch::Tensor flat = t.to(torch::kFloat32).contiguous().view({-1});
  return {flat.data_ptr<float>(), flat.data_ptr<float>() + flat.numel()};
}

}  // namespace

MiniLmTextFeaturiser::MiniLmTextFeaturiser(MiniLmEncoder encoder, std::shared_ptr<const WordPieceTokenizer> tokenizer,
                                           int64_t batch_size)
    : SentenceEncoderFeaturiser(std::move(tokenizer), batch_size), encoder_(std::move(encoder)) {
  if (encoder_->config().hidden != kTextFeatureDims)
    throw std::invalid_argument("MiniLmTextFeaturiser: the encoder's embeddings are " + std::to_string(encoder_->config().hidden) +
                                "-d, text features " + std::to_string(kTextFeatureDims) + "-d");
}

std::vector<float> MiniLmTextFeaturiser::sentence_embeddings(const WordPieceBatch& batch) const {
  torch::NoGradGuard no_grad;
  const auto [ids, mask] = batch_tensors(batch);
  return values_of(encoder_->forward(ids, mask));
}

std::vector<float> MiniLmTextFeaturiser::token_states(const WordPieceBatch& batch) const {
  torch::NoGradGuard no_grad;
  const auto [ids, mask] = batch_tensors(batch);
  return values_of(encoder_->token_states(ids, mask));
}

}  // namespace gesturegen
