#pragma once
// The built-in voice: libespeak-ng speaks text to 16 kHz audio and reports when each word is
// spoken, so text-only input, the synthetic corpus and the demo work offline.
//
// Word times (seconds from the first sample of SpokenText::audio):
//   start — the audio_position (ms) of espeak-ng's espeakEVENT_WORD event for the word.
//   end   — the next word's start, moved back over any silence before it (samples with
//           |x| < kVoiceSilenceThreshold), so sentence and comma pauses belong to no word; the
//           last word ends where the audio's trailing silence begins. end > start always.
//   word  — the characters of the input text that espeak-ng names in the event
//           (text_position, length; punctuation after the word is not part of it). When
//           espeak-ng speaks one written token as several words ("123" → "one hundred twenty
//           three"), its later events point inside the same token and are folded into one
//           TimedWord for the written token. The same folding applies when espeak-ng speaks
//           a dictionary phrase as one unit: in "déjà vu" its second event points inside
//           "déjà", so the transcript has one word "déjà" covering both.
#include <string>

#include "core/audio/audio_io.h"
#include "core/text/timed_word.h"

namespace gesturegen {

// Below this absolute amplitude a sample counts as silence when trimming word ends (−60 dBFS).
constexpr float kVoiceSilenceThreshold = 1e-3f;

struct VoiceSettings {
  std::string voice = "en-us";  // espeak-ng voice name (variants like "en-us+f3" allowed)
  int words_per_minute = 160;   // espeak-ng 80..450
  int pitch = 50;               // espeak-ng 0..100
};

struct SpokenText {
  MonoAudio audio;        // 16 kHz mono (espeak-ng's 22,050 Hz output resampled by resample())
  Transcript transcript;  // the words in order, times within the audio
};

// Throws InputError for empty text (or text without a speakable word), an unknown voice, or a
// rate or pitch outside espeak-ng's range. Deterministic: the same text and settings give the
// same samples and times, in any order of calls and from any thread.
//
// Why a child process: espeak-ng keeps synthesis state in globals that no API call resets
// (e.g. the pitch-flutter phase), so a second call in one process gives slightly different
// audio. Each call therefore synthesises in a forked child from espeak-ng's initial state
// (espeak_process.h), which also makes concurrent calls safe.
SpokenText speak(const std::string& text, const VoiceSettings& settings = {});

}  // namespace gesturegen
