#include "test_support/test_paths.h"

#include <cstdlib>
#include <string>

namespace gesturegen::test {

namespace fs = std::filesystem;

static fs::path from_env(const char* name, const fs::path& fallback) {
  const char* value = std::getenv(name);
  return value && *value ? fs::path(value) : fallback;
}

fs::path source_dir() { return from_env("GESTUREGEN_SOURCE_DIR", GESTUREGEN_SOURCE_DIR); }
fs::path build_dir() { return from_env("GESTUREGEN_BUILD_DIR", GESTUREGEN_TEST_BUILD_DIR); }

fs::path scratch_dir(const std::string& name) {
  // Under the build folder, not a fixed /tmp name: two checkouts (or CI jobs) testing at once on
  // one machine must not wipe each other's files.
  const fs::path dir = build_dir() / "test-scratch" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::optional<fs::path> shared_data_dir() {
  const fs::path dir = from_env("GESTUREGEN_SHARED_DATA", GESTUREGEN_TEST_SHARED_DATA);
  if (fs::is_directory(dir)) return dir;
  return std::nullopt;
}

}  // namespace gesturegen::test
