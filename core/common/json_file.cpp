#include "core/common/json_file.h"

#include <string>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"

namespace gesturegen {

nlohmann::json read_json_file(const std::filesystem::path& path) {
  const std::string text = read_whole_file(path);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& error) {
    const size_t at = error.byte > 0 ? error.byte - 1 : 0;
    const std::string around = text.substr(at >= 8 ? at - 8 : 0, 16);
    if (around.find("NaN") != std::string::npos || around.find("Infinity") != std::string::npos)
      throw InputError(path.string(), "byte " + std::to_string(error.byte),
                       "holds NaN or Infinity; the file's numbers must be finite");
    throw InputError(path.string(), "", std::string("is not valid JSON (") + error.what() + ")");
  }
}

}  // namespace gesturegen
