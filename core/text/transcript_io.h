#pragma once
// Transcripts from the three forms users have (DESIGN §7):
//   JSON  [{"word": "hello", "start": 0.12, "end": 0.40}, …]   (seconds)
//   Praat TextGrid, long or short text form, UTF-8 or UTF-16 (with BOM), tier "words"
//     (or the first interval tier when none is named so); empty intervals are silence
//   plain text (words only, no times: timed by the voice when no audio is given)
// The form is recognised by content, not only by extension.
#include <filesystem>
#include <optional>
#include <string>

#include "core/text/timed_word.h"

namespace gesturegen {

enum class TranscriptForm { Json, TextGrid, PlainText };

struct TranscriptFile {
  TranscriptForm form;
  Transcript words;           // for PlainText: the words, with start = end = 0
  bool has_times() const { return form != TranscriptForm::PlainText; }
};

// Throws InputError naming the file (and the line or field) for a missing file, a cut-short
// TextGrid, times that run backwards, negative or non-finite times.
TranscriptFile read_transcript(const std::filesystem::path& path);

// Throws InputError when a word ends after `audio_duration_s` (plus a 50 ms tolerance).
void check_transcript_within(const Transcript& words, double audio_duration_s, const std::string& source);

// Writes the JSON form atomically.
void write_transcript_json(const std::filesystem::path& path, const Transcript& words);

}  // namespace gesturegen
