// ModelWeights (core/runtime/model_weights.h) reads a file lazily: the file stays mapped, a tensor
// is converted when first asked for, float32 tensors are read in place. What a reader sees must
// not depend on that: the same values whatever the dtype and the order of requests, each name
// listed once, and the same errors naming the file and the tensor.
#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/model_files/safetensors.h"
#include "core/runtime/model_weights.h"
#include "test_support/test_paths.h"

using namespace gesturegen;

namespace {

std::filesystem::path weights_file() {
  SafetensorsFile file;
  file.tensors["a.f32"] = torch::arange(6, torch::kFloat32).reshape({2, 3}) / 4;
  file.tensors["a.f16"] = (torch::arange(4, torch::kFloat32) / 8).to(torch::kFloat16);
  file.tensors["b.count"] = torch::tensor({7, -2}, torch::kInt32);
  file.metadata["note"] = "weights";
  const auto path = test::scratch_dir("model_weights") / "w.safetensors";
  write_safetensors(path, file);
  return path;
}

std::string error_of(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ModelWeights, ReadsEachDtypeAsItsValuesInPlaceOrConverted) {
  const ModelWeights weights = ModelWeights::read(weights_file());
  EXPECT_EQ(weights.metadata().at("note"), "weights");
  EXPECT_EQ(weights.names(), (std::vector<std::string>{"a.f16", "a.f32", "b.count"}));
  const float* in_place = weights.float_data("a.f32", {2, 3});
  EXPECT_EQ(std::vector<float>(in_place, in_place + 6), (std::vector<float>{0, 0.25f, 0.5f, 0.75f, 1, 1.25f}));
  EXPECT_EQ(weights.floats("a.f32", {2, 3}).values, std::vector<float>(in_place, in_place + 6));
  const float* widened = weights.float_data("a.f16", {4});
  EXPECT_EQ(std::vector<float>(widened, widened + 4), (std::vector<float>{0, 0.125f, 0.25f, 0.375f}));
  EXPECT_EQ(weights.whole_numbers("b.count", {2}).values, (std::vector<int64_t>{7, -2}));
  // Converted tensors are still listed once, and a scoped view sees its own part.
  EXPECT_EQ(weights.names(), (std::vector<std::string>{"a.f16", "a.f32", "b.count"}));
  EXPECT_EQ(weights.scoped("a.").names(), (std::vector<std::string>{"f16", "f32"}));
  EXPECT_EQ(weights.scoped("a.").shape_of("f32"), (std::vector<int64_t>{2, 3}));
  EXPECT_TRUE(weights.contains("b.count"));
  EXPECT_FALSE(weights.contains("a"));
}

TEST(ModelWeights, AWrongShapeAMissingTensorOrAWrongKindIsRefusedByName) {
  const auto path = weights_file();
  const ModelWeights weights = ModelWeights::read(path);
  const std::string shape = error_of([&] { weights.float_data("a.f32", {3, 2}); });
  EXPECT_NE(shape.find(path.string()), std::string::npos) << shape;
  EXPECT_NE(shape.find("a.f32"), std::string::npos) << shape;
  EXPECT_NE(shape.find("[2, 3]"), std::string::npos) << shape;
  EXPECT_NE(error_of([&] { weights.floats("a.missing", {1}); }).find("is missing"), std::string::npos);
  EXPECT_NE(error_of([&] { weights.float_data("b.count", {2}); }).find("holds whole numbers"), std::string::npos);
  EXPECT_NE(error_of([&] { weights.whole_numbers("a.f32", {2, 3}); }).find("is missing (whole numbers expected)"),
            std::string::npos);
  // A refused request converts nothing that a later right one would see differently.
  EXPECT_EQ(weights.floats("a.f32", {2, 3}).values.size(), 6u);
}
