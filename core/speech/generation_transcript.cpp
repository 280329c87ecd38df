#include "core/speech/generation_transcript.h"

#include "core/audio/audio_io.h"
#include "core/text/transcript_io.h"

namespace gesturegen {

std::optional<GenerationTranscript> transcribe_for_generation(const std::filesystem::path& audio,
                                                              const std::optional<std::filesystem::path>& transcript,
                                                              const std::filesystem::path& words_path,
                                                              const SpeechProgress& progress) {
  std::optional<std::vector<std::string>> script;
  if (transcript) {
    const TranscriptFile file = read_transcript(*transcript);
    if (file.has_times()) return std::nullopt;
    script.emplace();
    for (const TimedWord& w : file.words) script->push_back(w.word);
  }
  const MonoAudio speech = load_audio(audio);
  GenerationTranscript result{transcribe_speech(speech.samples, script, transcript ? transcript->string() : "script", progress),
                              words_path};
  write_transcript_json(words_path, result.transcription.words);
  return result;
}

}  // namespace gesturegen
