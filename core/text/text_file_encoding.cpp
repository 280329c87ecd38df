#include "core/text/text_file_encoding.h"

#include <algorithm>

#include "core/common/input_error.h"
#include "core/text/utf8_text.h"

namespace gesturegen {

namespace {

std::string line_field(const std::string& utf8_so_far) {
  return "line " + std::to_string(1 + std::count(utf8_so_far.begin(), utf8_so_far.end(), '\n'));
}

std::string utf16_to_utf8(const std::string& bytes, size_t begin, bool big_endian, const std::string& source) {
  if ((bytes.size() - begin) % 2 != 0)
    throw InputError(source, "", "is UTF-16 but has an odd number of bytes (cut short?)");
  std::string out;
  out.reserve(bytes.size() / 2);
  auto unit_at = [&](size_t i) -> char32_t {
    const auto a = static_cast<unsigned char>(bytes[i]), b = static_cast<unsigned char>(bytes[i + 1]);
    return big_endian ? (char32_t(a) << 8 | b) : (char32_t(b) << 8 | a);
  };
  for (size_t i = begin; i < bytes.size(); i += 2) {
    char32_t unit = unit_at(i);
    if (unit >= 0xD800 && unit <= 0xDBFF) {
      const char32_t low = i + 2 < bytes.size() ? unit_at(i + 2) : 0;
      if (low < 0xDC00 || low > 0xDFFF)
        throw InputError(source, line_field(out), "is UTF-16 with an unpaired surrogate (not text?)");
      unit = 0x10000 + ((unit - 0xD800) << 10) + (low - 0xDC00);
      i += 2;
    } else if (unit >= 0xDC00 && unit <= 0xDFFF) {
      throw InputError(source, line_field(out), "is UTF-16 with an unpaired surrogate (not text?)");
    }
    append_utf8(out, unit);
  }
  return out;
}

}  // namespace

DecodedTextFile decode_text_file(const std::string& bytes, const std::string& source) {
  auto byte = [&](size_t i) { return i < bytes.size() ? static_cast<unsigned char>(bytes[i]) : -1; };
  DecodedTextFile decoded;
  if (byte(0) == 0xEF && byte(1) == 0xBB && byte(2) == 0xBF) {
    decoded.encoding = TextFileEncoding::Utf8WithBom;
    decoded.utf8 = bytes.substr(3);
  } else if (byte(0) == 0xFF && byte(1) == 0xFE) {
    decoded.encoding = TextFileEncoding::Utf16LittleEndian;
    decoded.utf8 = utf16_to_utf8(bytes, 2, false, source);
  } else if (byte(0) == 0xFE && byte(1) == 0xFF) {
    decoded.encoding = TextFileEncoding::Utf16BigEndian;
    decoded.utf8 = utf16_to_utf8(bytes, 2, true, source);
  } else if (bytes.size() >= 2 && byte(0) != 0 && byte(0) < 0x80 && byte(1) == 0) {
    decoded.encoding = TextFileEncoding::Utf16LittleEndian;
    decoded.utf8 = utf16_to_utf8(bytes, 0, false, source);
  } else if (bytes.size() >= 2 && byte(0) == 0 && byte(1) != 0 && byte(1) < 0x80) {
    decoded.encoding = TextFileEncoding::Utf16BigEndian;
    decoded.utf8 = utf16_to_utf8(bytes, 0, true, source);
  } else {
    decoded.utf8 = bytes;
  }
  const std::string& text = decoded.utf8;
  const size_t bad = find_invalid_utf8(text);
  if (bad != std::string::npos)
    throw InputError(source, line_field(text.substr(0, bad)),
                     "is not UTF-8 or UTF-16 text (byte " + std::to_string(bad) + " cannot be decoded)");
  const size_t nul = text.find('\0');
  if (nul != std::string::npos)
    throw InputError(source, line_field(text.substr(0, nul)), "holds a NUL character: not a text file");
  return decoded;
}

}  // namespace gesturegen
