// The word-audio swap augmentation (core/train/word_audio_swap.h) on hand-made segments.
#include <gtest/gtest.h>

#include "core/train/word_audio_swap.h"

using namespace gesturegen;

namespace {
// Two segments of 4 pose frames over 8 mel frames: segment 0 says word 5 (frames 0–1), pauses
// (frame 2), says word 9 (frame 3); segment 1 says word 7 throughout.
torch::Tensor two_segments() { return torch::tensor({5, 5, 0, 9, 7, 7, 7, 7}, torch::kInt64).view({2, 4}); }
}  // namespace

TEST(WordAudioSwap, EachWordTakesTheDrawOfItsRunAndPausesAreNeverSwapped) {
  // Draws per run index: segment 0 swaps run 0 (word 5) and run 2 (word 9) but not run 1 (the
  // pause, which must stay unswapped whatever its draw says: draw it true to check).
  const auto draws = torch::tensor({1, 1, 1, 0, 0, 0, 0, 0}, torch::kBool).view({2, 4});
  const auto mel = swapped_mel_frames(two_segments(), draws, 8);
  // Mel frame m lies in pose frame m·4/8: frames 0–3 ↔ word 5, 4–5 ↔ the pause, 6–7 ↔ word 9.
  const auto expected = torch::tensor({1, 1, 1, 1, 0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 0}, torch::kBool).view({2, 8});
  EXPECT_TRUE(torch::equal(mel, expected));
  // Only run 1's draw set, for segment 0: that is the pause, so nothing is swapped there.
  const auto pause_only = torch::tensor({0, 1, 0, 0, 1, 0, 0, 0}, torch::kBool).view({2, 4});
  const auto mel2 = swapped_mel_frames(two_segments(), pause_only, 8);
  EXPECT_FALSE(mel2[0].any().item<bool>());
  EXPECT_TRUE(mel2[1].all().item<bool>());  // segment 1's single word took its run-0 draw
}

TEST(WordAudioSwap, SwappedFramesCarryTheNextSegmentsSoundAndTheRestKeepTheirOwn) {
  torch::manual_seed(3);
  const auto log_mel = -torch::rand({2, 3, 8}) * 80;
  const auto tokens = two_segments();
  // Probability 0 draws nothing and changes nothing; probability 1 swaps every spoken frame.
  EXPECT_TRUE(torch::equal(swap_word_audio(log_mel, tokens, 0.0), log_mel));
  const auto swapped = swap_word_audio(log_mel, tokens, 1.0);
  const auto rolled = log_mel.roll(1, 0);
  for (int64_t m = 0; m < 8; ++m) {
    const bool pause = m == 4 || m == 5;  // segment 0's pause
    EXPECT_TRUE(torch::equal(swapped[0].select(1, m), pause ? log_mel[0].select(1, m) : rolled[0].select(1, m))) << m;
    EXPECT_TRUE(torch::equal(swapped[1].select(1, m), rolled[1].select(1, m))) << m;
  }
  // A batch of one has no other segment to borrow from: unchanged.
  EXPECT_TRUE(torch::equal(swap_word_audio(log_mel.slice(0, 0, 1), tokens.slice(0, 0, 1), 1.0), log_mel.slice(0, 0, 1)));
}

TEST(WordAudioSwap, AboutTheGivenShareOfWordsIsSwapped) {
  torch::manual_seed(11);
  // 4,000 segments, each one word per frame pair (17 words of 2 frames): every word's two frames
  // share one draw, so the swapped share of frames is the share of words.
  const auto tokens = (torch::arange(34, torch::kInt64).div(2, "floor") + 1).repeat({4000, 1});
  const auto log_mel = torch::arange(4000, torch::kFloat32).view({4000, 1, 1}).expand({4000, 1, 70}).contiguous();
  const auto swapped = swap_word_audio(log_mel, tokens, 0.3);
  const double share = swapped.ne(log_mel).to(torch::kFloat64).mean().item<double>();
  EXPECT_NEAR(share, 0.3, 0.01);
}
