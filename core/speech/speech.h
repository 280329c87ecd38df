#pragma once
// Speech in memory: the samples a model hears and the timed words it reads, made once by the
// front end that holds the input and handed to generation as a value (clip_generation.h), so no
// file is decoded twice and none is written to be read back.
//
// The front ends and what they give (SpeechRequest):
//   an audio file (+ a transcript file, or its words typed as a script)  `generate`, `demo`,
//                                                                        `study`, the add-on
//   samples in memory (+ timed words, or a script)                       Model.generate(numpy)
//   a text for the built-in voice                                        --text, the add-on
// Words come from exactly one place (WordsSource): a timed transcript or timed words given with
// the samples are used as they are; a plain-text transcript or a script is aligned to the audio,
// and audio without either has its words recognised (transcription.h) — unless the request says
// not to transcribe, when the model reads no words.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/audio/audio_io.h"
#include "core/speech/transcription.h"
#include "core/text/timed_word.h"

namespace gesturegen {

enum class WordsSource {
  None,        // no words: the text side of the model sees pads only
  Transcript,  // a timed transcript file (JSON, TextGrid)
  Given,       // timed words handed over with samples in memory
  Aligned,     // a script (plain-text transcript or typed words) aligned to the audio
  Recognised,  // recognised from the audio
  Voice,       // the built-in voice spoke the text and reported when each word began
};
const char* to_string(WordsSource source);  // "none", "transcript", "given", "aligned", …

struct Speech {
  MonoAudio audio;                                  // 16 kHz mono
  Transcript words;                                 // timed, within the audio; may be empty
  WordsSource words_from = WordsSource::None;
  std::optional<std::filesystem::path> audio_file;  // the file the samples were read from; none:
                                                    // they exist only here (voice, arrays)
  std::optional<Transcription> transcription;       // Aligned / Recognised: what the step found
  nlohmann::json inputs = nlohmann::json::object(); // a clip's provenance["inputs"]
};

struct SpeechRequest {
  // Exactly one of these three.
  std::optional<std::filesystem::path> audio_file;  // anything load_audio reads
  std::optional<MonoAudio> audio_samples;           // mono, at its own rate (resampled to 16 kHz)
  std::optional<std::string> text;                  // spoken by the built-in voice
  // At most one of these, and only with audio.
  std::optional<std::filesystem::path> transcript;  // timed (JSON, TextGrid) or plain text
  std::optional<Transcript> words;                  // timed words, times in seconds
  std::optional<std::string> script;                // the words of the audio as typed text
  bool transcribe = true;  // false: a script, a plain-text transcript or no words give no words
};

// The one check of a request, for every front end. Throws InputError("speech", …) when it gives
// no audio and no text, both, or words (a transcript, words or a script) without audio or more
// than one kind of them.
void check_speech_request(const SpeechRequest& request);

// The request's speech: the audio decoded (or resampled) once, the words read, aligned or
// recognised. Throws InputError naming the file (or "audio" / "words" / "script" for values in
// memory) for unreadable, empty or non-finite audio, a bad transcript, words that run past the
// audio's end, and a script that does not match the recording.
Speech read_speech(const SpeechRequest& request, const SpeechProgress& progress = {});

}  // namespace gesturegen
