#pragma once
// The mean of a network's weights over the last epochs of the GAN stage
// (training.average_last_epochs; docs/model.md "Averaged weights"). GAN training does not settle:
// the generator's semantic error swings by up to 0.15 from one epoch to the next, and the mean of
// the weights of several epochs (Polyak averaging, as in stochastic weight averaging) does better
// than the epochs it averages.
//
// What is averaged: every floating-point parameter and buffer (BatchNorm statistics included),
// except the dictionary's memory, which is data, not weights: a slot's key and value are
// averaged only over the epochs in which the same training segment held the slot (with δ = 0 and
// one slot per segment that is every epoch; a slot taken over by another segment starts its mean
// again), and the averaged keys are normalised, as every key is. Integer buffers (ages, writers,
// BatchNorm counters) are the last epoch's.
//
// The trainer adds the network's state after each epoch of the window, writes the average into
// model.safetensors, and keeps training the live weights; the sums travel in the checkpoint, so
// a resumed run averages exactly as an uninterrupted one.
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include <torch/torch.h>

#include "core/model/gesture_network.h"

namespace gesturegen {

class WeightAverage {
 public:
  // Adds the network's current state as one more epoch.
  void add(GestureNetwork& network);
  int64_t epochs() const { return epochs_; }

  // Runs `use` while the network holds the average (it must have been added to at least once),
  // then puts the live state back.
  void with_average(GestureNetwork& network, const std::function<void()>& use) const;

  // The sums as checkpoint tensors (names under "training.average."), and back: take() checks
  // every sum against the network's tensors and throws InputError naming `source` (the
  // checkpoint) and the tensor when one is missing or of another shape.
  void put(std::map<std::string, torch::Tensor>& tensors) const;
  void take(GestureNetwork& network, const std::map<std::string, torch::Tensor>& tensors, int64_t epochs,
            const std::string& source);

 private:
  int64_t epochs_ = 0;
  std::map<std::string, torch::Tensor> sums_;  // float64, one per averaged tensor
  torch::Tensor slot_epochs_;                  // per dictionary slot: epochs in its key/value sums
  torch::Tensor slot_writer_;                  // per dictionary slot: the segment that wrote it last
};

}  // namespace gesturegen
