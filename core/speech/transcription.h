#pragma once
// Word timings from the audio itself, for speech that comes without a timed transcript:
//   with a script (the words of a plain-text transcript): forced alignment of the script
//     (script_alignment.h), checked against the sound (alignment_check.h) so that a script
//     that does not belong to the recording is reported instead of being forced onto it;
//   without one: recognition (speech_recognition.h).
// The CLI's `transcribe`, the transcribe step of `generate` and `demo`, and the Python module's
// gesturegen.transcribe all come here.
#include <optional>
#include <string>
#include <vector>

#include "core/speech/script_alignment.h"
#include "core/speech/alignment_check.h"
#include "core/speech/sphinx_decoder.h"
#include "core/text/timed_word.h"

namespace gesturegen {

enum class TranscriptionMethod { Aligned, Recognised };
const char* to_string(TranscriptionMethod method);  // "aligned" / "recognised"

struct Transcription {
  TranscriptionMethod method = TranscriptionMethod::Recognised;
  Transcript words;                  // times in seconds from the first sample
  std::vector<AlignedWord> aligned;  // Aligned: each script word and where its pronunciation came from
  AlignmentCheck check;              // Aligned: how well the script fits the sound
  double audio_duration_s = 0;
  // What happened, in a few lines for a person: method, word count, how well the script fit
  // the sound, words timed by letter-to-sound or in a gap.
  std::vector<std::string> summary() const;
};

// `samples`: 16 kHz mono (load_audio's output). `script`: the words to align, or nullopt to
// recognise; `script_source` names the script (its file) in errors.
// Throws InputError("audio", …) for empty audio, and InputError(script_source, …) when the
// script does not match the recording, saying where (speech the script lacks, script words that
// do not fit the sound, or a script the search could not fit at all).
Transcription transcribe_speech(const std::vector<float>& samples, const std::optional<std::vector<std::string>>& script,
                                const std::string& script_source = "script", const SpeechProgress& progress = {});

}  // namespace gesturegen
