// ModelWeights (core/runtime/model_weights.h) reads a file lazily: the file stays mapped, a tensor
// is converted when first asked for, float32 tensors are read in place. What a reader sees must
// not depend on that: the same values whatever the dtype and the order of requests, each name
// listed once, and the same errors naming the file and the tensor.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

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

namespace {

// An IEEE 754 half's value from its bits, by the format's definition.
float half_value(uint16_t bits) {
  const int sign = bits >> 15, exponent = (bits >> 10) & 0x1f, mantissa = bits & 0x3ff;
  const double magnitude = exponent == 0 ? std::ldexp(mantissa, -24) : std::ldexp(1024 + mantissa, exponent - 25);
  return float(sign ? -magnitude : magnitude);
}

}  // namespace

TEST(ModelWeights, RowsAreReadWhereTheFileHoldsThemAndFloat16RowsWidenExactly) {
  // 3 rows of 11 halves (neither a row nor the whole a multiple of the eight values one
  // conversion instruction takes): ones, a negative, the smallest subnormal, the largest finite.
  std::vector<int16_t> bits;
  for (int i = 0; i < 33; ++i) {
    const uint16_t pattern[] = {0x3c00, 0xc000, 0x0001, 0x7bff, 0x3555, 0x8400, 0x2e66};
    bits.push_back(int16_t(pattern[i % 7] ^ (i / 7)));
  }
  SafetensorsFile file;
  file.tensors["table.f16"] = torch::tensor(bits, torch::kInt16).view(torch::kFloat16).reshape({3, 11});
  file.tensors["table.f32"] = torch::arange(12, torch::kFloat32).reshape({4, 3}) / 8;
  const auto path = test::scratch_dir("model_weights_rows") / "rows.safetensors";
  write_safetensors(path, file);
  const ModelWeights weights = ModelWeights::read(path);

  const FloatRows halves = weights.float_rows("table.f16", {3, 11});
  EXPECT_EQ(halves.rows(), 3);
  EXPECT_EQ(halves.columns(), 11);
  std::vector<float> row(11);
  for (int r = 0; r < 3; ++r) {
    halves.read_row(r, row.data());
    for (int c = 0; c < 11; ++c) EXPECT_EQ(row[size_t(c)], half_value(uint16_t(bits[size_t(r * 11 + c)]))) << r << ", " << c;
  }
  // The whole tensor widened at once agrees value for value.
  const std::vector<float>& whole = weights.floats("table.f16", {3, 11}).values;
  for (size_t i = 0; i < whole.size(); ++i) EXPECT_EQ(whole[i], half_value(uint16_t(bits[i]))) << i;

  const FloatRows singles = weights.float_rows("table.f32", {4, 3});
  std::vector<float> three(3);
  singles.read_row(2, three.data());
  EXPECT_EQ(three, (std::vector<float>{0.75f, 0.875f, 1.f}));
  // Another shape is refused naming the file and the tensor, as every other read is.
  const std::string refused = error_of([&] { weights.float_rows("table.f16", {11, 3}); });
  EXPECT_NE(refused.find(path.string()), std::string::npos) << refused;
  EXPECT_NE(refused.find("table.f16"), std::string::npos) << refused;
}
