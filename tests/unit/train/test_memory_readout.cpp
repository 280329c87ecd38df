// The memory ablation's shuffled readout (memory_readout.h): a seeded permutation in which every
// row reads another clip's row where one exists.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>

#include "core/common/input_error.h"
#include "core/train/memory_readout.h"

using namespace gesturegen;

namespace {
bool is_permutation_of_rows(std::vector<int64_t> order) {
  std::sort(order.begin(), order.end());
  for (size_t i = 0; i < order.size(); ++i)
    if (order[i] != int64_t(i)) return false;
  return true;
}
}  // namespace

TEST(MemoryReadout, ShuffledRowsReadAnotherClipEachRowOnceAndReproducibly) {
  // Uneven clips: 7, 3, 9 and 1 rows (none holds more than half, so every row can be served).
  std::vector<int32_t> clips;
  for (auto [clip, rows] : std::vector<std::pair<int32_t, int>>{{0, 7}, {1, 3}, {2, 9}, {3, 1}})
    clips.insert(clips.end(), size_t(rows), clip);
  const std::vector<int64_t> order = cross_clip_permutation(clips);
  ASSERT_EQ(order.size(), clips.size());
  EXPECT_TRUE(is_permutation_of_rows(order));
  for (size_t i = 0; i < clips.size(); ++i) EXPECT_NE(clips[size_t(order[i])], clips[i]) << "row " << i;
  EXPECT_EQ(cross_clip_permutation(clips), order);
  std::vector<int64_t> identity(clips.size());
  std::iota(identity.begin(), identity.end(), 0);
  EXPECT_NE(order, identity);
}

TEST(MemoryReadout, ClipsThatCannotAllBeServedStillGiveAPermutation) {
  // One clip, or one holding more than half the rows: some rows must keep their own clip's read.
  EXPECT_TRUE(is_permutation_of_rows(cross_clip_permutation(std::vector<int32_t>(9, 4))));
  EXPECT_TRUE(is_permutation_of_rows(cross_clip_permutation({0, 0, 0, 0, 0, 1, 2})));
  EXPECT_TRUE(cross_clip_permutation({}).empty());
}

TEST(MemoryReadout, AnAblationOfAModelWithoutADictionaryIsRefusedNamingTheOption) {
  EXPECT_NO_THROW(check_memory_readout(MemoryReadout::Normal, false, "speech2gesture"));
  EXPECT_NO_THROW(check_memory_readout(MemoryReadout::Shuffled, true, "demo"));
  try {
    check_memory_readout(MemoryReadout::Zeroed, false, "speech2gesture");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "arguments: --memory: is zeroed but the model has no dictionary (speech2gesture)");
  }
  EXPECT_STREQ(memory_readout_name(MemoryReadout::Shuffled), "shuffled");
}
