// JSON and plain-text transcripts, recognising the form by content, the audio-length check and
// the atomic JSON writer.
#include <gtest/gtest.h>

#include <cmath>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/text/transcript_io.h"
#include "tests/unit/text/transcript_test_files.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

using test::expect_refused;


TEST(JsonTranscript, ReadsTheArrayFormAndDropsSilentEntries) {
  const auto dir = test::scratch_dir("text-json-array");
  test::write_bytes(dir / "t.json",
                    R"([{"word": "hello", "start": 0.12, "end": 0.4},
                        {"word": " ", "start": 0.4, "end": 0.5},
                        {"word": "caf\u00e9", "start": 0.5, "end": 1}])");
  const TranscriptFile file = read_transcript(dir / "t.json");
  EXPECT_EQ(file.form, TranscriptForm::Json);
  EXPECT_TRUE(file.has_times());
  ASSERT_EQ(file.words.size(), 2u);
  EXPECT_EQ(file.words[0].word, "hello");
  EXPECT_DOUBLE_EQ(file.words[0].start_s, 0.12);
  EXPECT_DOUBLE_EQ(file.words[0].end_s, 0.4);
  EXPECT_EQ(file.words[1].word, "caf\xC3\xA9");
  EXPECT_DOUBLE_EQ(file.words[1].end_s, 1.0);
}

TEST(JsonTranscript, ReadsTheObjectFormWithAWordsList) {
  const auto dir = test::scratch_dir("text-json-object");
  test::write_bytes(dir / "t.json", R"({"language": "en", "words": [{"word": "hi", "start": 0, "end": 0.3}]})");
  const TranscriptFile file = read_transcript(dir / "t.json");
  ASSERT_EQ(file.words.size(), 1u);
  EXPECT_EQ(file.words[0].word, "hi");
  EXPECT_DOUBLE_EQ(file.words[0].end_s, 0.3);
}

TEST(JsonTranscript, RefusesEntriesMissingWordStartOrEndNamingTheField) {
  const auto dir = test::scratch_dir("text-json-missing");
  const std::pair<const char*, const char*> cases[] = {
      {R"([{"word": "a", "start": 0, "end": 1}, {"start": 1, "end": 2}])", "[1].word: is missing"},
      {R"([{"word": "a", "end": 1}])", "[0].start: is missing"},
      {R"({"words": [{"word": "a", "start": 0}]})", "words[0].end: is missing"},
      {R"([{"word": "a", "start": null, "end": 1}])", "[0].start: must be a number"},
      {R"([{"word": 7, "start": 0, "end": 1}])", "[0].word: must be a string"},
      {R"({"segments": []})", "words: is missing"},
      {R"(["hello"])", "[0]: must be an object"},
  };
  for (const auto& [text, expected] : cases) {
    test::write_bytes(dir / "t.json", text);
    const std::string message = expect_refused(dir / "t.json");
    EXPECT_NE(message.find(expected), std::string::npos) << text << " gave: " << message;
  }
}

TEST(JsonTranscript, AMisspeltTimeIsRefusedAsMissingAndExtraKeysOfOtherToolsLoad) {
  const auto dir = test::scratch_dir("text-json-unknown-key");
  test::write_bytes(dir / "t.json", R"([{"word": "a", "start": 0, "end": 1}, {"word": "b", "strat": 1, "end": 2}])");
  EXPECT_NE(expect_refused(dir / "t.json").find("[1].start"), std::string::npos);
  // WhisperX's word_segments: each word has a confidence of its own.
  test::write_bytes(dir / "whisperx.json", R"([{"word": "so", "start": 0.1, "end": 0.3, "score": 0.91}])");
  EXPECT_EQ(read_transcript(dir / "whisperx.json").words.size(), 1u);
}

TEST(JsonTranscript, WordsAsOurWritersWriteThemLoad) {
  const auto dir = test::scratch_dir("text-json-our-writers");
  // write_transcript_json's file, read back.
  write_transcript_json(dir / "written.json", {{"hello", 0.1, 0.4}, {"there", 0.5, 0.9}});
  EXPECT_EQ(read_transcript(dir / "written.json").words.size(), 2u);
  // The Python module's transcribe() words, saved with json.dump: each also says its "source".
  test::write_bytes(dir / "transcribed.json", R"([{"word": "hi", "start": 0, "end": 0.3, "source": "dictionary"},
                                                  {"word": "zorp", "start": 0.3, "end": 0.6, "source": "letter-to-sound"}])");
  EXPECT_EQ(read_transcript(dir / "transcribed.json").words.size(), 2u);
  // An outside aligner's object form keeps whatever its words carry.
  test::write_bytes(dir / "aligner.json",
                    R"({"transcript": "hi", "words": [{"word": "hi", "alignedWord": "hi", "start": 0, "end": 0.3}]})");
  EXPECT_EQ(read_transcript(dir / "aligner.json").words.size(), 1u);
}

TEST(JsonTranscript, RefusesBadTimes) {
  const auto dir = test::scratch_dir("text-json-times");
  const std::pair<const char*, const char*> cases[] = {
      {R"([{"word": "a", "start": 1, "end": 2}, {"word": "b", "start": 0.5, "end": 3}])", "[1].start: times run backwards"},
      {R"([{"word": "a", "start": -0.1, "end": 2}])", "[0].start: is negative"},
      {R"([{"word": "a", "start": 1, "end": 0.5}])", "[0].end: is 0.5"},
  };
  for (const auto& [text, expected] : cases) {
    test::write_bytes(dir / "t.json", text);
    const std::string message = expect_refused(dir / "t.json");
    EXPECT_NE(message.find(expected), std::string::npos) << text << " gave: " << message;
  }
}

TEST(JsonTranscript, RefusesTextThatIsNotJsonNamingTheLine) {
  const auto dir = test::scratch_dir("text-json-syntax");
  test::write_bytes(dir / "t.json", "[\n{\"word\": \"a\", \"start\": 0, \"end\": 1},\n{\"word\": \"b\" \"start\": 1}\n]");
  const std::string message = expect_refused(dir / "t.json");
  EXPECT_NE(message.find("line 3"), std::string::npos) << message;
  EXPECT_NE(message.find("not valid JSON"), std::string::npos) << message;
}

TEST(JsonTranscript, WriteThenReadGivesTheSameWordsAndTimesExactly) {
  const auto dir = test::scratch_dir("text-json-roundtrip");
  const Transcript words = {{"caf\xC3\xA9", 0.1, 0.30000000000000004}, {"say \"x\"", 1.0 / 3.0, 2.0 / 3.0}, {"end", 5, 5}};
  write_transcript_json(dir / "t.json", words);
  const TranscriptFile file = read_transcript(dir / "t.json");
  ASSERT_EQ(file.words.size(), words.size());
  for (size_t i = 0; i < words.size(); ++i) {
    EXPECT_EQ(file.words[i].word, words[i].word);
    EXPECT_EQ(file.words[i].start_s, words[i].start_s);  // exact: the writer keeps every digit
    EXPECT_EQ(file.words[i].end_s, words[i].end_s);
  }
}

TEST(JsonTranscript, AFailedWriteLeavesTheOldFileAsItWas) {
  const auto dir = test::scratch_dir("text-json-atomic");
  write_transcript_json(dir / "t.json", {{"kept", 0, 1}});
  const std::string before = read_whole_file(dir / "t.json");
  EXPECT_THROW(write_transcript_json(dir / "t.json", {{"ok", 0, 1}, {"bad", 2, 1}}), InputError);
  EXPECT_THROW(write_transcript_json(dir / "t.json", {{"nan", NAN, 1}}), InputError);
  EXPECT_EQ(read_whole_file(dir / "t.json"), before);
  size_t entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) (void)entry, ++entries;
  EXPECT_EQ(entries, 1u) << "no temporary file is left behind";
}

TEST(PlainTextTranscript, SplitsOnWhitespaceAndStripsPunctuationAtWordEdges) {
  const auto dir = test::scratch_dir("text-plain");
  // “ ” are U+201C/U+201D, — is U+2014, ¿ is U+00BF, the gap before "again" is U+00A0.
  test::write_bytes(dir / "t.txt",
                    "\xE2\x80\x9CHello,\xE2\x80\x9D she said \xE2\x80\x94 don't (stop)...\n"
                    "\t\xC2\xBF" "caf\xC3\xA9?\xC2\xA0" "again! well-known");
  const TranscriptFile file = read_transcript(dir / "t.txt");
  EXPECT_EQ(file.form, TranscriptForm::PlainText);
  EXPECT_FALSE(file.has_times());
  const std::vector<std::string> expected = {"Hello", "she", "said", "don't", "stop", "caf\xC3\xA9", "again", "well-known"};
  ASSERT_EQ(file.words.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(file.words[i].word, expected[i]);
    EXPECT_EQ(file.words[i].start_s, 0.0);
    EXPECT_EQ(file.words[i].end_s, 0.0);
  }
}

TEST(PlainTextTranscript, ReadsUtf16PlainText) {
  const auto dir = test::scratch_dir("text-plain-utf16");
  test::write_bytes(dir / "t.txt", test::utf16_bytes(u"na\u00efve caf\u00e9.", true));
  const TranscriptFile file = read_transcript(dir / "t.txt");
  ASSERT_EQ(file.words.size(), 2u);
  EXPECT_EQ(file.words[0].word, "na\xC3\xAFve");
  EXPECT_EQ(file.words[1].word, "caf\xC3\xA9");
}

TEST(TranscriptForm, IsRecognisedByContentNotByExtension) {
  const auto dir = test::scratch_dir("text-form");
  const std::string grid = test::short_textgrid({{"words", {{0, 1, "grid"}}}}, 1.0);
  const std::string json = "  \n[{\"word\": \"json\", \"start\": 0, \"end\": 1}]";
  const std::string text = "just some text";
  const std::pair<std::string, TranscriptForm> contents[] = {
      {grid, TranscriptForm::TextGrid}, {json, TranscriptForm::Json}, {text, TranscriptForm::PlainText}};
  for (const char* extension : {".TextGrid", ".json", ".txt", ""}) {
    for (const auto& [content, form] : contents) {
      const auto path = dir / (std::string("t") + extension);
      test::write_bytes(path, content);
      EXPECT_EQ(read_transcript(path).form, form) << "content starting " << content.substr(0, 12)
                                                  << " in a file named " << path.filename();
    }
  }
}

TEST(TranscriptFile, RefusesMissingEmptyAndBinaryFiles) {
  const auto dir = test::scratch_dir("text-refuse");
  EXPECT_NE(expect_refused(dir / "absent.json").find("no such file"), std::string::npos);
  test::write_bytes(dir / "empty.txt", " \n\t\n");
  EXPECT_NE(expect_refused(dir / "empty.txt").find("empty"), std::string::npos);
  test::write_bytes(dir / "dashes.txt", "-- ... !");
  EXPECT_NE(expect_refused(dir / "dashes.txt").find("no words"), std::string::npos);
  test::write_bytes(dir / "audio.wav", std::string("RIFF\x24\x08\0\0WAVEfmt \x10\0\0\0\x01\0", 22));
  EXPECT_NE(expect_refused(dir / "audio.wav").find("not a text file"), std::string::npos);
  test::write_bytes(dir / "latin1.txt", "caf\xE9");  // Latin-1 é: not UTF-8
  EXPECT_NE(expect_refused(dir / "latin1.txt").find("not UTF-8"), std::string::npos);
}

TEST(CheckTranscriptWithin, AllowsFiftyMillisecondsPastTheAudioAndNoMore) {
  const Transcript words = {{"a", 0, 1}, {"b", 1, 10.04}};
  EXPECT_NO_THROW(check_transcript_within(words, 10.0, "talk.json"));
  const Transcript too_long = {{"a", 0, 1}, {"late", 1, 10.06}};
  try {
    check_transcript_within(too_long, 10.0, "talk.json");
    ADD_FAILURE() << "a word ending 60 ms past the audio was accepted";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("talk.json"), std::string::npos) << message;
    EXPECT_NE(message.find("[1] (\"late\")"), std::string::npos) << message;
  }
}

// Regression (issue #18): a transcript nested 100,000 levels deep crashed `gesturegen
// generate` with a segmentation fault (printing the bad entry for the error message recursed
// once per level). It is now refused, by name, before anything recurses.
TEST(JsonTranscript, NestingOneHundredThousandDeepIsRefusedNotACrash) {
  const auto dir = test::scratch_dir("text-json-deep");
  test::write_bytes(dir / "deep.json", std::string(100000, '[') + std::string(100000, ']'));
  const std::string message = expect_refused(dir / "deep.json");
  EXPECT_NE(message.find("byte 65: nests arrays and objects more than 64 deep"), std::string::npos) << message;

  test::write_bytes(dir / "deep_object.json", "{\"words\": " + std::string(100000, '[') + std::string(100000, ']') + "}");
  EXPECT_NE(expect_refused(dir / "deep_object.json").find("more than 64 deep"), std::string::npos);
}

TEST(JsonTranscript, BracketsInsideWordsDoNotCountAsNesting) {
  const auto dir = test::scratch_dir("text-json-brackets");
  const std::string word = std::string(200, '[') + "\\\"" + std::string(200, '{');
  test::write_bytes(dir / "t.json", "[{\"word\": \"" + word + "\", \"start\": 0, \"end\": 1}]");
  const TranscriptFile file = read_transcript(dir / "t.json");
  ASSERT_EQ(file.words.size(), 1u);
  EXPECT_EQ(file.words[0].word, std::string(200, '[') + "\"" + std::string(200, '{'));
}

}  // namespace
}  // namespace gesturegen
