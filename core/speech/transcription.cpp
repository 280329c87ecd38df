#include "core/speech/transcription.h"

#include <fmt/core.h>

#include "core/audio/audio_io.h"
#include "core/common/input_error.h"
#include "core/speech/speech_model.h"
#include "core/speech/speech_recognition.h"

namespace gesturegen {

const char* to_string(TranscriptionMethod method) {
  return method == TranscriptionMethod::Aligned ? "aligned" : "recognised";
}

namespace {

// "word word word …" for a run of at most `limit` words.
std::string quoted_words(const Transcript& words, size_t first, size_t end, size_t limit = 6) {
  std::string text;
  for (size_t i = first; i < end && i < first + limit; ++i) text += (i == first ? "" : " ") + words[i].word;
  if (end - first > limit) text += " …";
  return "\"" + text + "\"";
}

std::string mismatch_problem(const Transcription& t, const Transcript& script, const Transcript& heard) {
  std::vector<std::string> reasons;
  for (const WordRun& run : t.check.unheard_script)
    reasons.push_back(fmt::format("its words {}–{} ({}) were not heard (the audio between {:.2f} s and {:.2f} s)",
                                  run.first + 1, run.end, quoted_words(script, run.first, run.end), run.start_s,
                                  run.end_s));
  for (const WordRun& run : t.check.unscripted_speech)
    reasons.push_back(fmt::format("the audio from {:.2f} s to {:.2f} s has speech the script lacks (heard {})",
                                  run.start_s, run.end_s, quoted_words(heard, run.first, run.end)));
  if (reasons.empty())
    reasons.push_back(fmt::format("only {} of its {} words ({:.0f} %) were heard in the audio", t.check.heard_words,
                                  t.check.script_words, 100.0 * t.check.heard_share()));
  std::string problem = "does not match the audio: ";
  for (size_t i = 0; i < reasons.size(); ++i) problem += (i ? "; " : "") + reasons[i];
  return problem + ". Check that the script belongs to this recording, or leave it out to have the words recognised";
}

}  // namespace

std::vector<std::string> Transcription::summary() const {
  std::vector<std::string> lines;
  if (method == TranscriptionMethod::Recognised) {
    lines.push_back(words.empty() ? fmt::format("recognised no words in {:.1f} s of audio (silence or no speech)", audio_duration_s)
                                  : fmt::format("recognised {} words in {:.1f} s of audio", words.size(), audio_duration_s));
    return lines;
  }
  lines.push_back(fmt::format("aligned {} script words to {:.1f} s of audio; the recogniser confirmed {} of them ({:.0f} %)",
                              words.size(), audio_duration_s, check.heard_words, 100.0 * check.heard_share()));
  std::string by_rule, untimed;
  for (const AlignedWord& w : aligned) {
    if (w.source == PronunciationSource::LetterToSound) by_rule += fmt::format(" {} ({})", w.timed.word, w.phones);
    if (w.source == PronunciationSource::None)
      untimed += fmt::format(" {} ({:.2f}–{:.2f} s)", w.timed.word, w.timed.start_s, w.timed.end_s);
  }
  if (!by_rule.empty()) lines.push_back("not in the dictionary, pronounced by espeak-ng's rules:" + by_rule);
  if (!untimed.empty()) lines.push_back("no pronunciation, so not aligned; timed in the gap between their neighbours:" + untimed);
  return lines;
}

Transcription transcribe_speech(const std::vector<float>& samples, const std::optional<std::vector<std::string>>& script,
                                const std::string& script_source, const SpeechProgress& progress) {
  if (samples.empty()) throw InputError("audio", "", "is empty: there is no speech to transcribe");
  Transcription result;
  result.audio_duration_s = double(samples.size()) / kModelSampleRate;
  SphinxDecoder decoder(default_speech_model());
  if (!script) {
    result.method = TranscriptionMethod::Recognised;
    result.words = recognise_speech(decoder, samples, progress);
    return result;
  }
  result.method = TranscriptionMethod::Aligned;
  if (script->empty()) throw InputError(script_source, "", "has no words to align");
  const ScriptAlignment alignment = align_script(decoder, samples, *script, progress);
  const Transcript heard = recognise_speech(decoder, samples, progress);
  Transcript placed;
  if (alignment.complete) {
    for (const AlignedWord& w : alignment.words) placed.push_back(w.timed);
  } else {
    for (const std::string& w : *script) placed.push_back({w, 0.0, 0.0});
  }
  result.check = check_script(placed, heard);
  if (!alignment.complete && result.check.matches()) {
    // The recogniser heard the script, yet the search could not fit all of it.
    throw InputError(script_source, "",
                     fmt::format("could not be aligned to the audio: the search never reached its last word although "
                                 "the recogniser heard {:.0f} % of its words. Check the script for words that are "
                                 "not said", 100.0 * result.check.heard_share()));
  }
  if (!alignment.complete || !result.check.matches())
    throw InputError(script_source, "", mismatch_problem(result, placed, heard));
  result.aligned = alignment.words;
  result.words = placed;
  return result;
}

}  // namespace gesturegen
