#include "core/speech/letter_to_sound.h"

#include <espeak-ng/speak_lib.h>

#include <array>
#include <cstring>
#include <stdexcept>

#include "core/audio/espeak_process.h"

namespace gesturegen {

namespace {

struct PhoneMapping {
  const char* espeak;  // espeak-ng's en-us mnemonic (as espeak_TextToPhonemes writes it)
  const char* cmu;     // the CMU phones it becomes
};

// Longest mnemonics first, so "aI@" wins over "aI" and "tS" over "t".
constexpr std::array<PhoneMapping, 64> kPhoneMap{{
    {"aI@", "AY ER"}, {"aI3", "AY ER"}, {"aU@", "AW ER"}, {"i@3", "IY R"},
    {"A@", "AA R"},   {"O@", "AO R"},   {"o@", "AO R"},   {"e@", "EH R"},   {"i@", "IY AH"}, {"U@", "UH R"},
    {"aI", "AY"},     {"aU", "AW"},     {"eI", "EY"},     {"OI", "OY"},     {"oU", "OW"},
    {"A:", "AA"},     {"O:", "AO"},     {"i:", "IY"},     {"u:", "UW"},     {"3:", "ER"},
    {"@L", "AH L"},   {"@2", "AH"},     {"@5", "AH"},     {"a#", "AH"},     {"I2", "IH"},    {"I#", "IH"},
    {"tS", "CH"},     {"dZ", "JH"},     {"t#", "T"},      {"t2", "T"},      {"d#", "D"},     {"r-", "R"},
    {"n-", "AH N"},   {"l-", "AH L"},   {"m-", "AH M"},   {"hw", "W"},
    {"a", "AE"},      {"A", "AA"},      {"E", "EH"},      {"I", "IH"},      {"i", "IY"},     {"0", "AA"},
    {"O", "AO"},      {"U", "UH"},      {"V", "AH"},      {"@", "AH"},      {"3", "ER"},     {"e", "EH"},
    {"o", "OW"},      {"u", "UW"},      {"T", "TH"},      {"D", "DH"},      {"S", "SH"},     {"Z", "ZH"},
    {"N", "NG"},      {"j", "Y"},       {"x", "K"},       {"?", "T"},       {"C", "HH"},     {"h", "HH"},
    {"p", "P"},       {"b", "B"},       {"t", "T"},       {"d", "D"},
}};

// Single letters that are the same phone in both sets (apart from case).
const char* same_consonant(char c) {
  switch (c) {
    case 'k': return "K";
    case 'g': return "G";
    case 'f': return "F";
    case 'v': return "V";
    case 's': return "S";
    case 'z': return "Z";
    case 'm': return "M";
    case 'n': return "N";
    case 'l': return "L";
    case 'r': return "R";
    case 'w': return "W";
    default: return nullptr;
  }
}

}  // namespace

std::string espeak_to_cmu_phones(const std::string& espeak_phonemes) {
  std::string phones;
  const auto append = [&](const char* cmu) {
    if (!phones.empty()) phones += ' ';
    phones += cmu;
  };
  size_t i = 0;
  while (i < espeak_phonemes.size()) {
    bool matched = false;
    for (const PhoneMapping& mapping : kPhoneMap) {
      const size_t length = std::strlen(mapping.espeak);
      if (espeak_phonemes.compare(i, length, mapping.espeak) == 0) {
        append(mapping.cmu);
        i += length;
        matched = true;
        break;
      }
    }
    if (matched) continue;
    if (const char* cmu = same_consonant(espeak_phonemes[i])) append(cmu);
    // Anything else is a stress or syllable mark, a word break or a length mark: no phone.
    ++i;
  }
  return phones;
}

std::vector<std::string> letter_to_sound(const std::vector<std::string>& words) {
  if (words.empty()) return {};
  // The child answers with one line of espeak-ng mnemonics per word.
  const std::string answer = run_espeak_process(
      [&] {
        std::string lines;
        if (espeak_Initialize(AUDIO_OUTPUT_RETRIEVAL, 0, nullptr, espeakINITIALIZE_DONT_EXIT) <= 0 ||
            espeak_SetVoiceByName("en-us") != EE_OK)
          return std::string("\x01");  // cannot start: no line at all
        for (const std::string& word : words) {
          const void* cursor = word.c_str();
          std::string phonemes;
          while (cursor) {
            const char* piece = espeak_TextToPhonemes(&cursor, espeakCHARS_UTF8, 0);
            if (!piece) break;
            if (!phonemes.empty()) phonemes += ' ';
            phonemes += piece;
          }
          for (char& c : phonemes)
            if (c == '\n') c = ' ';
          lines += phonemes + '\n';
        }
        return lines;
      },
      "letter-to-sound");
  if (answer == "\x01") throw std::runtime_error("letter-to-sound: espeak-ng could not start its en-us voice (is espeak-ng-data installed?)");
  std::vector<std::string> phones;
  size_t start = 0;
  for (size_t end; (end = answer.find('\n', start)) != std::string::npos; start = end + 1)
    phones.push_back(espeak_to_cmu_phones(answer.substr(start, end - start)));
  if (phones.size() != words.size()) throw std::runtime_error("letter-to-sound: espeak-ng answered for the wrong number of words");
  return phones;
}

}  // namespace gesturegen
