#pragma once
// A whole number written as the entire text (an optional '-' and digits, nothing around them),
// for the command-line and environment values each reader checks against its own limits.
#include <charconv>
#include <optional>
#include <string_view>

namespace gesturegen {

inline std::optional<int> whole_number(std::string_view text) {
  int value = 0;
  const char* last = text.data() + text.size();
  const auto [end, error] = std::from_chars(text.data(), last, value);
  if (text.empty() || error != std::errc() || end != last) return std::nullopt;
  return value;
}

}  // namespace gesturegen
