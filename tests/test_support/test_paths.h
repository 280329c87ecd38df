#pragma once
// Where tests find things. Paths come from the environment ctest sets (tests/CMakeLists.txt).
#include <filesystem>
#include <optional>

namespace gesturegen::test {

std::filesystem::path source_dir();
std::filesystem::path build_dir();

// A fresh, empty folder for one test under build_dir()/test-scratch, removed by the next call
// with the same name.
std::filesystem::path scratch_dir(const std::string& name);

// The optional folder of third-party samples (../shared/data), or nullopt when it is absent.
// Tests that use it call GTEST_SKIP() when it is absent.
std::optional<std::filesystem::path> shared_data_dir();

}  // namespace gesturegen::test
