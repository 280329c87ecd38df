#pragma once
// Reading a text file's bytes as UTF-8, whatever encoding Praat or an editor wrote it in:
//   UTF-8 with or without a byte-order mark (EF BB BF),
//   UTF-16 little- or big-endian with a byte-order mark (FF FE / FE FF), as Praat writes files
//   that hold non-ASCII text; UTF-16 without a mark is recognised when the first character is
//   ASCII (a zero byte beside it).
// Anything else that is not valid UTF-8, or that holds a NUL character, is not a text file.
#include <string>

namespace gesturegen {

enum class TextFileEncoding { Utf8, Utf8WithBom, Utf16LittleEndian, Utf16BigEndian };

struct DecodedTextFile {
  std::string utf8;  // the text, without the byte-order mark
  TextFileEncoding encoding = TextFileEncoding::Utf8;
};

// Throws InputError(source, "line N", …) naming the line of the first byte that cannot be
// decoded, or of the first NUL character.
DecodedTextFile decode_text_file(const std::string& bytes, const std::string& source);

}  // namespace gesturegen
