// The synthetic corpus: its own deterministic random numbers, anatomically plausible poses from
// joint angles, gestures that follow the word classes and the speech energy, and byte-identical
// corpora for the same seed.
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <set>

#include "core/data/synthetic_corpus.h"
#include "core/data/synthetic_pose.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

double angle_degrees(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0f, 1.0f)) * 180.0 / M_PI;
}

TEST(SyntheticRandom, SameSeedSameNumbersAndStreamsDiffer) {
  SyntheticRandom a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const uint64_t x = a.next();
    EXPECT_EQ(x, b.next());
    EXPECT_NE(x, c.next());
  }
  SyntheticRandom s1 = SyntheticRandom::stream(7, 2, 0), s2 = SyntheticRandom::stream(7, 2, 1);
  EXPECT_NE(s1.next(), s2.next());
  SyntheticRandom u(9);
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4000; ++i) {
    const double x = u.uniform();
    ASSERT_GE(x, 0.0);
    ASSERT_LT(x, 1.0);
    ++counts[u.below(4)];
  }
  for (int c4 : counts) EXPECT_NEAR(c4, 1000, 150);
}

TEST(SyntheticPose, ElbowFlexionIsTheAngleBetweenUpperArmAndForearm) {
  SyntheticPose pose;
  pose.lean_forward = 0;
  for (double elbow : {0.0, 35.0, 90.0, 140.0}) {
    pose.left = {40, 30, elbow, 20};
    pose.right = {20, 10, elbow, -10};
    const JointPositions j = synthetic_joint_positions(pose);
    EXPECT_NEAR(angle_degrees(j[5] - j[4], j[6] - j[5]), elbow, 0.05);  // float acos near 0°
    EXPECT_NEAR(angle_degrees(j[8] - j[7], j[9] - j[8]), elbow, 0.05);
    // Elevation is the upper arm's angle from hanging straight down (+y in the dataset frame).
    EXPECT_NEAR(angle_degrees(j[5] - j[4], Eigen::Vector3f(0, 1, 0)), 40.0, 1e-3);
  }
}

TEST(SyntheticPose, RestPoseStandsUprightWithArmsAtTheSides) {
  const SyntheticPose rest;
  ASSERT_TRUE(arm_is_plausible(rest.left, Side::Left));
  ASSERT_TRUE(arm_is_plausible(rest.right, Side::Right));
  const JointPositions j = synthetic_joint_positions(rest);
  EXPECT_LT(j[ted10::kNeck].y(), -0.2f);                       // neck above the spine (up is −y)
  EXPECT_LT(j[ted10::kHead].y(), j[ted10::kNeck].y());
  EXPECT_LT(j[ted10::kLeftWrist].x(), -0.1f);                  // the character's left is −x
  EXPECT_GT(j[ted10::kRightWrist].x(), 0.1f);
  EXPECT_GT(j[ted10::kLeftWrist].y(), j[ted10::kLeftShoulder].y());  // hands hang below shoulders
  EXPECT_GT(j[ted10::kNose].z(), j[ted10::kNeck].z());         // facing +z
}

TEST(SyntheticPose, MakePlausibleNeverLeavesAHandBehindTheBackOrInTheTorso) {
  SyntheticRandom random(3);
  const ArmAngles rest;
  int corrected = 0;
  for (int i = 0; i < 3000; ++i) {
    const ArmAngles wild{random.uniform(-20, 140), random.uniform(-90, 180), random.uniform(-30, 180), random.uniform(-60, 90)};
    for (Side side : {Side::Left, Side::Right}) {
      const ArmAngles arm = make_plausible(wild, side, rest);
      ASSERT_TRUE(arm_is_plausible(arm, side));
      EXPECT_GE(arm.elbow, 0.0);
      EXPECT_LE(arm.elbow, 145.0);
      if (!arm_is_plausible(clamp_to_range(wild), side)) ++corrected;
      SyntheticPose pose;
      pose.lean_forward = 0;
      (side == Side::Left ? pose.left : pose.right) = arm;
      const JointPositions j = synthetic_joint_positions(pose);
      const Eigen::Vector3f wrist = j[side == Side::Left ? 6 : 9];
      EXPECT_GE(wrist.z(), -0.05f - 1e-5f);
      const bool in_torso = std::abs(wrist.x()) < 0.16f && wrist.y() > -0.30f && wrist.y() < 0.20f &&
                            wrist.z() > -0.12f && wrist.z() < 0.10f;
      EXPECT_FALSE(in_torso) << wrist.transpose();
    }
  }
  EXPECT_GT(corrected, 100);  // the check had work to do
}

// Words at known times, all gesturing (rates 1), for checking what each class does.
struct Scene {
  std::vector<GestureWord> words;
  SpeakerStyle style;
};

Scene scene_with(WordClass c, double energy = 0.8, int ordinal = 0) {
  Scene s;
  s.style = make_speaker(1, 0);
  s.style.amplitude = 1.0;
  s.style.right_handed = true;
  s.style.two_handed = 0;
  s.style.beat_rate = 1;
  s.style.gesture_rate.fill(1.0);
  GestureWord w;
  w.word = {"word", c, ordinal};
  w.start_s = 1.0;
  w.end_s = 1.4;
  w.energy = energy;
  s.words.push_back(w);
  return s;
}

// Joint positions at the stroke's end of the scene's only gesture (mean bone lengths).
JointPositions at_stroke(const Scene& s, GesturePhrase* phrase = nullptr) {
  SyntheticRandom random(11);
  const GestureTrack track = synthesise_gestures(s.words, 45, s.style, random);
  EXPECT_EQ(track.phrases.size(), 1u);
  if (track.phrases.empty()) return {};
  if (phrase) *phrase = track.phrases[0];
  const int frame = static_cast<int>(std::lround((track.phrases[0].hold_end_s - 0.05) * 15));
  return joint_positions(track.dir_vecs, frame);
}

TEST(SyntheticGestures, EachWordClassHasItsOwnShape) {
  SyntheticRandom rest_random(1);
  const JointPositions rest = joint_positions(synthesise_gestures({}, 5, scene_with(WordClass::Content).style, rest_random).dir_vecs, 2);
  // Self-reference: the right hand comes to the chest, in front of it.
  const JointPositions self = at_stroke(scene_with(WordClass::Self));
  EXPECT_LT(std::abs(self[9].x()), 0.17f);
  EXPECT_GT(self[9].z(), 0.08f);
  EXPECT_LT(self[9].y(), 0.05f);
  // Deixis: a nearly straight, raised arm.
  const JointPositions point = at_stroke(scene_with(WordClass::Deixis));
  EXPECT_LT(angle_degrees(point[8] - point[7], point[9] - point[8]), 30.0);
  EXPECT_LT(point[9].y(), rest[9].y() - 0.3f);
  // Size: hands far apart for "big", close together for "small".
  const float apart = (at_stroke(scene_with(WordClass::SizeBig))[6] - at_stroke(scene_with(WordClass::SizeBig))[9]).norm();
  const float together = (at_stroke(scene_with(WordClass::SizeSmall))[6] - at_stroke(scene_with(WordClass::SizeSmall))[9]).norm();
  EXPECT_GT(apart, (rest[6] - rest[9]).norm() + 0.2f);
  EXPECT_LT(together, 0.35f);
  // Question: both forearms forward (palms-up pose): wrists in front of the elbows.
  const JointPositions question = at_stroke(scene_with(WordClass::Question));
  EXPECT_GT(question[6].z(), question[5].z() + 0.1f);
  EXPECT_GT(question[9].z(), question[8].z() + 0.1f);
  // Enumeration: the hand's position moves outward with the count.
  EXPECT_GT(at_stroke(scene_with(WordClass::Enumeration, 0.8, 3))[9].x(),
            at_stroke(scene_with(WordClass::Enumeration, 0.8, 1))[9].x() + 0.05f);
  // A function word makes no gesture.
  SyntheticRandom random(1);
  EXPECT_TRUE(synthesise_gestures(scene_with(WordClass::Function).words, 45, scene_with(WordClass::Function).style, random).phrases.empty());
}

TEST(SyntheticGestures, PhrasesArePreparedBeforeTheWordAndRetractAfter) {
  for (WordClass c : {WordClass::Self, WordClass::Addressee, WordClass::Negation, WordClass::Emphasis, WordClass::Content}) {
    GesturePhrase p;
    at_stroke(scene_with(c), &p);
    EXPECT_LT(p.prep_start_s, p.stroke_start_s);
    EXPECT_LE(p.stroke_start_s, 1.0);  // the stroke meets the word's onset
    EXPECT_LT(p.stroke_start_s, p.stroke_end_s);
    EXPECT_LE(p.stroke_end_s, p.hold_end_s);
    EXPECT_LT(p.hold_end_s, p.retract_end_s);
  }
}

// How far the right wrist travels during the beat's stroke.
float beat_stroke_travel(double energy) {
  const Scene s = scene_with(WordClass::Content, energy);
  SyntheticRandom random(11);
  const GestureTrack track = synthesise_gestures(s.words, 45, s.style, random);
  EXPECT_EQ(track.phrases.size(), 1u);
  if (track.phrases.empty()) return 0;
  const auto& p = track.phrases[0];
  const JointPositions a = joint_positions(track.dir_vecs, static_cast<int>(std::floor(p.stroke_start_s * 15)));
  const JointPositions b = joint_positions(track.dir_vecs, static_cast<int>(std::ceil(p.stroke_end_s * 15)));
  return (a[9] - b[9]).norm();
}

TEST(SyntheticGestures, BeatsFollowTheSpeechEnergy) {
  EXPECT_GT(beat_stroke_travel(1.0), 1.5f * beat_stroke_travel(0.5));
  // Below the stress threshold: no beat.
  const Scene quiet = scene_with(WordClass::Content, kStressThreshold - 0.1);
  SyntheticRandom random(1);
  EXPECT_TRUE(synthesise_gestures(quiet.words, 45, quiet.style, random).phrases.empty());
}

std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(SyntheticCorpus, SameSeedGivesByteIdenticalFilesAndAnotherSeedDoesNot) {
  const auto a = test::scratch_dir("synth-a"), b = test::scratch_dir("synth-b"), c = test::scratch_dir("synth-c");
  write_synthetic_corpus({a, 3, 77, 2, {}});
  write_synthetic_corpus({b, 3, 77, 2, {}});
  write_synthetic_corpus({c, 3, 78, 2, {}});
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(a)) {
    ++files;
    const auto name = entry.path().filename();
    EXPECT_EQ(file_bytes(entry.path()), file_bytes(b / name)) << name;
    if (name.string() != "corpus.json") EXPECT_NE(file_bytes(entry.path()), file_bytes(c / name)) << name;
  }
  EXPECT_EQ(files, 3 * 3 + 1);
}

TEST(SyntheticCorpus, ClipsLastAsLongAsTheSpeechAndStayPlausible) {
  const auto dir = test::scratch_dir("synth-props");
  write_synthetic_corpus({dir, 4, 5, 4, {}});
  const nlohmann::json corpus = nlohmann::json::parse(file_bytes(dir / "corpus.json"));
  ASSERT_EQ(corpus["clips"].size(), 4u);
  std::set<std::string> voices;
  for (const auto& s : corpus["speakers"]) voices.insert(s["voice"].get<std::string>());
  EXPECT_EQ(voices.size(), 4u);
  for (const auto& entry : corpus["clips"]) {
    const std::string name = entry["name"];
    const Clip clip = read_clip(dir / (name + ".clip.json"));
    const MonoAudio audio = load_audio(dir / (name + ".wav"));
    EXPECT_EQ(clip.frame_count(), static_cast<Eigen::Index>(std::floor(audio.duration_s() * 15)));
    EXPECT_GT(clip.frame_count(), 34);
    ASSERT_TRUE(clip.transcript.has_value());
    EXPECT_LE(clip.transcript->back().end_s, audio.duration_s());
    EXPECT_GT(clip.provenance["gestures"].size(), 0u) << name;
    for (Eigen::Index f = 0; f < clip.frame_count(); ++f) {
      const JointPositions j = joint_positions(clip.dir_vecs, f);
      EXPECT_LT(j[ted10::kNeck].y(), -0.24f);
      for (int side = 0; side < 2; ++side) {
        const Eigen::Vector3f shoulder = j[4 + 3 * side], elbow = j[5 + 3 * side], wrist = j[6 + 3 * side];
        EXPECT_LE(angle_degrees(elbow - shoulder, wrist - elbow), 145.5);
        EXPECT_GE(wrist.z(), -0.1f) << name << " frame " << f;  // never behind the back
        EXPECT_FALSE(std::abs(wrist.x()) < 0.14f && wrist.y() > -0.28f && wrist.y() < 0.18f && wrist.z() > -0.1f &&
                     wrist.z() < 0.07f)
            << name << " frame " << f << ": wrist inside the torso";
      }
    }
  }
}

TEST(SyntheticSynonyms, EveryGesturingWordHasOneAndNoneIsACorpusWord) {
  const std::set<std::string> vocabulary = corpus_vocabulary();
  EXPECT_TRUE(vocabulary.count("big") && vocabulary.count("garden") && vocabulary.count("think") && vocabulary.count("i"));
  for (const auto& [word, synonym] : gesture_word_synonyms()) {
    EXPECT_TRUE(vocabulary.count(word)) << word << " is not a corpus word";
    EXPECT_FALSE(vocabulary.count(synonym)) << "the synonym of " << word << ", " << synonym << ", is a corpus word";
    for (char c : synonym) EXPECT_TRUE(std::islower(static_cast<unsigned char>(c))) << synonym;  // one plain word
  }
  // Every gesturing word any sentence can hold has a synonym.
  SyntheticRandom random(5);
  for (int i = 0; i < 400; ++i)
    for (const SyntheticWord& w : generate_sentence(random).words)
      if (w.word_class != WordClass::Function && w.word_class != WordClass::Content)
        EXPECT_TRUE(gesture_word_synonyms().count(w.text)) << w.text;
}

TEST(SyntheticSynonyms, ASynonymClipSaysTheSameSentencesWithOnlyTheGesturingWordsChanged) {
  const SpeakerStyle speaker = make_speaker(9, 1);
  for (int index : {0, 3}) {
    const SyntheticClip original = synthesise_clip(9, index, speaker);
    const SyntheticClip synonyms = synthesise_clip(9, index, speaker, true);
    EXPECT_EQ(synonyms.clip.provenance["words"], "synonyms");
    // The same content and gesturing words in the same order and classes, the gesturing ones
    // replaced by their synonyms. (Function words are left out: the voice may fold a pair such
    // as "no one" into one spoken word, and "nope one" into two.)
    auto lower = [](std::string w) {
      for (char& c : w) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      return w;
    };
    auto carrying = [&](const SyntheticClip& c) {
      std::vector<std::pair<std::string, std::string>> words;  // (class, word)
      const auto& classes = c.clip.provenance["word_classes"];
      for (size_t w = 0; w < c.transcript.size(); ++w)
        if (classes[w] != "function") words.emplace_back(classes[w], lower(c.transcript[w].word));
      return words;
    };
    const auto a = carrying(original), b = carrying(synonyms);
    ASSERT_EQ(a.size(), b.size()) << index;
    int replaced = 0;
    for (size_t w = 0; w < a.size(); ++w) {
      EXPECT_EQ(a[w].first, b[w].first) << index << " word " << w;
      if (a[w].first == "content") {
        EXPECT_EQ(a[w].second, b[w].second) << index << " word " << w;
      } else {
        EXPECT_EQ(gesture_word_synonyms().at(a[w].second), b[w].second) << index << " word " << w;
        ++replaced;
      }
    }
    EXPECT_GT(replaced, 0);
    // Its lexicon gestures are carried by the synonyms (which of them gesture, and the beats,
    // follow the new speech as in any clip).
    std::set<std::string> synonym_words;
    for (const auto& [word, synonym] : gesture_word_synonyms()) synonym_words.insert(synonym);
    int lexicon = 0;
    for (const auto& phrase : synonyms.clip.provenance["gestures"]) {
      if (phrase["gesture"] == "beat") continue;
      EXPECT_TRUE(synonym_words.count(phrase["word"].get<std::string>())) << phrase.dump();
      ++lexicon;
    }
    EXPECT_GT(lexicon, 0) << index;
  }
}

}  // namespace
}  // namespace gesturegen
