#include "core/speech/transcription.h"

#include <map>
#include <utility>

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

// "word word word …" for words [first, end), at most `limit` of them.
std::string quoted_words(const Transcript& words, size_t first, size_t end, size_t limit = 6) {
  std::string text;
  for (size_t i = first; i < end && i < first + limit; ++i) text += (i == first ? "" : " ") + words[i].word;
  if (end - first > limit) text += " …";
  return "\"" + text + "\"";
}

std::string mismatch_problem(const AlignmentCheck& check, const Transcript& words) {
  std::vector<std::string> reasons;
  for (const UnscriptedSpeech& s : check.unscripted_speech) {
    std::string where = s.words_before == 0             ? "before its first word"
                        : s.words_before >= words.size() ? "after its last word"
                                                         : fmt::format("between its words {} and {} (\"{}\" and \"{}\")",
                                                                       s.words_before, s.words_before + 1,
                                                                       words[s.words_before - 1].word, words[s.words_before].word);
    reasons.push_back(fmt::format("the audio from {:.2f} s to {:.2f} s holds {:.1f} s of speech that the script has no "
                                  "words for ({})", s.start_s, s.end_s, s.speech_s, where));
  }
  constexpr size_t kMisfitsNamed = 3;
  for (size_t i = 0; i < check.misfits.size() && i < kMisfitsNamed; ++i) {
    const Misfit& m = check.misfits[i];
    const std::string which = m.end_word > m.first_word
                                  ? fmt::format("its words {}–{} ({})", m.first_word + 1, m.end_word,
                                                quoted_words(words, m.first_word, m.end_word))
                                  : std::string("its words");
    reasons.push_back(fmt::format("{} do not fit the sound between {:.2f} s and {:.2f} s ({:.1f} nats per frame worse "
                                  "than the recording's best-fitting stretches; more than {:.1f} means other words)",
                                  which, m.start_s, m.end_s, m.excess_nats, kMostFitExcessNats));
  }
  if (check.misfits.size() > kMisfitsNamed)
    reasons.push_back(fmt::format("and so do its words in {} more stretches", check.misfits.size() - kMisfitsNamed));
  if (check.too_little_speech)
    reasons.push_back(fmt::format("the recording holds only {:.2f} s of speech, too little for {} words", check.speech_s,
                                  words.size()));
  std::string problem = "does not match the audio: ";
  for (size_t i = 0; i < reasons.size(); ++i) problem += (i ? "; " : "") + reasons[i];
  return problem + ". Check that the script belongs to this recording and has every sentence said, or leave it out to "
                   "have the words recognised";
}

}  // namespace

std::vector<std::string> Transcription::summary() const {
  std::vector<std::string> lines;
  if (method == TranscriptionMethod::Recognised) {
    lines.push_back(words.empty() ? fmt::format("recognised no words in {:.1f} s of audio (silence or no speech)", audio_duration_s)
                                  : fmt::format("recognised {} words in {:.1f} s of audio", words.size(), audio_duration_s));
    return lines;
  }
  lines.push_back(fmt::format("aligned {} script words to {:.1f} s of audio; fit: at most {:.2f} s of speech left to "
                              "silence (limit {:.1f} s), worst second {:.1f} nats per frame worse than the best-fitting "
                              "(limit {:.1f})",
                              words.size(), audio_duration_s, check.most_speech_in_silence_s, kMostSpeechInSilenceS,
                              check.worst_excess_nats, kMostFitExcessNats));
  // Each word pronounced by rule is named once (a long recording repeats them), with its count.
  std::vector<std::pair<std::string, size_t>> rule_words;  // "word (PHONES)", times used; first use first
  std::map<std::string, size_t> rule_index;
  std::string by_rule, untimed;
  for (const AlignedWord& w : aligned) {
    if (w.source == PronunciationSource::LetterToSound) {
      const std::string named = fmt::format("{} ({})", w.timed.word, w.phones);
      const auto [at, added] = rule_index.emplace(named, rule_words.size());
      if (added) rule_words.emplace_back(named, 0);
      ++rule_words[at->second].second;
    }
    if (w.source == PronunciationSource::None)
      untimed += fmt::format(" {} ({:.2f}–{:.2f} s)", w.timed.word, w.timed.start_s, w.timed.end_s);
  }
  for (const auto& [named, count] : rule_words) by_rule += " " + named + (count > 1 ? fmt::format(" ×{}", count) : "");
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
  if (!alignment.complete)
    throw InputError(script_source, "",
                     fmt::format("does not match the audio: its {} words cannot be fitted to the {:.1f} s of speech at "
                                 "all (the aligner's search never reached its last word). Check that the script "
                                 "belongs to this recording and has no sentences that were not said, or leave it out to "
                                 "have the words recognised",
                                 script->size(), result.audio_duration_s));
  for (const AlignedWord& w : alignment.words) result.words.push_back(w.timed);
  result.check = check_alignment(decoder, samples, alignment, progress);
  if (!result.check.matches()) throw InputError(script_source, "", mismatch_problem(result.check, result.words));
  result.aligned = alignment.words;
  return result;
}

}  // namespace gesturegen
