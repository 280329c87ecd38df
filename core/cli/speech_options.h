#pragma once
// The speech options `generate` and `demo` share, so they read the same and mean the same:
// --audio, --transcript, --no-transcribe and --text (which go together: check_speech_request).
#include <string>

#include <CLI/CLI.hpp>

namespace gesturegen::cli {

struct SpeechOptions {
  std::string audio, transcript, text;
  bool no_transcribe = false;
};

// Adds the options to `command`, filling `speech`. `text_help` says what --text speaks instead
// of (the commands differ in what happens without it).
void add_speech_options(CLI::App* command, SpeechOptions& speech, const std::string& text_help);

}  // namespace gesturegen::cli
