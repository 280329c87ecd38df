#pragma once
// Transcripts from the three forms users have (DESIGN §7). Times are seconds from the start of
// the audio.
//   JSON  [{"word": "hello", "start": 0.12, "end": 0.40}, …] or {"words": [ … ]}
//         (transcript_json.h; schema assets_schema/transcript.schema.json)
//   Praat TextGrid, long or short text form (textgrid_reader.h): the interval tier named
//         "words" (any case); when no tier is named so, the FIRST interval tier (its name is in
//         TranscriptFile::tier). Empty or whitespace-only intervals are silence (dropped).
//   plain text (plain_text_words.h): words only, no times (timed by the voice when no audio
//         is given): split at whitespace, punctuation stripped at word edges.
// Every form may be UTF-8 (with or without a byte-order mark) or UTF-16 LE/BE with a
// byte-order mark, as Praat writes files with non-ASCII text (text_file_encoding.h).
//
// The form is recognised by content, never by the extension: after the byte-order mark and
// leading whitespace, text starting `File type = "ooTextFile"` is a TextGrid (any other
// `File type` is refused, as are binary and "chronological" Praat files), text starting with
// [ or { is JSON, and any other UTF-8 text is plain text.
#include <filesystem>
#include <string>

#include "core/text/timed_word.h"

namespace gesturegen {

enum class TranscriptForm { Json, TextGrid, PlainText };

struct TranscriptFile {
  TranscriptForm form = TranscriptForm::PlainText;
  Transcript words;           // for PlainText: the words, with start = end = 0
  std::string tier;           // TextGrid: the name of the tier the words came from; else empty
  bool has_times() const { return form != TranscriptForm::PlainText; }
};

// Throws InputError naming the file (and the line or field) for a missing file, a file that is
// not text, an empty file, a cut-short TextGrid (fewer intervals than its size says, a value
// missing), times that run backwards, negative or non-finite times, xmax < xmin or end < start,
// a binary Praat file, and a JSON entry without word, start or end.
TranscriptFile read_transcript(const std::filesystem::path& path);

// Throws InputError(source, "[i]", …) for the first word that ends after `audio_duration_s`
// plus kTranscriptEndTolerance_s (aligners round the last word's end up to their frame).
constexpr double kTranscriptEndTolerance_s = 0.05;
void check_transcript_within(const Transcript& words, double audio_duration_s, const std::string& source);

// Writes the JSON array form atomically (write_text_atomically): a failure leaves any existing
// file as it was. Refuses (InputError) words the reader would refuse.
void write_transcript_json(const std::filesystem::path& path, const Transcript& words);

}  // namespace gesturegen
