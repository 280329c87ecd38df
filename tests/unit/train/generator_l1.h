#pragma once
// The generator's L1 on a split, as the trainer's validation measures it (evaluation.h: seed =
// the first ground-truth frames, eval mode, memory read only).
#include "core/train/evaluation_network.h"

namespace gesturegen::test {

inline double generator_l1(GestureNetwork& network, const Dataset& data, Split split) {
  EvaluationOptions options;
  options.splits = {split};
  options.batch_size = 8;
  return evaluate_network(network, data, "dataset", options).l1;
}

}  // namespace gesturegen::test
