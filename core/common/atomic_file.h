#pragma once
// Writers never leave a half-written file where a good one was: they write to a temporary file
// beside the target and rename it over the target only once everything was written.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include "core/common/input_limits.h"

namespace gesturegen {

// Calls write(temp_path) and then renames temp_path to target. If write throws, the temporary
// file is removed, the target is untouched and the exception propagates.
void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path& temp_path)>& write);

// Convenience for text and small binary blobs.
void write_text_atomically(const std::filesystem::path& target, const std::string& contents);

// Reads a whole file into one buffer (one copy: the file's size is known before reading).
// Throws InputError naming the file when it is missing, unreadable, a folder, or longer than
// max_bytes (a FIFO or a device is read up to that limit, never forever).
std::string read_whole_file(const std::filesystem::path& path, std::uint64_t max_bytes = limits::kMaxFileBytes);

}  // namespace gesturegen
