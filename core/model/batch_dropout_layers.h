#pragma once
// torch::nn::GRU and torch::nn::TransformerEncoder, run with batch_draws.h's dropout in place
// of their own (whose masks are drawn per rank). In eval mode these are the modules' own forward
// passes; in training they compute what those compute, with the masks drawn over the global
// batch. The modules keep their parameters and file names.
#include <ostream>
#include <tuple>

#include <torch/torch.h>

namespace gesturegen {

// torch::nn::Dropout (rows along dim 0), as a module for Sequential stacks.
class BatchDropoutImpl : public torch::nn::Cloneable<BatchDropoutImpl> {
 public:
  explicit BatchDropoutImpl(double p) : p_(p) {}
  void reset() override {}
  torch::Tensor forward(const torch::Tensor& x);
  void pretty_print(std::ostream& stream) const override;

 private:
  double p_;
};
TORCH_MODULE(BatchDropout);

// gru->forward(input, hx): dropout between layers (not after the last), as torch applies it; a
// GRU with one layer or no dropout is run by its own forward.
std::tuple<torch::Tensor, torch::Tensor> gru_with_batch_dropout(torch::nn::GRU gru, const torch::Tensor& input,
                                                                 const torch::Tensor& hx = {});

// encoder->forward(source) for a sequence-first source (S × N × E) without masks: each layer's
// attention-weight, residual and feed-forward dropouts, in the post-norm order of
// torch::nn::TransformerEncoderLayer.
torch::Tensor transformer_with_batch_dropout(torch::nn::TransformerEncoder encoder, const torch::Tensor& source);

}  // namespace gesturegen
