// Praat TextGrids read through read_transcript: both text forms, the encodings Praat writes,
// tier choice, silence, and refusal of damaged files with the file named in the message.
#include <gtest/gtest.h>

#include <cmath>

#include "core/common/input_error.h"
#include "core/text/transcript_io.h"
#include "tests/unit/text/transcript_test_files.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

using test::TestTier;
using test::expect_refused;

// A phones tier FIRST, so that picking the first tier would give the wrong answer.
const std::vector<TestTier> kTwoTiers = {
    {"phones", {{0, 0.3, ""}, {0.3, 0.5, "HH"}, {0.5, 0.8, "AH"}, {0.8, 1.2, "L"}, {1.2, 2.0, ""}}},
    {"words", {{0, 0.3, ""}, {0.3, 0.8, "hello"}, {0.8, 1.2, "there"}, {1.2, 1.5, "   "}, {1.5, 2.0, "friend"}}},
};


void expect_hello_there_friend(const TranscriptFile& file) {
  EXPECT_EQ(file.form, TranscriptForm::TextGrid);
  EXPECT_TRUE(file.has_times());
  EXPECT_EQ(file.tier, "words");
  ASSERT_EQ(file.words.size(), 3u);  // the silent first interval and the whitespace one dropped
  EXPECT_EQ(file.words[0].word, "hello");
  EXPECT_DOUBLE_EQ(file.words[0].start_s, 0.3);
  EXPECT_DOUBLE_EQ(file.words[0].end_s, 0.8);
  EXPECT_EQ(file.words[1].word, "there");
  EXPECT_DOUBLE_EQ(file.words[1].start_s, 0.8);
  EXPECT_DOUBLE_EQ(file.words[1].end_s, 1.2);
  EXPECT_EQ(file.words[2].word, "friend");
  EXPECT_DOUBLE_EQ(file.words[2].start_s, 1.5);
  EXPECT_DOUBLE_EQ(file.words[2].end_s, 2.0);
}

TEST(TextGridReader, LongFormTakesTheWordsTierOverAnEarlierPhonesTierAndDropsSilence) {
  const auto dir = test::scratch_dir("text-textgrid-long");
  test::write_bytes(dir / "a.TextGrid", test::long_textgrid(kTwoTiers, 2.0));
  expect_hello_there_friend(read_transcript(dir / "a.TextGrid"));
}

TEST(TextGridReader, ShortFormGivesTheSameWords) {
  const auto dir = test::scratch_dir("text-textgrid-short");
  test::write_bytes(dir / "a.TextGrid", test::short_textgrid(kTwoTiers, 2.0));
  expect_hello_there_friend(read_transcript(dir / "a.TextGrid"));
}

TEST(TextGridReader, ReadsLiteralPraatFilesWithTabsCrlfAndAPointTier) {
  // Written out by hand in the layout Praat uses (tabs, as in the BEAT files; CRLF line ends as
  // Praat on Windows writes), with a TextTier that must be skipped.
  const std::string long_form =
      "File type = \"ooTextFile\"\r\nObject class = \"TextGrid\"\r\n\r\nxmin = 0.0\r\nxmax = 1.0\r\n"
      "tiers? <exists>\r\nsize = 2\r\nitem []:\r\n\titem [1]:\r\n\t\tclass = \"TextTier\"\r\n"
      "\t\tname = \"events\"\r\n\t\txmin = 0.0\r\n\t\txmax = 1.0\r\n\t\tpoints: size = 1\r\n"
      "\t\tpoints [1]:\r\n\t\t\tnumber = 0.5\r\n\t\t\tmark = \"clap\"\r\n\titem [2]:\r\n"
      "\t\tclass = \"IntervalTier\"\r\n\t\tname = \"Words\"\r\n\t\txmin = 0.0\r\n\t\txmax = 1.0\r\n"
      "\t\tintervals: size = 2\r\n\t\tintervals [1]:\r\n\t\t\txmin = 0.0\r\n\t\t\txmax = 0.25\r\n"
      "\t\t\ttext = \"\"\r\n\t\tintervals [2]:\r\n\t\t\txmin = 0.25\r\n\t\t\txmax = 1.0\r\n"
      "\t\t\ttext = \"yes\"\r\n";
  const std::string short_form =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n1\n<exists>\n2\n"
      "\"TextTier\"\n\"events\"\n0\n1\n1\n0.5\n\"clap\"\n"
      "\"IntervalTier\"\n\"Words\"\n0\n1\n2\n0\n0.25\n\"\"\n0.25\n1\n\"yes\"\n";
  const auto dir = test::scratch_dir("text-textgrid-literal");
  for (const auto& [name, text] : {std::pair{"long.TextGrid", long_form}, std::pair{"short.TextGrid", short_form}}) {
    test::write_bytes(dir / name, text);
    const TranscriptFile file = read_transcript(dir / name);
    EXPECT_EQ(file.tier, "Words") << name << ": the tier name matches \"words\" in any case";
    ASSERT_EQ(file.words.size(), 1u) << name;
    EXPECT_EQ(file.words[0].word, "yes");
    EXPECT_DOUBLE_EQ(file.words[0].start_s, 0.25);
    EXPECT_DOUBLE_EQ(file.words[0].end_s, 1.0);
  }
}

TEST(TextGridReader, WithoutAWordsTierTakesTheFirstIntervalTier) {
  const auto dir = test::scratch_dir("text-textgrid-first");
  const std::vector<TestTier> tiers = {{"transcription", {{0, 1, "first"}}}, {"other", {{0, 1, "second"}}}};
  test::write_bytes(dir / "a.TextGrid", test::long_textgrid(tiers, 1.0));
  const TranscriptFile file = read_transcript(dir / "a.TextGrid");
  EXPECT_EQ(file.tier, "transcription");
  ASSERT_EQ(file.words.size(), 1u);
  EXPECT_EQ(file.words[0].word, "first");
}

TEST(TextGridReader, DoubledQuotesInsideAStringAreOneQuote) {
  const auto dir = test::scratch_dir("text-textgrid-quotes");
  test::write_bytes(dir / "a.TextGrid", test::long_textgrid({{"words", {{0, 1, "say \"hi\""}}}}, 1.0));
  const std::string raw = test::long_textgrid({{"words", {{0, 1, "say \"hi\""}}}}, 1.0);
  ASSERT_NE(raw.find("\"say \"\"hi\"\"\""), std::string::npos) << "the test file must hold Praat's doubling";
  const TranscriptFile file = read_transcript(dir / "a.TextGrid");
  ASSERT_EQ(file.words.size(), 1u);
  EXPECT_EQ(file.words[0].word, "say \"hi\"");
}

// "café" and "naïve" with é = U+00E9 and ï = U+00EF, as the compiler encodes them.
const std::string kNonAsciiUtf8 = "caf\xC3\xA9";
const std::string kNonAsciiUtf8b = "na\xC3\xAFve";

std::u16string short_textgrid_utf16() {
  return u"File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n2\n<exists>\n1\n"
         u"\"IntervalTier\"\n\"words\"\n0\n2\n3\n0\n0.5\n\"caf\u00e9\"\n0.5\n1\n\"\"\n1\n2\n\"na\u00efve\"\n";
}

void expect_cafe_naive(const TranscriptFile& file, const std::string& what) {
  ASSERT_EQ(file.words.size(), 2u) << what;
  EXPECT_EQ(file.words[0].word, kNonAsciiUtf8) << what;
  EXPECT_EQ(file.words[1].word, kNonAsciiUtf8b) << what;
  EXPECT_DOUBLE_EQ(file.words[1].start_s, 1.0) << what;
}

TEST(TextGridReader, ReadsUtf16LittleAndBigEndianWithByteOrderMark) {
  const auto dir = test::scratch_dir("text-textgrid-utf16");
  test::write_bytes(dir / "le.TextGrid", test::utf16_bytes(short_textgrid_utf16(), false));
  test::write_bytes(dir / "be.TextGrid", test::utf16_bytes(short_textgrid_utf16(), true));
  expect_cafe_naive(read_transcript(dir / "le.TextGrid"), "UTF-16 LE");
  expect_cafe_naive(read_transcript(dir / "be.TextGrid"), "UTF-16 BE");
}

TEST(TextGridReader, ReadsUtf8WithAndWithoutByteOrderMark) {
  const auto dir = test::scratch_dir("text-textgrid-utf8");
  const std::vector<TestTier> tiers = {{"words", {{0, 0.5, kNonAsciiUtf8}, {0.5, 1, ""}, {1, 2, kNonAsciiUtf8b}}}};
  test::write_bytes(dir / "plain.TextGrid", test::long_textgrid(tiers, 2.0));
  test::write_bytes(dir / "bom.TextGrid", "\xEF\xBB\xBF" + test::long_textgrid(tiers, 2.0));
  expect_cafe_naive(read_transcript(dir / "plain.TextGrid"), "UTF-8");
  expect_cafe_naive(read_transcript(dir / "bom.TextGrid"), "UTF-8 with BOM");
}

TEST(TextGridReader, RefusesAFileWithFewerIntervalsThanItsSizeSays) {
  const auto dir = test::scratch_dir("text-textgrid-cut");
  std::string text = test::long_textgrid(kTwoTiers, 2.0);
  text = text.substr(0, text.rfind("        intervals [5]:"));  // the last interval is gone
  test::write_bytes(dir / "cut.TextGrid", text);
  const std::string message = expect_refused(dir / "cut.TextGrid");
  EXPECT_NE(message.find("cut short"), std::string::npos) << message;
  EXPECT_NE(message.find("interval 5 of 5"), std::string::npos) << message;
}

TEST(TextGridReader, RefusesAnIntervalWithoutXmaxNamingItsLine) {
  const auto dir = test::scratch_dir("text-textgrid-noxmax");
  const std::string text =
      "File type = \"ooTextFile\"\nObject class = \"TextGrid\"\n\n0\n2\n<exists>\n1\n"
      "\"IntervalTier\"\n\"words\"\n0\n2\n2\n0\n1\n\"one\"\n1\n\"two\"\n";  // 2nd interval: no xmax
  test::write_bytes(dir / "noxmax.TextGrid", text);
  const std::string message = expect_refused(dir / "noxmax.TextGrid");
  EXPECT_NE(message.find("line 17"), std::string::npos) << message;
  EXPECT_NE(message.find("xmax is missing"), std::string::npos) << message;
}

TEST(TextGridReader, RefusesTimesRunningBackwards) {
  const auto dir = test::scratch_dir("text-textgrid-backwards");
  test::write_bytes(dir / "back.TextGrid",
                    test::long_textgrid({{"words", {{0, 1.0, "one"}, {0.5, 1.5, "two"}}}}, 2.0));
  const std::string message = expect_refused(dir / "back.TextGrid");
  EXPECT_NE(message.find("backwards"), std::string::npos) << message;
}

TEST(TextGridReader, RefusesXmaxBeforeXminNegativeAndUndefinedTimes) {
  const auto dir = test::scratch_dir("text-textgrid-badtimes");
  test::write_bytes(dir / "inverted.TextGrid", test::long_textgrid({{"words", {{0, 1.0, "one"}, {1.0, 0.8, "two"}}}}, 2.0));
  EXPECT_NE(expect_refused(dir / "inverted.TextGrid").find("before xmin"), std::string::npos);
  test::write_bytes(dir / "negative.TextGrid", test::long_textgrid({{"words", {{-0.5, 1.0, "one"}}}}, 2.0));
  EXPECT_NE(expect_refused(dir / "negative.TextGrid").find("negative"), std::string::npos);
  std::string undefined = test::short_textgrid({{"words", {{0, 1.0, "one"}}}}, 2.0);
  undefined.replace(undefined.rfind("\n1\n\"one\""), 3, "\n--undefined--\n");
  test::write_bytes(dir / "undefined.TextGrid", undefined);
  EXPECT_NE(expect_refused(dir / "undefined.TextGrid").find("finite"), std::string::npos);
}

TEST(TextGridReader, RefusesAnUnclosedStringAndBinaryChronologicalOrNonTextGridPraatFiles) {
  const auto dir = test::scratch_dir("text-textgrid-broken");
  std::string text = test::short_textgrid({{"words", {{0, 1.0, "one"}}}}, 2.0);
  test::write_bytes(dir / "unclosed.TextGrid", text.substr(0, text.size() - 2));  // drops `"\n`
  EXPECT_NE(expect_refused(dir / "unclosed.TextGrid").find("never closed"), std::string::npos);
  test::write_bytes(dir / "binary.TextGrid", std::string("ooBinaryFile\x08TextGrid\0\0\0", 24));
  EXPECT_NE(expect_refused(dir / "binary.TextGrid").find("binary Praat file"), std::string::npos);
  test::write_bytes(dir / "chrono.TextGrid", "\"Praat chronological TextGrid text file\"\n0 1   ! Time domain.\n");
  EXPECT_NE(expect_refused(dir / "chrono.TextGrid").find("chronological"), std::string::npos);
  test::write_bytes(dir / "pitch.TextGrid", "File type = \"ooTextFile\"\nObject class = \"Pitch 1\"\n\n0\n1\n");
  EXPECT_NE(expect_refused(dir / "pitch.TextGrid").find("is a Praat Pitch 1, not a TextGrid"), std::string::npos);
  test::write_bytes(dir / "other.TextGrid", "File type = \"ooSomethingElse\"\n");
  EXPECT_NE(expect_refused(dir / "other.TextGrid").find("type \"ooSomethingElse\""), std::string::npos);
}

TEST(TextGridReader, ARealBeatTextGridParses) {
  const auto data = test::shared_data_dir();
  if (!data || !std::filesystem::exists(*data / "speech" / "beat2_2_scott_0_2_2.TextGrid"))
    GTEST_SKIP() << "the shared BEAT sample is absent";
  const TranscriptFile file = read_transcript(*data / "speech" / "beat2_2_scott_0_2_2.TextGrid");
  EXPECT_EQ(file.tier, "words");
  EXPECT_GT(file.words.size(), 50u);
  for (size_t i = 0; i < file.words.size(); ++i) {
    EXPECT_FALSE(file.words[i].word.empty());
    EXPECT_LT(file.words[i].start_s, file.words[i].end_s) << i;
    if (i > 0) EXPECT_GE(file.words[i].start_s, file.words[i - 1].end_s) << i;
  }
  EXPECT_LE(file.words.back().end_s, 62.5);
  EXPECT_EQ(file.words.front().word, "so");
  EXPECT_DOUBLE_EQ(file.words.front().start_s, 1.45);
}

}  // namespace
}  // namespace gesturegen
