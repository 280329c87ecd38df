#include "core/common/json_file.h"

#include <algorithm>
#include <string>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/input_limits.h"

namespace gesturegen {

void check_json_limits(std::string_view text, const std::string& source) {
  if (text.size() > limits::kMaxJsonBytes)
    throw InputError(source, "", "is " + std::to_string(text.size()) + " bytes of JSON, more than the " +
                                     std::to_string(limits::kMaxJsonBytes >> 20) + " MiB this reader accepts");
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') ++i;  // an escaped character, possibly a quote
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limits::kMaxJsonDepth)
        throw InputError(source, "byte " + std::to_string(i + 1),
                         "nests arrays and objects more than " + std::to_string(limits::kMaxJsonDepth) +
                             " deep; no gesturegen format does");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

namespace {

// "line N" of the byte offset, after `where` when given.
std::string line_of(std::string_view text, size_t byte, const std::string& where) {
  const size_t end = std::min(byte, text.size());
  const std::string line = "line " + std::to_string(1 + std::count(text.begin(), text.begin() + long(end), '\n'));
  return where.empty() ? line : where + ", " + line;
}

// nlohmann's message without its "[json.exception.parse_error.101] " prefix.
std::string reason_of(const nlohmann::json::exception& error) {
  std::string message = error.what();
  if (const size_t bracket = message.find("] "); message.rfind("[json.", 0) == 0 && bracket != std::string::npos)
    message = message.substr(bracket + 2);
  return message;
}

}  // namespace

nlohmann::json parse_json_text(std::string_view text, const std::string& source, const std::string& where) {
  check_json_limits(text, where.empty() ? source : source + " (" + where + ")");
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    const size_t at = error.byte > 0 ? error.byte - 1 : 0;
    const std::string_view around = text.substr(std::min(at >= 8 ? at - 8 : 0, text.size()), 16);
    if (around.find("NaN") != std::string::npos || around.find("Infinity") != std::string::npos)
      throw InputError(source, line_of(text, at, where), "holds NaN or Infinity; the file's numbers must be finite");
    throw InputError(source, line_of(text, at, where), "is not valid JSON: " + reason_of(error));
  } catch (const nlohmann::json::out_of_range& error) {  // a number beyond double's range, 1e999
    throw InputError(source, where, "is not valid JSON: " + reason_of(error));
  }
}

nlohmann::json read_json_file(const std::filesystem::path& path) {
  return parse_json_text(read_whole_file(path, limits::kMaxJsonBytes), path.string());
}

}  // namespace gesturegen
