#pragma once
// The loss terms of one "gan"-stage step (trainer.h lists the step's order): the generator's
// prediction and its weighted terms, and the adversarial loss both the discriminator and the
// generator are trained on. training_run.cpp adds the terms up and takes the optimiser steps.
#include <optional>
#include <vector>

#include <torch/torch.h>

#include "core/model/gesture_network.h"
#include "core/train/segment_batch.h"

namespace gesturegen {

// The generator side of a step. The memory GAN: L1, the smoothness terms its config weights and
// the triplet loss, with the dictionary read but not yet updated; a baseline family: its own
// training_step. The adversarial term is the caller's (it needs the discriminator's step first).
struct GeneratorStep {
  torch::Tensor poses;
  std::vector<LossTerm> losses;
  std::optional<DictionaryLookup> lookup;  // what the memory GAN read (its query is written back)
  torch::Tensor target_value;              // the pose encoder's latent of the target (memory GAN only)
};

// Sets batch.inputs' reader clips and word features for the read; counts the read in `retrieval`.
GeneratorStep generator_step(GestureNetwork& network, SegmentBatch& batch, const TrainingConfig& t,
                             RetrievalStats& retrieval);

// The discriminator's loss on `logits` for real (`real`) or generated poses. Log: the paper's
// −log D(y) / −log(1 − D(ŷ)) for D, −log D(ŷ) (non-saturating) for G; LSGAN: squared error of
// the sigmoid against 1 or 0.
torch::Tensor adversarial_target_loss(const torch::Tensor& logits, bool real, AdversarialLoss kind);

}  // namespace gesturegen
