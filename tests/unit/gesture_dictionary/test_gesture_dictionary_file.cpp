// The gesture dictionary file (core/gesture_dictionary/gesture_dictionary.h): what it writes reads
// back the same, and each unusable field is refused by name.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/gesture_dictionary/gesture_dictionary.h"
#include "core/gesture_dictionary/phrase_matching.h"
#include "test_support/input_error_of.h"
#include "tests/unit/gesture_dictionary/dictionary_fixtures.h"

namespace gesturegen {
namespace {

using nlohmann::json;

GestureDictionary two_entries() {
  GestureDictionary dictionary;
  dictionary.entries.push_back(test::wobbling_entry("Enormous!", 9, 4));
  DictionaryEntry second = test::wobbling_entry("over there", 5, 0, 2.0);
  second.hand = GestureHand::Either;
  second.strength = 0.25f;
  second.offset = -3;
  second.enabled = false;
  second.threshold = 0.8f;
  second.source = {{"file", "take.bvh"}, {"frames", {10, 20}}};
  dictionary.entries.push_back(second);
  return dictionary;
}

TEST(GestureDictionaryFile, WhatIsWrittenReadsBackTheSame) {
  const auto dir = std::filesystem::temp_directory_path() / "gesturegen_dictionary_file";
  std::filesystem::create_directories(dir);
  const GestureDictionary written = two_entries();
  write_gesture_dictionary(dir / "my.dict.json", written);
  const GestureDictionary read = read_gesture_dictionary(dir / "my.dict.json");
  ASSERT_EQ(read.entries.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    const DictionaryEntry &a = written.entries[i], &b = read.entries[i];
    EXPECT_EQ(a.phrase, b.phrase);
    EXPECT_EQ(a.stroke, b.stroke);
    EXPECT_EQ(a.hand, b.hand);
    EXPECT_EQ(a.strength, b.strength);
    EXPECT_EQ(a.offset, b.offset);
    EXPECT_EQ(a.enabled, b.enabled);
    EXPECT_EQ(a.threshold, b.threshold);
    EXPECT_EQ(a.source, b.source);
    ASSERT_EQ(a.dir_vecs.rows(), b.dir_vecs.rows());
    EXPECT_LT((a.dir_vecs - b.dir_vecs).cwiseAbs().maxCoeff(), 1e-6f);
  }
  EXPECT_FALSE(read.entries[0].threshold);
  EXPECT_EQ(read.entries[0].similarity_threshold(), kDefaultSimilarityThreshold);
  std::filesystem::remove_all(dir);
}

TEST(GestureDictionaryFile, EachUnusableFieldIsRefusedByName) {
  const json good = gesture_dictionary_to_json(two_entries());
  auto refused = [&](const std::function<void(json&)>& spoil) {
    json document = good;
    spoil(document);
    return test::input_error_of([&] { parse_gesture_dictionary(document, "my.dict.json"); });
  };
  EXPECT_EQ(refused([](json& d) { d["format"] = "gesturegen-clip"; }),
            "my.dict.json: format: must be \"gesturegen-gesture-dictionary\", found \"gesturegen-clip\"");
  EXPECT_NE(refused([](json& d) { d["version"] = 2; }).find("version: is 2"), std::string::npos);
  EXPECT_NE(refused([](json& d) { d.erase("entries"); }).find("entries: is missing"), std::string::npos);
  EXPECT_NE(refused([](json& d) { d["extra"] = 1; }).find("extra"), std::string::npos);
  EXPECT_NE(refused([](json& d) { d["entries"][1]["phrase"] = "?!"; }).find("entries[1].phrase"), std::string::npos);
  EXPECT_NE(refused([](json& d) { d["entries"][0]["stroke"] = 9; }).find("entries[0].stroke"), std::string::npos);
  EXPECT_NE(refused([](json& d) { d["entries"][0]["strength"] = 1.5; }).find("entries[0].strength"), std::string::npos);
  EXPECT_NE(refused([](json& d) { d["entries"][0]["threshold"] = 0; }).find("entries[0].threshold"), std::string::npos);
  EXPECT_NE(refused([](json& d) { d["entries"][0]["hand"] = "both hands"; }).find("entries[0].hand"), std::string::npos);
  EXPECT_NE(refused([](json& d) { d["entries"][0]["dir_vecs"][2][7] = {0, 0, 3}; }).find("entries[0].dir_vecs[2][7]"),
            std::string::npos);
  EXPECT_NE(refused([](json& d) { auto& frames = d["entries"][1]["dir_vecs"];
    frames.erase(frames.begin(), frames.begin() + 3); }).find("entries[1].dir_vecs: has 2 frames"),
            std::string::npos);
  EXPECT_NE(refused([](json& d) { d["entries"][0]["stroek"] = 1; }).find("entries[0].stroek"), std::string::npos);
}

TEST(GestureDictionaryFile, AMissingOrBrokenFileIsAnInputError) {
  EXPECT_THROW(read_gesture_dictionary("/nonexistent/my.dict.json"), InputError);
  const auto path = std::filesystem::temp_directory_path() / "gesturegen_broken.dict.json";
  std::ofstream(path) << "{\"format\": \"gesturegen-gesture-dictionary\", ";
  EXPECT_NE(test::input_error_of([&] { read_gesture_dictionary(path); }).find(path.string()), std::string::npos);
  std::filesystem::remove(path);
}

TEST(PhraseWords, CaseAndPunctuationAreIgnored) {
  EXPECT_EQ(phrase_words("  Over, THERE!  "), (std::vector<std::string>{"over", "there"}));
  EXPECT_EQ(phrase_words("«Énorme»"), (std::vector<std::string>{"énorme"}));
  EXPECT_EQ(phrase_words("don't"), (std::vector<std::string>{"dont"}));
  EXPECT_TRUE(phrase_words(" ... — ").empty());
}

TEST(ActiveHand, TheArmThatTurnsMoreIsTheMotionsOwn) {
  DictionaryEntry entry = test::wobbling_entry("x", 10, 0);
  PoseSequence still_left = entry.dir_vecs;
  for (Eigen::Index f = 0; f < still_left.rows(); ++f)
    for (int b : {ted10::kLeftUpperArm, ted10::kLeftForearm}) bone_vector(still_left, f, b) = bone_vector(entry.dir_vecs, 0, b);
  EXPECT_EQ(active_hand(still_left), GestureHand::Right);
  PoseSequence still_right = entry.dir_vecs;
  for (Eigen::Index f = 0; f < still_right.rows(); ++f)
    for (int b : {ted10::kRightUpperArm, ted10::kRightForearm}) bone_vector(still_right, f, b) = bone_vector(entry.dir_vecs, 0, b);
  EXPECT_EQ(active_hand(still_right), GestureHand::Left);
}

}  // namespace
}  // namespace gesturegen
