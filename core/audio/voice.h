#pragma once
// The built-in voice: libespeak-ng speaks text to 16 kHz audio and reports when each word is
// spoken, so text-only input, the synthetic corpus and the demo work offline.
#include <string>

#include "core/audio/audio_io.h"
#include "core/text/timed_word.h"

namespace gesturegen {

struct VoiceSettings {
  std::string voice = "en-us";  // espeak-ng voice name (variants like "en-us+f3" allowed)
  int words_per_minute = 160;
  int pitch = 50;               // espeak-ng 0..100
};

struct SpokenText {
  MonoAudio audio;        // 16 kHz mono
  Transcript transcript;  // the words in order, times within the audio
};

// Throws InputError for empty text or an unknown voice. Deterministic: the same text and
// settings give the same samples and times.
SpokenText speak(const std::string& text, const VoiceSettings& settings = {});

}  // namespace gesturegen
