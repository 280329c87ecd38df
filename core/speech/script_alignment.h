#pragma once
// Forced alignment of a known script: the words of a plain-text transcript, in order, are
// placed on the recording in ONE pass over the whole of it (not per voice-activity chunk), with
// optional silences and filler sounds (breaths, noise) before, between and after them.
//
// Pronunciations: a word is looked up in the CMU dictionary by its lower-case spelling. A word
// the dictionary lacks gets espeak-ng's pronunciation mapped to CMU phones (letter_to_sound.h).
// A word with no pronunciation at all (espeak-ng says nothing for it: a lone symbol) is left out
// of the search and timed in the gap between its neighbours (see AlignedWord::source).
//
// Times are seconds from the first sample, multiples of 0.01 s (PocketSphinx's frames).
#include <string>
#include <vector>

#include "core/speech/sphinx_decoder.h"
#include "core/text/timed_word.h"

namespace gesturegen {

enum class PronunciationSource {
  Dictionary,     // the CMU pronouncing dictionary
  LetterToSound,  // espeak-ng's pronunciation in CMU phones (AlignedWord::phones)
  None,           // no pronunciation: not aligned, timed in the gap its neighbours leave
};

struct AlignedWord {
  TimedWord timed;                                        // the script's word as written
  PronunciationSource source = PronunciationSource::Dictionary;
  std::string phones;                                     // LetterToSound: the phones used
};

struct ScriptAlignment {
  // false: the search could not fit the script to the audio at all (it never reached the
  // script's last word) — the script does not match the recording. `words` is then empty.
  bool complete = false;
  std::vector<AlignedWord> words;
};

// The dictionary key of a script word: its lower-case spelling.
std::string dictionary_key(const std::string& word);

// `samples`: 16 kHz mono; `script`: the words in order (plain_text_words). An empty script
// gives a complete, empty alignment.
ScriptAlignment align_script(SphinxDecoder& decoder, const std::vector<float>& samples,
                             const std::vector<std::string>& script, const SpeechProgress& progress = {});

}  // namespace gesturegen
