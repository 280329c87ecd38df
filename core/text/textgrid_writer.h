#pragma once
// Writes words as a Praat TextGrid (the long text form Praat writes by default, UTF-8), with
// one interval tier "words" covering [0, duration]: each word an interval with its text, the
// time between words empty intervals (silence), as MFA and the BEAT/GENEA sets lay them out.
// textgrid_reader.h reads it back to the same words.
//
// Praat intervals may not overlap or be empty, so a word that starts before the previous one
// ends starts at that end instead, and words left with no length are not written.
#include <filesystem>
#include <string>

#include "core/text/timed_word.h"

namespace gesturegen {

// The file's text. duration_s: the end of the tier (the audio's length), at least the last
// word's end. Throws InputError(destination, "[i]", …) for non-finite or negative times or
// invalid UTF-8.
std::string textgrid_text(const Transcript& words, double duration_s, const std::string& destination);

// Writes textgrid_text atomically (a failure leaves any existing file as it was).
void write_textgrid(const std::filesystem::path& path, const Transcript& words, double duration_s);

}  // namespace gesturegen
