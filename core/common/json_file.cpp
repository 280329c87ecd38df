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

nlohmann::json parse_json_text(std::string_view text, const std::string& source) {
  check_json_limits(text, source);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    const size_t at = error.byte > 0 ? error.byte - 1 : 0;
    const std::string_view around = text.substr(std::min(at >= 8 ? at - 8 : 0, text.size()), 16);
    if (around.find("NaN") != std::string::npos || around.find("Infinity") != std::string::npos)
      throw InputError(source, "byte " + std::to_string(error.byte),
                       "holds NaN or Infinity; the file's numbers must be finite");
    throw InputError(source, "", std::string("is not valid JSON (") + error.what() + ")");
  } catch (const nlohmann::json::out_of_range& error) {  // a number beyond double's range, 1e999
    throw InputError(source, "", std::string("is not valid JSON (") + error.what() + ")");
  }
}

nlohmann::json read_json_file(const std::filesystem::path& path) {
  return parse_json_text(read_whole_file(path, limits::kMaxJsonBytes), path.string());
}

}  // namespace gesturegen
