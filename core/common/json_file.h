#pragma once
// The one way to read a JSON file: every reader of a JSON format (clips, bone maps, configs,
// manifests, studies, answers) starts here, so a broken file always gets the same clear error.
#include <filesystem>

#include <nlohmann/json.hpp>

namespace gesturegen {

// Throws InputError naming the file for a missing or unreadable file, for NaN/Infinity literals
// (which Python's json module writes but JSON does not allow), and for any other syntax error
// (with nlohmann's position and reason).
nlohmann::json read_json_file(const std::filesystem::path& path);

}  // namespace gesturegen
