// A pretrained audio encoder start: the tensors of another model (checkpoint names) or of the
// encoder alone (bare names) land in the new network exactly; a file of another size is refused
// naming the tensor.
#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/model_files/checkpoint.h"
#include "core/model_files/safetensors.h"
#include "core/train/pretrained_start.h"
#include "test_support/test_paths.h"

using namespace gesturegen;

namespace {
ModelConfig tiny_ast(uint64_t seed) {
  ModelConfig c = read_model_config(test::source_dir() / "assets" / "configs" / "tiny.json");
  c.generator.backbone = AudioBackbone::AST;
  c.training.seed = seed;
  return c;
}

void expect_same_encoder(GestureNetwork& a, GestureNetwork& b) {
  auto pa = a->generator()->audio_encoder()->named_parameters();
  auto pb = b->generator()->audio_encoder()->named_parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (const auto& item : pa) EXPECT_TRUE(torch::equal(item.value(), pb[item.key()])) << item.key();
}
}  // namespace

TEST(PretrainedStart, AnotherModelsCheckpointFillsTheAudioEncoder) {
  GestureNetwork source(tiny_ast(1)), target(tiny_ast(2));
  const auto path = test::scratch_dir("pretrained_checkpoint") / "source.safetensors";
  save_checkpoint(path, source);
  auto first = target->generator()->audio_encoder()->named_parameters().begin()->value().clone();
  const int64_t copied = load_pretrained_part(*target->generator()->audio_encoder(), "generator.audio_encoder.", path);
  EXPECT_GT(copied, 0);
  expect_same_encoder(source, target);
  EXPECT_FALSE(torch::equal(first, target->generator()->audio_encoder()->named_parameters().begin()->value()));
  // The rest of the network keeps its own start.
  EXPECT_FALSE(torch::equal(source->generator()->decoder()->parameters()[0], target->generator()->decoder()->parameters()[0]));
}

TEST(PretrainedStart, BareTensorNamesWork) {
  GestureNetwork source(tiny_ast(3)), target(tiny_ast(4));
  SafetensorsFile file;
  for (const auto& item : source->generator()->audio_encoder()->named_parameters()) file.tensors[item.key()] = item.value().detach();
  for (const auto& item : source->generator()->audio_encoder()->named_buffers()) file.tensors[item.key()] = item.value();
  const auto path = test::scratch_dir("pretrained_bare") / "encoder.safetensors";
  write_safetensors(path, file);
  load_pretrained_part(*target->generator()->audio_encoder(), "generator.audio_encoder.", path);
  expect_same_encoder(source, target);
}

TEST(PretrainedStart, AnEncoderOfAnotherSizeOrAMissingFileIsRefused) {
  ModelConfig wider = tiny_ast(5);
  wider.generator.ast.model_dims *= 2;
  GestureNetwork source(wider), target(tiny_ast(6));
  const auto path = test::scratch_dir("pretrained_wrong") / "wider.safetensors";
  save_checkpoint(path, source);
  try {
    load_pretrained_part(*target->generator()->audio_encoder(), "generator.audio_encoder.", path);
    FAIL() << "a wider encoder was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has shape"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("generator.audio_encoder."), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_pretrained_part(*target->generator()->audio_encoder(), "generator.audio_encoder.",
                                    test::scratch_dir("pretrained_wrong") / "absent.safetensors"),
               InputError);
}
