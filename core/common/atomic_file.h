#pragma once
// Writers never leave a half-written file where a good one was: they write to a temporary file
// beside the target and rename it over the target only once everything was written.
#include <filesystem>
#include <functional>
#include <string>

namespace gesturegen {

// Calls write(temp_path) and then renames temp_path to target. If write throws, the temporary
// file is removed, the target is untouched and the exception propagates.
void write_file_atomically(const std::filesystem::path& target,
                           const std::function<void(const std::filesystem::path& temp_path)>& write);

// Convenience for text and small binary blobs.
void write_text_atomically(const std::filesystem::path& target, const std::string& contents);

// Reads a whole file; throws InputError naming the file when it is missing or unreadable.
std::string read_whole_file(const std::filesystem::path& path);

}  // namespace gesturegen
