// Checkpoints: save → load gives identical outputs and memory; files of another version,
// architecture, or with wrong-size tensors are refused naming the field; safetensors layout.
#include <gtest/gtest.h>

#include <fstream>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/model_files/checkpoint.h"
#include "core/model_files/safetensors.h"
#include "test_support/model_inputs.h"
#include "test_support/test_paths.h"

using namespace gesturegen;

namespace {
ModelConfig tiny() { return read_model_config(test::source_dir() / "assets" / "configs" / "tiny.json"); }

std::string load_error(const std::filesystem::path& path) {
  try {
    load_checkpoint(path);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

// Rewrites one metadata entry of a saved checkpoint.
void edit_metadata(const std::filesystem::path& path, const std::string& key, const std::string& value) {
  SafetensorsFile file = read_safetensors(path);
  file.metadata[key] = value;
  write_safetensors(path, file);
}
}  // namespace

TEST(Checkpoint, SaveThenLoadGivesIdenticalOutputsAndMemory) {
  GestureNetwork net(tiny());
  {
    torch::NoGradGuard no_grad;
    net->dictionary()->ages().fill_(17);
    net->dictionary()->ages()[3] = 2;
  }
  net->eval();
  auto mel = torch::rand({2, 128, 70}) * -80, text = torch::randn({2, 384}), seed = torch::randn({2, 4, 27});
  auto before = net->generate(test::segment_inputs(2, mel, text, seed)).poses;
  const auto path = test::scratch_dir("checkpoint_round_trip") / "m.safetensors";
  save_checkpoint(path, net);
  auto loaded = load_checkpoint(path).network;
  loaded->eval();
  EXPECT_TRUE(torch::equal(loaded->generate(test::segment_inputs(2, mel, text, seed)).poses, before));
  EXPECT_TRUE(torch::equal(loaded->dictionary()->keys(), net->dictionary()->keys()));
  EXPECT_TRUE(torch::equal(loaded->dictionary()->values(), net->dictionary()->values()));
  EXPECT_TRUE(torch::equal(loaded->dictionary()->ages(), net->dictionary()->ages()));
  EXPECT_EQ(loaded->dictionary()->rng_state(), net->dictionary()->rng_state());
}

TEST(Checkpoint, FileIsSafetensorsWithHeaderLengthJsonAndPackedData) {
  GestureNetwork net(tiny());
  const auto path = test::scratch_dir("checkpoint_layout") / "m.safetensors";
  save_checkpoint(path, net);
  const std::string bytes = read_whole_file(path);
  uint64_t n = 0;
  for (int i = 0; i < 8; ++i) n |= uint64_t(uint8_t(bytes[i])) << (8 * i);
  ASSERT_LT(n, bytes.size());
  EXPECT_EQ((8 + n) % 8, 0u);
  auto header = nlohmann::json::parse(bytes.substr(8, n));
  EXPECT_EQ(header["__metadata__"]["format"], "gesturegen-checkpoint");
  EXPECT_EQ(header["__metadata__"]["format_version"], "1");
  EXPECT_EQ(header["dictionary.ages"]["dtype"], "I64");
  EXPECT_EQ(header["dictionary.keys"]["shape"], (std::vector<int64_t>{256, 16}));
  uint64_t total = 0;
  for (const auto& [name, entry] : header.items())
    if (name != "__metadata__") total += entry["data_offsets"][1].get<uint64_t>() - entry["data_offsets"][0].get<uint64_t>();
  EXPECT_EQ(total, bytes.size() - 8 - n);
  // The model config in the header parses back to the same architecture.
  auto config = parse_model_config(nlohmann::json::parse(header["__metadata__"]["model_config"].get<std::string>()), "h");
  EXPECT_EQ(architecture_json(config), architecture_json(tiny()));
}

TEST(Checkpoint, AnotherFormatVersionIsRefused) {
  GestureNetwork net(tiny());
  const auto path = test::scratch_dir("checkpoint_version") / "m.safetensors";
  save_checkpoint(path, net);
  edit_metadata(path, "format_version", "2");
  const std::string error = load_error(path);
  EXPECT_NE(error.find("m.safetensors: __metadata__.format_version: is 2"), std::string::npos) << error;
}

TEST(Checkpoint, AnotherArchitectureIsRefused) {
  GestureNetwork net(tiny());
  const auto path = test::scratch_dir("checkpoint_arch") / "m.safetensors";
  save_checkpoint(path, net);
  ModelConfig other = tiny();
  other.generator.decoder_channels = 48;
  GestureNetwork different(other);
  try {
    load_checkpoint_into(path, different);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("__metadata__.model_config: describes another architecture"), std::string::npos);
  }
}

TEST(Checkpoint, WrongSizeTensorIsRefusedNamingIt) {
  GestureNetwork net(tiny());
  const auto path = test::scratch_dir("checkpoint_shape") / "m.safetensors";
  save_checkpoint(path, net);
  SafetensorsFile file = read_safetensors(path);
  file.tensors["generator.seed_encoder.weight"] = torch::zeros({3, 3});
  write_safetensors(path, file);
  const std::string error = load_error(path);
  EXPECT_NE(error.find("header.generator.seed_encoder.weight.shape: is [3, 3]"), std::string::npos) << error;
  file.tensors.erase("generator.seed_encoder.weight");
  write_safetensors(path, file);
  EXPECT_NE(load_error(path).find("header.generator.seed_encoder.weight: is missing"), std::string::npos);
}

TEST(Checkpoint, TruncatedOrForeignFilesAreRefused) {
  const auto dir = test::scratch_dir("checkpoint_bad");
  write_text_atomically(dir / "short.safetensors", "abc");
  EXPECT_NE(load_error(dir / "short.safetensors").find("shorter than 8 bytes"), std::string::npos);
  GestureNetwork net(tiny());
  save_checkpoint(dir / "cut.safetensors", net);
  std::string bytes = read_whole_file(dir / "cut.safetensors");
  write_text_atomically(dir / "cut.safetensors", bytes.substr(0, bytes.size() - 100));
  EXPECT_NE(load_error(dir / "cut.safetensors").find("data_offsets"), std::string::npos) << load_error(dir / "cut.safetensors");
  EXPECT_NE(load_error(dir / "missing.safetensors").find("missing.safetensors"), std::string::npos);
  SafetensorsFile foreign;
  foreign.tensors["x"] = torch::zeros({2});
  write_safetensors(dir / "foreign.safetensors", foreign);
  EXPECT_NE(load_error(dir / "foreign.safetensors").find("__metadata__.format: is missing"), std::string::npos);
}
