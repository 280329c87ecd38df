#pragma once
// What every fuzz target shares. A reader's correct answer to input it cannot use is an
// InputError; anything else that escapes — another exception, a crash, a hang, a sanitizer
// report, a leak — is a bug, and libFuzzer (or the replay driver) reports it.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "core/common/input_error.h"
#include "core/common/input_warning.h"

namespace gesturegen::fuzz {

inline std::string_view as_text(const uint8_t* data, size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

// Runs read(); an InputError is an accepted outcome, everything else propagates.
template <typename Read>
void read_or_refuse(Read&& read) {
  static const bool quiet = [] {
    // Warnings (a cut-short WAV) are an accepted outcome too; printing one per input would
    // only slow the fuzzer down.
    set_input_warning_sink([](const std::string&) {});
    return true;
  }();
  (void)quiet;
  try {
    read();
  } catch (const InputError&) {
  }
}

// A file holding the input, for readers that take a path. One per process, in /dev/shm when
// there is one (no disk writes per execution), removed at exit.
class InputFile {
 public:
  explicit InputFile(const std::string& name) {
    const char* shm = "/dev/shm";
    const std::filesystem::path base = std::filesystem::is_directory(shm) ? std::filesystem::path(shm)
                                                                          : std::filesystem::temp_directory_path();
    folder_ = base / ("gesturegen-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(folder_);
    path_ = folder_ / name;
  }
  ~InputFile() {
    std::error_code ignored;
    std::filesystem::remove_all(folder_, ignored);
  }
  const std::filesystem::path& write(const uint8_t* data, size_t size) {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    out.close();
    if (!out) std::abort();  // the harness itself failed, not the reader
    return path_;
  }
  const std::filesystem::path& folder() const { return folder_; }

 private:
  std::filesystem::path folder_, path_;
};

}  // namespace gesturegen::fuzz
