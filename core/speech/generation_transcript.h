#pragma once
// The transcribe step in front of generation (`gesturegen generate`, `demo`, the Python
// module's Model.generate and so the Blender add-on): the dictionary network is keyed on words,
// and only a timed transcript gives it any, so speech without one is transcribed first.
//   timed transcript (JSON, TextGrid)  → used as it is; nothing is transcribed
//   plain-text transcript              → its words are aligned to the audio (a mismatch is an error)
//   no transcript                      → the words are recognised
// The timed words are written to `words_path` (transcript JSON; beside the clip, by
// file_beside_clip(clip, ".words.json")), which generation then reads and the user can correct.
#include <filesystem>
#include <optional>

#include "core/speech/transcription.h"

namespace gesturegen {

struct GenerationTranscript {
  Transcription transcription;
  std::filesystem::path words_path;  // the timed transcript written
};

// Returns nullopt when `transcript` already has times. Throws InputError for unreadable audio
// or transcript files and for a script that does not match the audio (naming the script).
std::optional<GenerationTranscript> transcribe_for_generation(const std::filesystem::path& audio,
                                                              const std::optional<std::filesystem::path>& transcript,
                                                              const std::filesystem::path& words_path,
                                                              const SpeechProgress& progress = {});

}  // namespace gesturegen
