// --device names: cpu always; cuda and cuda:N only where this libtorch sees that GPU; other
// names refused with the option named.
#include <gtest/gtest.h>

#include "core/model/compute_device.h"
#include "test_support/input_error_of.h"

using namespace gesturegen;

namespace {

std::string refusal(const std::string& name) {
  return test::input_error_of([&] { compute_device(name); });
}

}  // namespace

TEST(ComputeDevice, CpuIsAlwaysThere) { EXPECT_EQ(compute_device("cpu"), torch::Device(torch::kCPU)); }

TEST(ComputeDevice, OtherNamesAreRefused) {
  for (const char* name : {"gpu", "CUDA", "cuda:", "cuda:x", "cuda:-1", "cuda:1x", "cpu:0", ""})
    EXPECT_EQ(refusal(name), std::string("--device: is '") + name + "'; use cpu, cuda or cuda:N") << name;
}

TEST(ComputeDevice, CudaNeedsAVisibleGpu) {
  if (torch::cuda::is_available()) {
    EXPECT_EQ(compute_device("cuda"), torch::Device(torch::kCUDA, 0));
    const std::string beyond = "cuda:" + std::to_string(torch::cuda::device_count());
    EXPECT_NE(refusal(beyond).find("CUDA GPU(s) are visible"), std::string::npos);
  } else {
    EXPECT_NE(refusal("cuda").find("--device: is cuda but this libtorch sees no CUDA GPU"), std::string::npos);
    EXPECT_NE(refusal("cuda:1").find("--device: is cuda:1 but this libtorch sees no CUDA GPU"), std::string::npos);
  }
}

TEST(ComputeDevice, DeviceOfAModuleIsItsFirstParameters) {
  torch::nn::Linear linear(2, 3);
  EXPECT_EQ(device_of(*linear), torch::Device(torch::kCPU));
  torch::nn::Sequential empty;
  EXPECT_EQ(device_of(*empty), torch::Device(torch::kCPU));
}
