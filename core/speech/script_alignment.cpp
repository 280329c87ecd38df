#include "core/speech/script_alignment.h"

#include <algorithm>
#include <map>
#include <stdexcept>

#include "core/audio/audio_io.h"
#include "core/speech/letter_to_sound.h"
#include "core/text/utf8_text.h"

namespace gesturegen {

std::string dictionary_key(const std::string& word) { return lower_case(word); }

ScriptAlignment align_script(SphinxDecoder& decoder, const std::vector<float>& samples,
                             const std::vector<std::string>& script, const SpeechProgress& progress) {
  ScriptAlignment alignment;
  alignment.words.resize(script.size());
  std::vector<std::string> keys(script.size());
  std::map<std::string, std::string> missing;  // key → phones, for words the dictionary lacks
  for (size_t i = 0; i < script.size(); ++i) {
    alignment.words[i].timed.word = script[i];
    keys[i] = dictionary_key(script[i]);
    if (!decoder.has_word(keys[i])) missing.emplace(keys[i], "");
  }
  if (!missing.empty()) {
    std::vector<std::string> spellings;
    for (const auto& [key, phones] : missing) spellings.push_back(key);
    const std::vector<std::string> phones = letter_to_sound(spellings);
    size_t k = 0;
    for (auto& [key, entry] : missing) {
      entry = phones[k++];
      if (!entry.empty()) decoder.add_word(key, entry);
    }
  }

  // The chain holds the words that have a pronunciation; chained[j] is the script index.
  std::vector<std::string> chain;
  std::vector<size_t> chained;
  for (size_t i = 0; i < script.size(); ++i) {
    AlignedWord& word = alignment.words[i];
    const auto lacking = missing.find(keys[i]);
    if (lacking != missing.end()) {
      word.phones = lacking->second;
      word.source = word.phones.empty() ? PronunciationSource::None : PronunciationSource::LetterToSound;
      if (word.phones.empty()) continue;
    }
    chain.push_back(keys[i]);
    chained.push_back(i);
  }
  if (chain.empty()) {
    // Nothing to search for: an empty script aligns trivially; a script of unpronounceable
    // symbols cannot be placed at all.
    alignment.complete = script.empty();
    if (!alignment.complete) alignment.words.clear();
    return alignment;
  }

  DecodeResult decoded;
  std::vector<const DecodedSegment*> spoken;
  for (const double beam : kAlignmentBeams) {
    decoder.use_word_chain(chain, beam);
    const bool first_try = beam == kAlignmentBeams[0];
    decoded = decoder.decode(samples, first_try ? "aligning" : "aligning (wider search)", progress);
    spoken.clear();
    for (const DecodedSegment& segment : decoded.segments)
      if (!segment.filler) spoken.push_back(&segment);
    if (decoded.reached_end && spoken.size() == chain.size()) break;
  }
  if (!decoded.reached_end || spoken.size() != chain.size()) {
    alignment.words.clear();
    return alignment;
  }
  for (size_t j = 0; j < chain.size(); ++j) {
    TimedWord& timed = alignment.words[chained[j]].timed;
    timed.start_s = spoken[j]->start_s();
    timed.end_s = spoken[j]->end_s();
  }
  // Unpronounceable words take the gap between the aligned words around them (zero length when
  // the neighbours touch); at the edges, the first word's start or the last word's end.
  const double audio_end_s = double(samples.size()) / kModelSampleRate;
  for (size_t i = 0; i < alignment.words.size(); ++i) {
    if (alignment.words[i].source != PronunciationSource::None) continue;
    double before = 0, after = audio_end_s;
    for (size_t p = i; p-- > 0;)
      if (alignment.words[p].source != PronunciationSource::None) {
        before = alignment.words[p].timed.end_s;
        break;
      }
    for (size_t n = i + 1; n < alignment.words.size(); ++n)
      if (alignment.words[n].source != PronunciationSource::None) {
        after = alignment.words[n].timed.start_s;
        break;
      }
    alignment.words[i].timed.start_s = before;
    alignment.words[i].timed.end_s = std::max(before, after);
  }
  alignment.path = std::move(decoded.segments);
  alignment.complete = true;
  return alignment;
}

}  // namespace gesturegen
