#include "core/common/input_warning.h"

#include <cstdio>
#include <mutex>

namespace gesturegen {

namespace {

std::mutex& sink_mutex() {
  static std::mutex mutex;
  return mutex;
}

InputWarningSink& current_sink() {
  static InputWarningSink sink;
  return sink;
}

}  // namespace

void report_input_warning(const std::string& source, const std::string& field, const std::string& problem) {
  std::string message = source;
  if (!field.empty()) message += ": " + field;
  message += ": " + problem;
  InputWarningSink sink;
  {
    std::lock_guard<std::mutex> lock(sink_mutex());
    sink = current_sink();
  }
  if (sink) {
    sink(message);
  } else {
    std::fprintf(stderr, "gesturegen: warning: %s\n", message.c_str());
  }
}

InputWarningSink set_input_warning_sink(InputWarningSink sink) {
  std::lock_guard<std::mutex> lock(sink_mutex());
  InputWarningSink previous = std::move(current_sink());
  current_sink() = std::move(sink);
  return previous;
}

}  // namespace gesturegen
