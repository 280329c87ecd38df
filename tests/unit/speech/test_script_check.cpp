// The script-against-recognition check on word lists made by hand (no audio).
#include <gtest/gtest.h>

#include "core/speech/script_check.h"

namespace gesturegen {
namespace {

// Words w0 … w(n−1), word i at [i, i + 0.5) s, from `names`.
Transcript words_at_seconds(const std::vector<std::string>& names, double offset_s = 0) {
  Transcript out;
  for (size_t i = 0; i < names.size(); ++i) out.push_back({names[i], offset_s + double(i), offset_s + double(i) + 0.5});
  return out;
}

std::vector<std::string> numbered(const std::string& stem, int count) {
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i) out.push_back(stem + std::to_string(i));
  return out;
}

TEST(ScriptCheck, ARecognitionWithOccasionalMissesMatches) {
  std::vector<std::string> script = numbered("word", 40);
  std::vector<std::string> heard = script;
  for (size_t i = 0; i < heard.size(); i += 3) heard[i] = "misheard";  // a third of the words wrong
  const ScriptCheck check = check_script(words_at_seconds(script), words_at_seconds(heard));
  EXPECT_TRUE(check.matches());
  EXPECT_EQ(check.heard_words, 26u);
  EXPECT_NEAR(check.heard_share(), 26.0 / 40.0, 1e-12);
}

TEST(ScriptCheck, CaseDoesNotMatter) {
  const ScriptCheck check = check_script(words_at_seconds({"Hello", "World"}), words_at_seconds({"hello", "world"}));
  EXPECT_EQ(check.heard_words, 2u);
}

TEST(ScriptCheck, AnotherRecordingsScriptDoesNotMatch) {
  const ScriptCheck check = check_script(words_at_seconds(numbered("a", 30)), words_at_seconds(numbered("b", 30)));
  EXPECT_FALSE(check.matches());
  EXPECT_EQ(check.heard_words, 0u);
  ASSERT_EQ(check.unheard_script.size(), 1u);
  EXPECT_EQ(check.unheard_script[0].first, 0u);
  EXPECT_EQ(check.unheard_script[0].end, 30u);
}

TEST(ScriptCheck, ASentenceThatWasNotSaidIsLocated) {
  // The script has 20 words (s0 … s19) between w9 and w10 that the audio does not have.
  std::vector<std::string> spoken = numbered("w", 20);
  std::vector<std::string> script(spoken.begin(), spoken.begin() + 10);
  for (const std::string& s : numbered("s", 20)) script.push_back(s);
  script.insert(script.end(), spoken.begin() + 10, spoken.end());
  const ScriptCheck check = check_script(words_at_seconds(script), words_at_seconds(spoken));
  EXPECT_FALSE(check.matches());
  ASSERT_EQ(check.unheard_script.size(), 1u);
  EXPECT_EQ(check.unheard_script[0].first, 10u);
  EXPECT_EQ(check.unheard_script[0].end, 30u);
  EXPECT_DOUBLE_EQ(check.unheard_script[0].start_s, 9.5);  // after the heard w9 …
  EXPECT_DOUBLE_EQ(check.unheard_script[0].end_s, 10.0);   // … before the heard w10
  EXPECT_TRUE(check.unscripted_speech.empty());
}

TEST(ScriptCheck, SpeechTheScriptLacksIsLocated) {
  std::vector<std::string> script = numbered("w", 20);
  std::vector<std::string> spoken(script.begin(), script.begin() + 5);
  for (const std::string& s : numbered("extra", 16)) spoken.push_back(s);
  spoken.insert(spoken.end(), script.begin() + 5, script.end());
  const ScriptCheck check = check_script(words_at_seconds(script), words_at_seconds(spoken));
  EXPECT_FALSE(check.matches());
  ASSERT_EQ(check.unscripted_speech.size(), 1u);
  EXPECT_EQ(check.unscripted_speech[0].first, 5u);
  EXPECT_EQ(check.unscripted_speech[0].end, 21u);
  EXPECT_DOUBLE_EQ(check.unscripted_speech[0].start_s, 5.0);
  EXPECT_DOUBLE_EQ(check.unscripted_speech[0].end_s, 20.5);
}

TEST(ScriptCheck, AShortRunOfMissesIsNotAMismatch) {
  std::vector<std::string> script = numbered("w", 40);
  std::vector<std::string> heard = script;
  for (int i = 10; i < 10 + kMismatchRunWords - 1; ++i) heard[size_t(i)] = "noise";
  EXPECT_TRUE(check_script(words_at_seconds(script), words_at_seconds(heard)).matches());
}

TEST(ScriptCheck, NothingHeardIsAMismatch) {
  EXPECT_FALSE(check_script(words_at_seconds({"hello", "world"}), {}).matches());
}

}  // namespace
}  // namespace gesturegen
