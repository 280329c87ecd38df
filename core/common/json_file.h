#pragma once
// The one way to read a JSON file: every reader of a JSON format (clips, bone maps, configs,
// manifests, studies, answers) starts here, so a broken file always gets the same clear error.
#include <filesystem>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace gesturegen {

// Throws InputError naming `source` for JSON text longer than limits::kMaxJsonBytes or nesting
// arrays and objects deeper than limits::kMaxJsonDepth (core/common/input_limits.h). Every parse
// of outside JSON calls it first: nlohmann parses any depth, but printing or copying a value
// 100,000 levels deep recurses that deep and overflows the stack.
void check_json_limits(std::string_view text, const std::string& source);

// check_json_limits, then the parse, with read_json_file's messages.
nlohmann::json parse_json_text(std::string_view text, const std::string& source);

// Throws InputError naming the file for a missing or unreadable file, for NaN/Infinity literals
// (which Python's json module writes but JSON does not allow), and for any other syntax error
// (with nlohmann's position and reason).
nlohmann::json read_json_file(const std::filesystem::path& path);

}  // namespace gesturegen
