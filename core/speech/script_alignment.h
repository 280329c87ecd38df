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
// The search keeps only the paths within a beam of the best one. A narrow beam (PocketSphinx's
// default, 1e-48) loses the right path where the acoustic model fits the speech poorly — the
// built-in voice, noisy or band-limited recordings — and the search then ends nowhere. The
// aligner therefore searches with kAlignmentBeams in turn, until one reaches the script's end:
// the first is fast and fits clean speech and the voice, the second (about twice as slow) fits
// speech at 10 dB SNR. A script of other words still cannot be fitted with either.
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
  // script's last word, even with the widest beam) — the script does not match the recording.
  // `words` and `path` are then empty.
  bool complete = false;
  std::vector<AlignedWord> words;
  // The search's path: the aligned words (those with a pronunciation) and the silences and
  // fillers between them, in order, with their frames and acoustic scores (for
  // alignment_check.h).
  std::vector<DecodedSegment> path;
};

constexpr double kAlignmentBeams[] = {1e-80, 1e-300};

// The dictionary key of a script word: its lower-case spelling.
std::string dictionary_key(const std::string& word);

// `samples`: 16 kHz mono; `script`: the words in order (plain_text_words). An empty script
// gives a complete, empty alignment.
ScriptAlignment align_script(SphinxDecoder& decoder, const std::vector<float>& samples,
                             const std::vector<std::string>& script, const SpeechProgress& progress = {});

}  // namespace gesturegen
