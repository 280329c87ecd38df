// Long-form generation: the join rule (stride 30, 4-frame linear cross-fade), the frame count,
// determinism, audio-only input, unit-length output, bad input, and the batched schedule giving
// the sequential one's clip (to float32 rounding).
#include <gtest/gtest.h>

#include <cmath>

#include "core/common/input_error.h"
#include "core/generate/long_form_generation.h"
#include "test_support/test_paths.h"
#include "unit/generate/speechlike_signal.h"

using namespace gesturegen;

namespace {
ModelConfig tiny() { return read_model_config(test::source_dir() / "assets" / "configs" / "tiny.json"); }

PoseSequence constant_unit(float value) {
  return PoseSequence::Constant(34, ted10::kPoseDims, value);
}
}  // namespace

TEST(LongFormGeneration, JoinsCrossFadeWithSmoothstepWeightsOverTheFourSeedFrames) {
  // Unit 0 holds 0, unit 1 holds 1, unit 2 holds −1: frames 30..33 go 0.104, 0.352, 0.648,
  // 0.896 (3x² − 2x³ at x = 1/5 … 4/5, worked by hand); frames 60..63 go from 1 towards −1 by
  // the same weights.
  const float weights[4] = {0.104f, 0.352f, 0.648f, 0.896f};
  const PoseSequence out = blend_units({constant_unit(0), constant_unit(1), constant_unit(-1)}, 94);
  ASSERT_EQ(out.rows(), 94);
  for (int f = 0; f < 30; ++f) EXPECT_EQ(out(f, 5), 0.f) << f;
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(out(30 + j, 5), weights[j], 1e-6) << j;
  for (int f = 34; f < 60; ++f) EXPECT_EQ(out(f, 5), 1.f) << f;
  for (int j = 0; j < 4; ++j) EXPECT_NEAR(out(60 + j, 5), 1.f - 2.f * weights[j], 1e-6) << j;
  EXPECT_EQ(out(93, 5), -1.f);
  // No step is larger than 0.3 of the jump between the units, and the fade's first and last
  // steps are about a tenth of it: it leaves one unit and reaches the next without a kick.
  for (int f = 1; f < 94; ++f) EXPECT_LE(std::abs(out(f, 5) - out(f - 1, 5)), 2.f * 0.3f) << f;
  for (int f : {30, 34, 60, 64}) EXPECT_LE(std::abs(out(f, 5) - out(f - 1, 5)), 2.f * 0.105f) << f;
}

TEST(LongFormGeneration, FrameCountFollowsTheAudioLength) {
  EXPECT_EQ(generated_frame_count(16000), 15);
  EXPECT_EQ(generated_frame_count(16000 * 7 + 1), 106);
  EXPECT_EQ(generated_frame_count(1), 1);
}

TEST(LongFormGeneration, AudioAloneGivesADeterministicValidClipOfTheRightLength) {
  GestureNetwork net(tiny());
  const HashedTextFeaturiser featuriser;
  GenerationInput input;
  input.samples = test::speechlike(7.3);   // 110 frames → 4 units
  const PoseSequence a = generate_gestures(net, input, featuriser);
  const PoseSequence b = generate_gestures(net, input, featuriser);
  ASSERT_EQ(a.rows(), 110);
  EXPECT_TRUE(a.isApprox(b, 0.f)) << "the same input must give the same clip";
  for (int f = 0; f < a.rows(); ++f)
    for (int bone = 0; bone < ted10::kBoneCount; ++bone)
      EXPECT_NEAR(bone_vector(a, f, bone).norm(), 1.f, 1e-5);
  // A transcript changes what the dictionary is asked, so (with a memory) the clip changes.
  input.words = {{"hello", 0.2, 0.9}, {"world", 1.0, 1.6}, {"again", 3.1, 3.8}};
  const PoseSequence c = generate_gestures(net, input, featuriser);
  EXPECT_EQ(c.rows(), 110);
  EXPECT_FALSE(a.isApprox(c, 1e-7f));
}

TEST(LongFormGeneration, ShortAudioGivesOnlyItsFrames) {
  GestureNetwork net(tiny());
  GenerationInput input;
  input.samples = test::speechlike(0.5);
  EXPECT_EQ(generate_gestures(net, input, HashedTextFeaturiser{}).rows(), 8);
}

TEST(LongFormGeneration, EmptyAudioIsRefused) {
  GestureNetwork net(tiny());
  EXPECT_THROW(generate_gestures(net, GenerationInput{}, HashedTextFeaturiser{}), InputError);
}

namespace {
// Both schedules on the same speech and words; returns {sequential, batched}.
std::pair<PoseSequence, PoseSequence> both_schedules(GestureNetwork& net, double seconds) {
  const HashedTextFeaturiser featuriser;
  GenerationInput input;
  input.samples = test::speechlike(seconds);
  input.words = {{"so", 0.3, 0.5}, {"this", 0.6, 0.9}, {"is", 1.0, 1.2}, {"where", 2.4, 2.8}, {"we", 4.0, 4.2},
                 {"start", 6.1, 6.7}, {"and", 8.8, 9.0}, {"end", 11.5, 12.0}};
  return {generate_gestures(net, input, featuriser, UnitSchedule::Sequential),
          generate_gestures(net, input, featuriser, UnitSchedule::Batched)};
}

// Batched and sequential give the same clip to float32 rounding (kScheduleTolerance explains).
void expect_same_clip(const PoseSequence& a, const PoseSequence& b, const std::string& what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), kScheduleTolerance) << what;
}
}  // namespace

TEST(LongFormGeneration, BatchedScheduleGivesTheSequentialClip) {
  GestureNetwork net(tiny());
  const auto [sequential, batched] = both_schedules(net, 13.0);  // 195 frames → 7 units
  ASSERT_EQ(sequential.rows(), 195);
  expect_same_clip(sequential, batched, "tiny (UNet, dynamic memory)");
}

TEST(LongFormGeneration, BatchedScheduleMatchesWithoutADictionaryAndForEveryBackbone) {
  for (AudioBackbone backbone : {AudioBackbone::UNet, AudioBackbone::AST, AudioBackbone::Mixed}) {
    ModelConfig config = tiny();
    config.generator.backbone = backbone;
    GestureNetwork with_memory(config);
    const auto [a, b] = both_schedules(with_memory, 9.0);
    expect_same_clip(a, b, to_string(backbone) + " with memory");
    config.dictionary.enabled = false;  // the Speech2Gesture ablation
    GestureNetwork without(config);
    const auto [c, d] = both_schedules(without, 9.0);
    expect_same_clip(c, d, to_string(backbone) + " without memory");
  }
}

TEST(LongFormGeneration, BatchedScheduleMatchesWithEveryDecoderInputAndSmoothing) {
  // The batched schedule chains the seeds through each unit's last decoder_reach frames alone:
  // a deeper decoder, the output smoothing (which reaches further) and every optional decoder
  // input must still give the sequential clip.
  ModelConfig config = tiny();
  config.generator.decoder_layers = 4;
  config.generator.output_smoothing = 1.5;
  config.generator.word_feature_dims = 8;
  config.generator.retrieved_motion = true;
  GestureNetwork net(config);
  const auto [sequential, batched] = both_schedules(net, 9.0);
  expect_same_clip(sequential, batched, "4 decoder layers, smoothing σ 1.5, word features, retrieved motion");
}

TEST(LongFormGeneration, TheDecodersLastFramesComeFromItsReachAlone) {
  // decode_input on a unit's last decoder_reach(n) frames gives its last n frames as on all 34,
  // and one frame fewer does not (the reach is not larger than it needs to be).
  ModelConfig config = tiny();
  config.generator.output_smoothing = 1.0;
  GestureNetwork net(config);
  net->eval();
  torch::NoGradGuard no_grad;
  PoseGenerator& generator = net->generator();
  torch::manual_seed(3);
  const auto audio = torch::randn({2, 34, config.generator.audio_feature_dims});
  const auto value = torch::randn({2, net->dictionary()->values().size(1)});
  const auto seed = torch::randn({2, config.generator.seed_frames, 27}) * 0.1;
  const auto unseeded = generator->unseeded_input(audio, value);
  const auto seed_features = generator->seed_features(seed, torch::ones({2}));
  const auto whole = generator->decode_input(unseeded, seed_features);
  const int64_t n = config.generator.seed_frames, reach = generator->decoder_reach(n);
  ASSERT_LT(reach, 34);
  auto last_frames = [&](int64_t window) {
    return generator->decode_input(unseeded.narrow(2, 34 - window, window), seed_features).narrow(1, window - n, n);
  };
  EXPECT_TRUE(torch::allclose(last_frames(reach), whole.narrow(1, 34 - n, n), 1e-6, 1e-6));
  EXPECT_FALSE(torch::allclose(last_frames(reach - 1), whole.narrow(1, 34 - n, n), 1e-6, 1e-6));
}

namespace {
GenerationInput worded_speech(double seconds) {
  GenerationInput input;
  input.samples = test::speechlike(seconds);
  input.words = {{"so", 0.3, 0.5}, {"this", 0.6, 0.9}, {"is", 1.0, 1.2}, {"where", 2.4, 2.8}, {"we", 4.0, 4.2},
                 {"start", 6.1, 6.7}, {"and", 8.8, 9.0}};
  return input;
}
}  // namespace

TEST(LongFormGeneration, HandingTheUnitsTheirOwnMemoryReadsGivesTheSameClip) {
  // read_unit_memory reads exactly what generation reads, unit for unit: given back as the
  // override (evaluate --memory), they change nothing, in either schedule.
  ModelConfig config = tiny();
  config.generator.retrieved_motion = true;  // the words of the read reach the decoder too
  GestureNetwork net(config);
  const HashedTextFeaturiser featuriser;
  GenerationInput input = worded_speech(9.0);  // 135 frames → 5 units
  const DictionaryLookup own = read_unit_memory(net, input, featuriser);
  ASSERT_EQ(own.value.size(0), unit_count(135));
  for (UnitSchedule schedule : {UnitSchedule::Batched, UnitSchedule::Sequential}) {
    GenerationInput overridden = input;
    overridden.value_override = own.value;
    overridden.value_words_override = own.words;
    const PoseSequence a = generate_gestures(net, input, featuriser, schedule);
    const PoseSequence b = generate_gestures(net, overridden, featuriser, schedule);
    EXPECT_TRUE(a.isApprox(b, 0.f)) << (schedule == UnitSchedule::Batched ? "batched" : "sequential");
  }
}

TEST(LongFormGeneration, AnotherMemoryReadoutChangesTheClipAndAWrongRowCountIsRefused) {
  GestureNetwork net(tiny());
  const HashedTextFeaturiser featuriser;
  GenerationInput input = worded_speech(9.0);
  const DictionaryLookup own = read_unit_memory(net, input, featuriser);
  torch::manual_seed(3);
  GenerationInput other = input;
  other.value_override = torch::randn_like(own.value);
  EXPECT_FALSE(generate_gestures(net, input, featuriser).isApprox(generate_gestures(net, other, featuriser), 1e-5f));
  other.value_override = torch::randn({own.value.size(0) - 1, own.value.size(1)});
  EXPECT_THROW(generate_gestures(net, other, featuriser), std::invalid_argument);
}
