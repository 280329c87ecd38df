#pragma once
// Small configs of the baseline families for tests: each family's preset (so the family, its
// loss terms and the dictionary being off come from the shipped file) with the sizes shrunk,
// and the pose autoencoder and training sections of tiny.json (as the memory-gan tests use).
#include <string>

#include "core/model/model_config.h"
#include "test_support/test_paths.h"

namespace gesturegen::test {

inline ModelConfig config_file(const std::string& name) {
  return read_model_config(source_dir() / "assets" / "configs" / (name + ".json"));
}

inline std::string preset_of(ModelFamily family) {
  switch (family) {
    case ModelFamily::Seq2Seq: return "seq2seq";
    case ModelFamily::JointEmbedding: return "joint-embedding";
    case ModelFamily::Trimodal: return "trimodal";
    case ModelFamily::MemoryGan: break;
  }
  return "tiny";
}

inline ModelConfig tiny_baseline(ModelFamily family) {
  ModelConfig c = config_file(preset_of(family));
  const ModelConfig tiny = config_file("tiny");
  c.name = "tiny-" + c.name;
  c.pose_autoencoder = tiny.pose_autoencoder;
  c.discriminator = tiny.discriminator;
  const double regression_weight = c.baseline.regression_weight;
  c.training = tiny.training;
  c.training.generator_learning_rate = 0.003;
  c.training.adversarial_weight = 1.0;
  auto& b = c.baseline;
  b.regression_weight = regression_weight;
  b.hidden = 24;
  b.layers = 2;
  b.word_embedding_dims = 8;
  b.embedding_dims = 8;
  b.text_channels = 12;
  b.text_levels = 2;
  b.speaker_count = 4;
  b.speaker_embedding_dims = 4;
  return c;
}

inline const ModelFamily kBaselineFamilies[] = {ModelFamily::Seq2Seq, ModelFamily::JointEmbedding, ModelFamily::Trimodal};

}  // namespace gesturegen::test
