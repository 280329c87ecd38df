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

// check_json_limits, then the parse. Every error is an InputError naming `source` and the line of
// the fault, after `where` when the text is one field of a larger file (a safetensors header,
// "__metadata__.config"): NaN/Infinity literals (which Python's json module writes but JSON does
// not allow), numbers beyond double's range (1e999) and any other syntax error (nlohmann's reason).
nlohmann::json parse_json_text(std::string_view text, const std::string& source, const std::string& where = "");

// read_whole_file (an InputError for a missing or unreadable file), then parse_json_text.
nlohmann::json read_json_file(const std::filesystem::path& path);

}  // namespace gesturegen
