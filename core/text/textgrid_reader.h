#pragma once
// Praat TextGrid in its text forms (the "long" form Praat writes by default, with labels such
// as `xmin = 0.0` and `intervals [1]:`, and the "short" form holding only the values).
//
// Both forms are read as one stream of values, as Praat itself reads them: numbers, "strings"
// (a doubled "" inside a string is one quote; a string may span lines), <flags>; labels, `!`
// comments and [indices] in between are skipped.
//
// The words come from the interval tier named "words" (any case); when no tier is named so,
// from the first interval tier. Intervals whose text is empty or only whitespace are silence
// and are dropped. Times are seconds from the start of the audio.
#include <string>

#include "core/text/timed_word.h"

namespace gesturegen {

struct TextGridWords {
  std::string tier_name;  // the tier the words came from
  Transcript words;
};

// `text`: the file's contents as UTF-8 (see decode_text_file); `source`: the file, for errors.
// Throws InputError(source, "line N", …) when the file is cut short (fewer tiers or intervals
// than its sizes say, a value missing), has no interval tier, or the chosen tier's times are
// not finite, negative, run backwards (an interval starting before the previous one ends) or
// have xmax < xmin.
TextGridWords parse_textgrid(const std::string& text, const std::string& source);

}  // namespace gesturegen
