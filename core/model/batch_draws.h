#pragma once
// The random numbers a training step draws inside the networks (dropout masks, the Trimodal
// speaker sample), drawn so that they belong to a row of the global batch and not to a rank: a
// data-parallel rank draws the numbers of the whole global batch and keeps its own rows
// (batch_shards.h), so rank R's rows get exactly the numbers a one-process run of the same
// global batch gives them, and every rank's generator advances alike. The draws come from
// libtorch's CPU generator, which the trainer seeds and keeps in step on every rank, and move to
// the tensor's device afterwards, so a run's numbers do not depend on its device either.
//
// torch's own dropout layers (torch::nn::Dropout, the dropout inside torch::nn::GRU and
// torch::nn::TransformerEncoder) draw per tensor, per rank; the networks use these instead:
// batch_dropout_layers.h runs those modules with batch_dropout in place of their own.
#include <cstdint>

#include <torch/torch.h>

namespace gesturegen {

// Inverted dropout as torch::dropout (zeros with probability p, the rest scaled by 1/(1−p)), in
// training only; `batch_dim` is the axis of `x` that indexes the batch's rows.
torch::Tensor batch_dropout(const torch::Tensor& x, double p, bool training, int64_t batch_dim = 0);

// Standard normal numbers shaped like `like`, whose rows lie along `batch_dim`.
torch::Tensor batch_randn_like(const torch::Tensor& like, int64_t batch_dim = 0);

}  // namespace gesturegen
