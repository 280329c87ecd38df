#pragma once
// The resume-equivalence check every trainable family shares: a run stopped after some batches
// and resumed must end with exactly the weights and buffers of a run that never stopped.
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "core/model_files/checkpoint.h"
#include "core/train/trainer.h"
#include "test_support/test_paths.h"

namespace gesturegen::test {

inline void expect_same_tensors(GestureNetwork& a, GestureNetwork& b) {
  auto pb = b->named_parameters();
  for (const auto& item : a->named_parameters()) EXPECT_TRUE(torch::equal(item.value(), pb[item.key()])) << item.key();
  auto bb = b->named_buffers();
  for (const auto& item : a->named_buffers()) EXPECT_TRUE(torch::equal(item.value(), bb[item.key()])) << item.key();
}

// `name` keeps the scratch folders of different callers apart.
inline void expect_resume_matches_uninterrupted(const ModelConfig& config, const Dataset& data, const std::string& name,
                                                int stop_after_batches) {
  TrainOptions straight;
  straight.run_dir = scratch_dir(name + "_straight");
  train_model(config, data, straight);

  TrainOptions stopped;
  stopped.run_dir = scratch_dir(name + "_stopped");
  int batches = 0;
  stopped.should_stop = [&] { return ++batches == stop_after_batches; };
  ASSERT_TRUE(train_model(config, data, stopped).stopped_early);
  TrainOptions resumed = stopped;
  resumed.should_stop = nullptr;
  resumed.resume = true;
  ASSERT_FALSE(train_model(config, data, resumed).stopped_early);

  auto a = load_checkpoint(straight.run_dir / "model.safetensors").network;
  auto b = load_checkpoint(stopped.run_dir / "model.safetensors").network;
  expect_same_tensors(a, b);
}

}  // namespace gesturegen::test
