#pragma once
// The speech `generate` and `demo` read from their options (core/speech/speech.h): read once,
// transcribed when its transcript is plain text or missing (unless --no-transcribe), with the CLI
// saying which happened; words the step found are written beside the clip (CLIP.words.json) for
// the user to correct and pass back as --transcript.
#include <filesystem>
#include <string>

#include "core/cli/speech_options.h"
#include "core/speech/speech.h"

namespace gesturegen::cli {

// Prints "COMMAND: STAGE… N %" to stderr at every tenth of a pass.
SpeechProgress print_speech_progress(const std::string& command);

// The request the options make (its one check is check_speech_request's).
SpeechRequest speech_request(const SpeechOptions& options);

// Reads the request's speech for a clip to be written at `clip_path`, reporting as `command`.
Speech read_command_speech(const SpeechRequest& request, const std::filesystem::path& clip_path,
                           const std::string& command);

}  // namespace gesturegen::cli
