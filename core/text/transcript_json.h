#pragma once
// The JSON form of a transcript (schema: assets_schema/transcript.schema.json):
//   [{"word": "hello", "start": 0.12, "end": 0.40}, …]     or     {"words": [ … the same … ]}
// Times are seconds from the start of the audio; start ≥ 0, end ≥ start, and starts never
// decrease from one entry to the next. An entry whose word is empty or only whitespace is
// silence and is dropped; other words are kept as written (surrounding whitespace trimmed).
#include <string>

#include "core/text/timed_word.h"

namespace gesturegen {

// Throws InputError(source, field, …) naming the entry ("[3].start", or "words[3].start" in the
// object form), or the line for text that is not JSON.
Transcript parse_transcript_json(const std::string& text, const std::string& source);

// The array form, one entry per line, keys in the order word, start, end. Throws InputError
// naming `destination` and the entry for a word that could not be read back (non-finite or
// negative times, end before start, starts decreasing, invalid UTF-8).
std::string transcript_to_json_text(const Transcript& words, const std::string& destination);

}  // namespace gesturegen
