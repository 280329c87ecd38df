#pragma once
// Pronunciations for words the CMU dictionary lacks (names, coinages, numbers written as
// digits, "gesturegen"): espeak-ng's US-English voice turns the word into its phoneme
// mnemonics, and those are mapped onto the acoustic model's 39 CMU phones (ARPAbet without
// stress marks). espeak-ng already speaks for the project (core/audio/voice.h), so this needs
// nothing new, and it reads digits and abbreviations as they are said ("5" → F AY V).
#include <string>
#include <vector>

namespace gesturegen {

// CMU phones separated by single spaces ("F AY V"), or "" when nothing in `espeak_phonemes`
// maps to a phone. Stress and syllable marks (' , _ = |), word breaks and espeak-ng's
// variant suffixes are dropped; each mnemonic maps to the nearest US-English phone or phones
// (e.g. "aI@" → AY ER, "n-" (syllabic n) → AH N, "t#" (the US flap) → T, "?" (glottal stop) → T).
std::string espeak_to_cmu_phones(const std::string& espeak_phonemes);

// For each word (UTF-8), its CMU phones from espeak-ng's en-us pronunciation ("" when espeak-ng
// gives none). One espeak-ng process answers the whole list (see espeak_process.h).
std::vector<std::string> letter_to_sound(const std::vector<std::string>& words);

}  // namespace gesturegen
