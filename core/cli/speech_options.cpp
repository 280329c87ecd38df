#include "core/cli/speech_options.h"

namespace gesturegen::cli {

void add_speech_options(CLI::App* command, SpeechOptions& speech, const std::string& text_help) {
  // Which options go together is checked once, for every front end, by check_speech_request
  // (core/speech/speech.h), not here.
  command->add_option("--audio", speech.audio, "Speech audio (WAV, FLAC, OGG; any rate, any channels)");
  command->add_option("--transcript", speech.transcript,
                      "Transcript of --audio: timed (JSON or TextGrid), or plain text to align to it");
  command->add_flag("--no-transcribe", speech.no_transcribe,
                    "Do not transcribe --audio: a plain-text or missing transcript gives the model no words");
  command->add_option("--text", speech.text, text_help);
}

}  // namespace gesturegen::cli
