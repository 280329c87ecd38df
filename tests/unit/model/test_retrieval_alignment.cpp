// Moving the retrieved motion to where its words are spoken (core/model/retrieval_alignment.h),
// against shifts and flags worked out by hand.
#include <gtest/gtest.h>

#include "core/model/retrieval_alignment.h"

using namespace gesturegen;

namespace {

constexpr int64_t kFrames = 34;

// Motion whose every component on frame f is f, so a frame can be read back from its value.
torch::Tensor frame_numbered_motion(int64_t batch) {
  return torch::arange(kFrames, torch::kFloat32).view({1, kFrames, 1}).expand({batch, kFrames, 27}).clone();
}

// Word tokens: `word` on frames [first, first + length), pads elsewhere.
torch::Tensor words_at(std::vector<std::tuple<int64_t, int64_t, int64_t>> runs) {
  auto w = torch::zeros({1, kFrames}, torch::kInt64);
  for (auto [word, first, length] : runs) w.narrow(1, first, length).fill_(word);
  return w;
}

}  // namespace

TEST(RetrievalAlignment, SharedWordsFixTheShiftAndTheMotionMovesWithThem) {
  // Here "this" (7) is said on frames 20–24 and "house" (9) on 26–30; the retrieved segment said
  // them 5 frames earlier (15–19, 21–25) and "the" (3) where nothing matches.
  const auto words = words_at({{7, 20, 5}, {9, 26, 5}});
  const auto retrieved = words_at({{3, 2, 4}, {7, 15, 5}, {9, 21, 5}});
  const AlignedMotion a = align_by_words(frame_numbered_motion(1), words, retrieved);
  EXPECT_EQ(a.shift[0].item<int64_t>(), 5);
  for (int64_t t = 0; t < kFrames; ++t) {
    EXPECT_EQ(a.motion[0][t][0].item<float>(), float(std::clamp<int64_t>(t - 5, 0, kFrames - 1))) << t;
    const bool said = (t >= 20 && t < 25) || (t >= 26 && t < 31);
    EXPECT_EQ(a.matched[0][t].item<float>(), said ? 1.0f : 0.0f) << t;
  }
}

TEST(RetrievalAlignment, NoSharedWordLeavesTheMotionInPlaceAndFlagsNothing) {
  const auto words = words_at({{7, 3, 6}});
  const auto retrieved = words_at({{8, 10, 6}});
  const AlignedMotion a = align_by_words(frame_numbered_motion(1), words, retrieved);
  EXPECT_EQ(a.shift[0].item<int64_t>(), 0);
  EXPECT_TRUE(torch::equal(a.motion, frame_numbered_motion(1)));
  EXPECT_EQ(a.matched.sum().item<float>(), 0.0f);
  // Pads are never a match, however many the two share.
  const AlignedMotion pads = align_by_words(frame_numbered_motion(1), torch::zeros({1, kFrames}, torch::kInt64),
                                            torch::zeros({1, kFrames}, torch::kInt64));
  EXPECT_EQ(pads.shift[0].item<int64_t>(), 0);
  EXPECT_EQ(pads.matched.sum().item<float>(), 0.0f);
}

TEST(RetrievalAlignment, TiesGoToTheSmallestShiftAndEachRowIsAlignedOnItsOwn) {
  // Word 4 on frames 10–11 here; the retrieved segment says it twice, 3 frames later and 3
  // frames earlier: both shifts match 2 frames, +3 comes before −3.
  auto words = torch::cat({words_at({{4, 10, 2}}), words_at({{6, 0, 3}})});
  auto retrieved = torch::cat({words_at({{4, 7, 2}, {4, 13, 2}}), words_at({{6, 30, 3}})});
  const AlignedMotion a = align_by_words(frame_numbered_motion(2), words, retrieved);
  EXPECT_EQ(a.shift[0].item<int64_t>(), 3);
  EXPECT_EQ(a.shift[1].item<int64_t>(), -30);   // the second row's words were said 30 frames later
  EXPECT_EQ(a.motion[1][0][0].item<float>(), 30.0f);
  EXPECT_EQ(a.motion[1][10][0].item<float>(), 33.0f);   // beyond the retrieved end: its last frame held
}
