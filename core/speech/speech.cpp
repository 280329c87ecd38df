#include "core/speech/speech.h"

#include <cmath>

#include "core/audio/voice.h"
#include "core/common/input_error.h"
#include "core/text/plain_text_words.h"
#include "core/text/transcript_io.h"

namespace gesturegen {

const char* to_string(WordsSource source) {
  switch (source) {
    case WordsSource::None: return "none";
    case WordsSource::Transcript: return "transcript";
    case WordsSource::Given: return "given";
    case WordsSource::Aligned: return "aligned";
    case WordsSource::Recognised: return "recognised";
    case WordsSource::Voice: return "voice";
  }
  return "none";
}

void check_speech_request(const SpeechRequest& request) {
  const int sounds = int(request.audio_file.has_value()) + int(request.audio_samples.has_value()) +
                     int(request.text.has_value());
  if (sounds != 1)
    throw InputError("speech", "audio/text",
                     sounds == 0 ? "nothing to generate from: give speech audio (and its words) or a text to speak"
                                 : "give exactly one of speech audio or a text to speak, not both");
  const int word_sources = int(request.transcript.has_value()) + int(request.words.has_value()) +
                           int(request.script.has_value());
  if (word_sources > 0 && request.text)
    throw InputError("speech", "transcript",
                     "words of the audio were given with a text to speak: the voice times its own words");
  if (word_sources > 1)
    throw InputError("speech", "transcript", "give one of a transcript, timed words or a script, not several");
}

namespace {

// Samples a caller holds, checked as load_audio checks a file's and brought to the model's rate.
MonoAudio model_rate_samples(const MonoAudio& given) {
  if (given.samples.empty()) throw InputError("audio", "", "contains no audio (0 samples)");
  for (size_t i = 0; i < given.samples.size(); ++i)
    if (!std::isfinite(given.samples[i]))
      throw InputError("audio", "samples[" + std::to_string(i) + "]", "is not a finite number");
  if (given.sample_rate <= 0)
    throw InputError("audio", "sample_rate", "must be positive, got " + std::to_string(given.sample_rate));
  return resample(given, kModelSampleRate);
}

// The words the request names before any audio is decoded (so a bad transcript is reported
// first): timed words into speech.words, or the script to align.
std::optional<std::vector<std::string>> read_request_words(const SpeechRequest& request, Speech& speech,
                                                           std::string& words_source_name) {
  if (request.transcript) {
    TranscriptFile file = read_transcript(*request.transcript);
    words_source_name = request.transcript->string();
    speech.inputs["transcript"] = words_source_name;
    speech.inputs["transcript_timed"] = file.has_times();
    if (file.has_times()) {
      speech.words = std::move(file.words);
      speech.words_from = WordsSource::Transcript;
      return std::nullopt;
    }
    std::vector<std::string> script;
    for (const TimedWord& word : file.words) script.push_back(word.word);
    return script;
  }
  if (request.words) {
    words_source_name = "words";
    speech.words = *request.words;
    speech.words_from = WordsSource::Given;
    return std::nullopt;
  }
  if (request.script) {
    words_source_name = "script";
    speech.inputs["script"] = *request.script;
    return plain_text_words(*request.script);
  }
  return std::nullopt;
}

}  // namespace

Speech read_speech(const SpeechRequest& request, const SpeechProgress& progress) {
  check_speech_request(request);
  Speech speech;
  if (request.text) {
    SpokenText spoken = speak(*request.text);
    speech.audio = std::move(spoken.audio);
    speech.words = std::move(spoken.transcript);
    speech.words_from = WordsSource::Voice;
    speech.inputs["text"] = *request.text;
    speech.inputs["words"] = to_string(speech.words_from);
    return speech;
  }
  std::string words_source_name;
  const std::optional<std::vector<std::string>> script = read_request_words(request, speech, words_source_name);
  if (request.audio_file) {
    speech.audio = load_audio(*request.audio_file);
    speech.audio_file = *request.audio_file;
    speech.inputs["audio"] = request.audio_file->string();
  } else {
    speech.audio = model_rate_samples(*request.audio_samples);
    speech.inputs["audio"] = "samples";
  }
  if (speech.words_from != WordsSource::None) {
    check_transcript_within(speech.words, speech.audio.duration_s(), words_source_name);
  } else if (request.transcribe) {
    // A script is aligned to the sound; without one the words are recognised.
    Transcription found = transcribe_speech(speech.audio.samples, script, script ? words_source_name : "script", progress);
    speech.words = found.words;
    speech.words_from = found.method == TranscriptionMethod::Aligned ? WordsSource::Aligned : WordsSource::Recognised;
    speech.transcription = std::move(found);
  }
  speech.inputs["words"] = to_string(speech.words_from);
  return speech;
}

}  // namespace gesturegen
