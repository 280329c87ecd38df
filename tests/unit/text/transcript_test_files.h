#pragma once
// Writing transcript files for the text tests: exact bytes, UTF-16 with a byte-order mark, and
// TextGrids in Praat's long and short text forms built from a list of tiers.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/common/input_error.h"
#include "core/text/transcript_io.h"

namespace gesturegen::test {

inline void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// UTF-16 with its byte-order mark, as Praat writes files holding non-ASCII text. `text` is a
// u"" literal, so the compiler (not the code under test) did the UTF-16 encoding.
inline std::string utf16_bytes(const std::u16string& text, bool big_endian) {
  std::string bytes = big_endian ? std::string("\xFE\xFF", 2) : std::string("\xFF\xFE", 2);
  for (const char16_t unit : text) {
    const char high = static_cast<char>(unit >> 8), low = static_cast<char>(unit & 0xFF);
    bytes += big_endian ? high : low;
    bytes += big_endian ? low : high;
  }
  return bytes;
}

struct TestInterval {
  double xmin, xmax;
  std::string text;  // written with Praat's "" doubling of quotes
};
struct TestTier {
  std::string name;
  std::vector<TestInterval> intervals;
};

inline std::string praat_string(const std::string& text) {
  std::string quoted = "\"";
  for (const char c : text) quoted += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

inline std::string number_text(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

// Praat's default ("long") text form, laid out as Praat 6 writes it.
inline std::string long_textgrid(const std::vector<TestTier>& tiers, double xmax) {
  std::string t = "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\nxmin = 0 \nxmax = " +
                  number_text(xmax) + " \ntiers? <exists> \nsize = " + std::to_string(tiers.size()) +
                  " \nitem []: \n";
  for (size_t i = 0; i < tiers.size(); ++i) {
    t += "    item [" + std::to_string(i + 1) + "]:\n        class = \"IntervalTier\" \n        name = " +
         praat_string(tiers[i].name) + " \n        xmin = 0 \n        xmax = " + number_text(xmax) +
         " \n        intervals: size = " + std::to_string(tiers[i].intervals.size()) + " \n";
    for (size_t k = 0; k < tiers[i].intervals.size(); ++k) {
      const TestInterval& interval = tiers[i].intervals[k];
      t += "        intervals [" + std::to_string(k + 1) + "]:\n            xmin = " + number_text(interval.xmin) +
           " \n            xmax = " + number_text(interval.xmax) + " \n            text = " +
           praat_string(interval.text) + " \n";
    }
  }
  return t;
}

// Praat's "short" text form: the same values, one per line, without labels.
inline std::string short_textgrid(const std::vector<TestTier>& tiers, double xmax) {
  std::string t = "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n" + number_text(xmax) +
                  "\n<exists>\n" + std::to_string(tiers.size()) + "\n";
  for (const TestTier& tier : tiers) {
    t += "\"IntervalTier\"\n" + praat_string(tier.name) + "\n0\n" + number_text(xmax) + "\n" +
         std::to_string(tier.intervals.size()) + "\n";
    for (const TestInterval& interval : tier.intervals)
      t += number_text(interval.xmin) + "\n" + number_text(interval.xmax) + "\n" + praat_string(interval.text) + "\n";
  }
  return t;
}

// Reads `path` expecting a refusal; fails the test unless InputError is thrown and its message
// names the file. Returns the message for further checks.
inline std::string expect_refused(const std::filesystem::path& path) {
  try {
    read_transcript(path);
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(path.string()), std::string::npos)
        << "the message must name the file: " << error.what();
    return error.what();
  }
  ADD_FAILURE() << path << " was accepted";
  return "";
}

}  // namespace gesturegen::test
