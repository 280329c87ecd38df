#pragma once
// Problems in an input file that a reader works around rather than refuses, because using what
// is there is what the user wants (a WAV cut short: its header promises more samples than the
// file holds). The reader says so once, in InputError's words — "source: field: problem" — and
// goes on. By default the message goes to stderr as "gesturegen: warning: …"; the Python module
// or a test may route it elsewhere.
#include <functional>
#include <string>
#include <utility>

namespace gesturegen {

using InputWarningSink = std::function<void(const std::string& message)>;

// Composes "source: field: problem" (field may be empty) and hands it to the sink.
void report_input_warning(const std::string& source, const std::string& field, const std::string& problem);

// Installs `sink` (an empty function restores stderr) and returns the one it replaces.
InputWarningSink set_input_warning_sink(InputWarningSink sink);

// Installs a sink for its lifetime, then puts the previous one back.
class ScopedInputWarningSink {
 public:
  explicit ScopedInputWarningSink(InputWarningSink sink) : previous_(set_input_warning_sink(std::move(sink))) {}
  ~ScopedInputWarningSink() { set_input_warning_sink(std::move(previous_)); }
  ScopedInputWarningSink(const ScopedInputWarningSink&) = delete;
  ScopedInputWarningSink& operator=(const ScopedInputWarningSink&) = delete;

 private:
  InputWarningSink previous_;
};

}  // namespace gesturegen
