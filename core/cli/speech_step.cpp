#include "core/cli/speech_step.h"

#include <fmt/core.h>

#include <memory>

#include "core/data/clip.h"
#include "core/text/transcript_io.h"

namespace gesturegen::cli {

SpeechProgress print_speech_progress(const std::string& command) {
  auto last = std::make_shared<std::pair<std::string, int>>("", -1);
  return [command, last](double fraction, const std::string& stage) {
    const int tenth = int(fraction * 10.0 + 1e-9);
    if (stage == last->first && tenth == last->second) return;
    *last = {stage, tenth};
    fmt::print(stderr, "{}: {}… {} %\n", command, stage, tenth * 10);
  };
}

SpeechRequest speech_request(const SpeechOptions& options) {
  SpeechRequest request;
  if (!options.audio.empty()) request.audio_file = options.audio;
  if (!options.transcript.empty()) request.transcript = options.transcript;
  if (!options.text.empty()) request.text = options.text;
  request.transcribe = !options.no_transcribe;
  return request;
}

namespace {

void report_words(const Speech& speech, const SpeechRequest& request, const std::filesystem::path& clip_path,
                  const std::string& command) {
  const std::string audio = request.audio_file ? request.audio_file->string() : "the audio";
  if (speech.words_from == WordsSource::None) {
    if (!request.transcript)
      fmt::print("{}: no transcript and --no-transcribe: the model sees no words\n", command);
    else
      fmt::print("{}: {} has no times and --no-transcribe: the model sees no words\n", command,
                 request.transcript->string());
    return;
  }
  if (!speech.transcription) return;  // timed words or the voice's: used as they are
  if (speech.words_from == WordsSource::Aligned)
    fmt::print("{}: {} has no times: aligned its words to {}\n", command, request.transcript->string(), audio);
  else
    fmt::print("{}: no transcript given: recognised the words of {}\n", command, audio);
  for (const std::string& line : speech.transcription->summary()) fmt::print("{}: {}\n", command, line);
  const std::filesystem::path words_path = file_beside_clip(clip_path, ".words.json");
  write_transcript_json(words_path, speech.words);
  fmt::print("{}: timed words → {} (correct them there and pass it as --transcript)\n", command, words_path.string());
}

}  // namespace

Speech read_command_speech(const SpeechRequest& request, const std::filesystem::path& clip_path,
                           const std::string& command) {
  Speech speech = read_speech(request, print_speech_progress(command));
  if (!request.text) report_words(speech, request, clip_path, command);
  return speech;
}

}  // namespace gesturegen::cli
