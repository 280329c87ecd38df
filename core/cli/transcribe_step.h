#pragma once
// The transcribe step `generate` and `demo` share (core/speech/generation_transcript.h): speech
// whose transcript is plain text or missing is transcribed, the timed words are written beside
// the clip (CLIP.words.json) and the request then reads them; the CLI says which happened.
#include <filesystem>
#include <string>

#include "core/generate/clip_generation.h"
#include "core/speech/sphinx_decoder.h"

namespace gesturegen::cli {

// Prints "COMMAND: STAGE… N %" to stderr at every tenth of a pass.
SpeechProgress print_speech_progress(const std::string& command);

// When request.audio is set and request.transcript is missing or plain text: transcribes (unless
// `no_transcribe`) and points request.transcript at the words written beside `clip_path`.
void transcribe_request(ClipRequest& request, const std::filesystem::path& clip_path, bool no_transcribe,
                        const std::string& command);

}  // namespace gesturegen::cli
