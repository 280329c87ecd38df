#include "core/cli/transcribe_step.h"

#include <fmt/core.h>

#include <memory>

#include "core/data/clip.h"
#include "core/speech/generation_transcript.h"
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

void transcribe_request(ClipRequest& request, const std::filesystem::path& clip_path, bool no_transcribe,
                        const std::string& command) {
  if (!request.audio) return;
  if (no_transcribe) {
    if (!request.transcript)
      fmt::print("{}: no transcript and --no-transcribe: the model sees no words\n", command);
    else if (!read_transcript(*request.transcript).has_times())
      fmt::print("{}: {} has no times and --no-transcribe: the model sees no words\n", command, request.transcript->string());
    return;
  }
  const std::filesystem::path words_path = file_beside_clip(clip_path, ".words.json");
  const std::optional<GenerationTranscript> transcribed =
      transcribe_for_generation(*request.audio, request.transcript, words_path, print_speech_progress(command));
  if (!transcribed) return;  // a timed transcript: used as it is
  const Transcription& t = transcribed->transcription;
  if (t.method == TranscriptionMethod::Aligned)
    fmt::print("{}: {} has no times: aligned its words to {}\n", command, request.transcript->string(),
               request.audio->string());
  else
    fmt::print("{}: no transcript given: recognised the words of {}\n", command, request.audio->string());
  for (const std::string& line : t.summary()) fmt::print("{}: {}\n", command, line);
  fmt::print("{}: timed words → {} (correct them there and pass it as --transcript)\n", command, words_path.string());
  request.transcript = words_path;
}

}  // namespace gesturegen::cli
