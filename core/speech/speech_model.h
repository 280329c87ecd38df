#pragma once
// The speech model the aligner and the recogniser use: CMU PocketSphinx's US-English model as
// Debian's pocketsphinx-en-us installs it (an acoustic model for 16 kHz speech, the CMU
// pronouncing dictionary and a trigram language model).
#include <filesystem>

namespace gesturegen {

struct SpeechModel {
  std::filesystem::path acoustic_model;  // folder: mdef, means, variances, feat.params, …
  std::filesystem::path dictionary;      // CMU dictionary: one "word PH ON ES" per line
  std::filesystem::path language_model;  // trigram LM (binary), for recognition without a script
};

// $GESTUREGEN_SPEECH_MODEL when set (a folder laid out like Debian's …/model/en-us:
// en-us/, cmudict-en-us.dict, en-us.lm.bin), else the folder pkg-config named at build time.
// Throws InputError naming the missing file (and the package that installs it).
SpeechModel default_speech_model();

}  // namespace gesturegen
