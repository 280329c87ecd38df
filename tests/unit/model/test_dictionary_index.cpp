// The dictionary's ANN index (dictionary_index.h) against exact search: recall@k and the first
// neighbour on random unit keys, left-out slots (never answered, the rest ranked as exact search
// ranks them), the value the generator reads, a rebuild after the memory changes, exact search
// for small memories, training reads and a build that has not paid yet.
#include <gtest/gtest.h>

#include <cstdlib>

#include "core/bench/speech_words.h"
#include "core/common/input_error.h"
#include "core/model/dictionary_index.h"
#include "core/model/dictionary_network.h"

using namespace gesturegen;

namespace {

torch::Tensor unit_rows(int64_t rows, int64_t dims, uint64_t seed) {
  auto generator = at::detail::createCPUGenerator(seed);
  return torch::nn::functional::normalize(torch::randn({rows, dims}, generator),
                                          torch::nn::functional::NormalizeFuncOptions().dim(1));
}

// Exact top-k by brute force, written independently of DictionaryNetworkImpl::exact_nearest.
torch::Tensor brute_force_top_k(const torch::Tensor& keys, const torch::Tensor& queries, int64_t k) {
  return std::get<1>(queries.matmul(keys.t()).topk(k, 1, true, true));
}

double recall(const torch::Tensor& exact, const torch::Tensor& found) {
  return exact.unsqueeze(2).eq(found.unsqueeze(1)).any(2).to(torch::kFloat64).mean().item<double>();
}

double first_agreement(const torch::Tensor& exact, const torch::Tensor& found) {
  return exact.select(1, 0).eq(found.select(1, 0)).to(torch::kFloat64).mean().item<double>();
}

DictionaryNetwork memory_of(int64_t slots, int64_t key_dims = 128, int64_t top_k = 16) {
  DictionaryConfig config;
  config.memory_size = slots;
  config.key_dims = key_dims;
  config.top_k = top_k;
  DictionaryNetwork dictionary(config, 384, 32);
  dictionary->eval();
  // A full memory, as after training: no slot is left out as never written.
  dictionary->slot_clip().fill_(kUnknownWriter);
  return dictionary;
}

// The slots a dictionary's eval reads leave out of its index: the never-written ones
// (DictionaryNetworkImpl::nearest).
LeftOutSlots left_out_of(DictionaryNetworkImpl& dictionary) { return LeftOutSlots{dictionary.slot_clip(), kNeverWritten}; }

}  // namespace

TEST(DictionaryIndex, RecallAndFirstNeighbourOnRandomUnitKeys) {
  // Random directions in 16-d. (In 128-d random directions have no neighbourhoods at all, and
  // no index beats a full scan there: docs/model.md. The memory's real keys are tested below.)
  const auto keys = unit_rows(10'000, 16, 3);
  const auto queries = unit_rows(400, 16, 4);
  DictionaryIndex index(DictionaryIndexMode::Indexed);
  index.build(keys);
  ASSERT_TRUE(index.current_for(keys));
  const auto [found, similarities] = index.search(queries, 16);
  const auto exact = brute_force_top_k(keys, queries, 16);
  EXPECT_GE(recall(exact, found), 0.95);
  EXPECT_GE(first_agreement(exact, found), 0.99);
  // Answers come most similar first, with the cosine of the slot they name.
  const auto cosines = (queries.unsqueeze(1) * keys.index_select(0, found.reshape(-1)).reshape({400, 16, 16})).sum(2);
  EXPECT_TRUE(torch::allclose(similarities, cosines, 1e-5, 1e-5));
  EXPECT_TRUE(similarities.slice(1, 0, 15).ge(similarities.slice(1, 1, 16)).all().item<bool>());
  EXPECT_GT(index.memory_bytes(), 10'000 * 16 * 4);  // it holds a copy of the keys and the links
}

TEST(DictionaryIndex, EqualKeysAreOnePointAndAnswerEverySlotThatHoldsThem) {
  // 2,000 distinct 16-d keys, each held by three slots far apart (slot i, i + 2,000, i + 4,000).
  const auto distinct = unit_rows(2'000, 16, 11);
  const auto keys = torch::cat({distinct, distinct, distinct});
  const auto queries = unit_rows(200, 16, 12);
  DictionaryIndex index(DictionaryIndexMode::Indexed);
  index.build(keys);
  EXPECT_EQ(index.held_slots(), 6'000);
  const auto [found, similarities] = index.search(queries, 6);
  const auto exact = brute_force_top_k(distinct, queries, 2);
  int64_t both_first_keys = 0;
  for (int64_t q = 0; q < 200; ++q) {
    // The nearest key's three slots come first, in slot order, with that key's cosine.
    const int64_t nearest = exact[q][0].item<int64_t>();
    for (int64_t c = 0; c < 3; ++c) EXPECT_EQ(found[q][c].item<int64_t>(), nearest + 2'000 * c) << "query " << q;
    both_first_keys += found[q][3].item<int64_t>() == exact[q][1].item<int64_t>();
  }
  EXPECT_GE(both_first_keys, 196);  // and then, nearly always, the second key's first slot
  const auto cosines = (queries.unsqueeze(1) * keys.index_select(0, found.reshape(-1)).reshape({200, 6, 16})).sum(2);
  EXPECT_TRUE(torch::allclose(similarities, cosines, 1e-5, 1e-5));
  // A memory of nothing but copies of one key answers k slots of it, none invented.
  const auto same = distinct.narrow(0, 0, 1).expand({50, 16}).contiguous();
  index.build(same);
  const auto all = index.search(queries.narrow(0, 0, 3), 16).first;
  EXPECT_TRUE(torch::equal(all[0], torch::arange(16, torch::kInt64)));
}

TEST(DictionaryIndex, TheSameKeysGiveTheSameAnswers) {
  const auto keys = unit_rows(3'000, 64, 5);
  const auto queries = unit_rows(100, 64, 6);
  DictionaryIndex a(DictionaryIndexMode::Indexed), b(DictionaryIndexMode::Indexed);
  a.build(keys);
  b.build(keys);
  EXPECT_TRUE(torch::equal(a.search(queries, 8).first, b.search(queries, 8).first));
}

TEST(DictionaryIndex, LeftOutSlotsAreNeverAnsweredAndTheRestRankAsExactSearch) {
  // Every third slot is tagged −1 (as a dictionary tags a never-written slot): exact search
  // ranks those after all others, so the index must answer from the other slots alone.
  const auto keys = unit_rows(6'000, 16, 21);
  torch::Tensor tags = torch::arange(6'000, torch::kInt64).remainder(3).eq(0).to(torch::kInt64) * -1;
  const LeftOutSlots left_out{tags, -1};
  const auto held = tags.ne(-1).nonzero().reshape(-1);
  // Queries: noisy copies of left-out keys, whose own (left-out) slot would be their exact 1-NN.
  const auto left = tags.eq(-1).nonzero().reshape(-1).narrow(0, 0, 300);
  const auto queries = torch::nn::functional::normalize(
      keys.index_select(0, left) + 0.05 * unit_rows(300, 16, 22),
      torch::nn::functional::NormalizeFuncOptions().dim(1));
  DictionaryIndex index(DictionaryIndexMode::Indexed);
  int exact_calls = 0;
  auto never = [&] { ++exact_calls; return std::make_pair(torch::Tensor(), torch::Tensor()); };
  const auto found = index.nearest(keys, queries, 16, never, left_out).first;
  EXPECT_EQ(exact_calls, 0);
  EXPECT_EQ(index.held_slots(), held.numel());
  EXPECT_FALSE(tags.index_select(0, found.reshape(-1)).eq(-1).any().item<bool>()) << "a left-out slot was answered";
  // The reference: brute force over the held slots only, mapped back to slot indices.
  const auto exact = held.index_select(0, brute_force_top_k(keys.index_select(0, held), queries, 16).reshape(-1))
                         .reshape({300, 16});
  EXPECT_GE(recall(exact, found), 0.95);
  EXPECT_GE(first_agreement(exact, found), 0.99);
  EXPECT_TRUE(index.current_for(keys, left_out));
  EXPECT_FALSE(index.current_for(keys)) << "built without those slots: not current for all of them";
  // Writing a tag (a slot gets written) moves the tags' version: the next read rebuilds.
  tags[0] = 7;
  EXPECT_FALSE(index.current_for(keys, left_out));
  index.nearest(keys, queries, 16, never, left_out);
  EXPECT_EQ(index.builds(), 2);
  EXPECT_EQ(index.held_slots(), held.numel() + 1);
}

TEST(DictionaryIndex, FewerHeldSlotsThanKGoToExactSearch) {
  // Exact search fills a read with left-out slots when fewer than k others exist: the index,
  // which holds only the others, cannot, so exact search answers.
  const auto keys = unit_rows(500, 8, 23);
  const torch::Tensor tags = torch::full({500}, int64_t(-1), torch::kInt64);
  tags.narrow(0, 0, 5).fill_(3);
  const auto queries = unit_rows(4, 8, 24);
  DictionaryIndex index(DictionaryIndexMode::Indexed);
  const auto reference = std::make_pair(torch::zeros({4, 8}, torch::kInt64), torch::zeros({4, 8}));
  int exact_calls = 0;
  const auto answer = index.nearest(keys, queries, 8, [&] { ++exact_calls; return reference; }, LeftOutSlots{tags, -1});
  EXPECT_EQ(exact_calls, 1);
  EXPECT_EQ(index.held_slots(), 5);
  EXPECT_TRUE(torch::equal(answer.first, reference.first));
}

TEST(DictionaryIndex, TheGeneratorReadsTheExactFirstNeighboursValue) {
  // A memory of speech text (query-encoder keys of word windows), read with the text of new speech.
  DictionaryNetwork dictionary = memory_of(6'000);
  fill_with_speech_keys(*dictionary, 2);
  dictionary->index() = DictionaryIndex(DictionaryIndexMode::Indexed);
  torch::NoGradGuard no_grad;
  const DictionaryLookup indexed = dictionary->lookup(speech_text_features(300, 30, 77));
  EXPECT_EQ(dictionary->index().builds(), 1);
  const auto exact = dictionary->exact_nearest(indexed.query, 16).first;
  EXPECT_GE(recall(exact, indexed.neighbours), 0.95);
  // The first neighbour is exact search's slot, or one holding the same key (a duplicate text).
  const auto first = indexed.neighbours.select(1, 0), exact_first = exact.select(1, 0);
  const auto same = first.eq(exact_first).logical_or(
      dictionary->keys().index_select(0, first).eq(dictionary->keys().index_select(0, exact_first)).all(1));
  EXPECT_GE(same.to(torch::kFloat64).mean().item<double>(), 0.99);
  // V_{n1} is the value of the index's first neighbour.
  EXPECT_TRUE(torch::equal(indexed.value, dictionary->values().index_select(0, first)));
}

TEST(DictionaryIndex, RebuildsAfterTheMemoryChanges) {
  DictionaryNetwork dictionary = memory_of(2'000, 32, 4);
  dictionary->index() = DictionaryIndex(DictionaryIndexMode::Indexed);
  torch::NoGradGuard no_grad;
  const auto text = torch::randn({1, 384}, at::detail::createCPUGenerator(9));
  const DictionaryLookup before = dictionary->lookup(text);
  EXPECT_EQ(dictionary->index().builds(), 1);
  dictionary->lookup(text);
  EXPECT_EQ(dictionary->index().builds(), 1) << "an unchanged memory is not rebuilt";
  // An update writes the query into a slot (a negative: no random value is near a target whose
  // softmax is one-hot), so the next read must see it as its first neighbour, at cosine 1.
  torch::Tensor target = torch::zeros({1, 32});
  target[0][0] = 100.0;
  const auto updates = dictionary->update(
      before.query, target,
      PairWriters{torch::zeros({1}, torch::kInt64), torch::zeros({1}, torch::kInt64), torch::zeros({1, 34}, torch::kInt64)});
  ASSERT_EQ(updates.size(), 1u);
  ASSERT_FALSE(updates[0].positive);
  EXPECT_FALSE(dictionary->index().current_for(dictionary->keys(), left_out_of(*dictionary)));
  const DictionaryLookup after = dictionary->lookup(text);
  EXPECT_EQ(dictionary->index().builds(), 2);
  EXPECT_EQ(after.neighbours[0][0].item<int64_t>(), updates[0].slot);
  EXPECT_NEAR(after.similarities[0][0].item<float>(), 1.0f, 1e-5);
  // A write from outside (as a checkpoint load does) moves the version counter too.
  dictionary->keys().copy_(torch::nn::functional::normalize(torch::randn({2'000, 32}),
                                                            torch::nn::functional::NormalizeFuncOptions().dim(1)));
  EXPECT_FALSE(dictionary->index().current_for(dictionary->keys(), left_out_of(*dictionary)));
  dictionary->lookup(text);
  EXPECT_EQ(dictionary->index().builds(), 3);
}

TEST(DictionaryIndex, SmallMemoriesAndTrainingReadsUseExactSearch) {
  torch::NoGradGuard no_grad;
  const auto text = torch::randn({20, 384}, at::detail::createCPUGenerator(10));
  DictionaryNetwork small = memory_of(DictionaryIndex::kMinIndexedSlots - 1, 32, 8);
  small->index() = DictionaryIndex(DictionaryIndexMode::Auto,
                                   DictionaryIndexSettings{16, 200, 128, /*assumed_build_seconds_per_slot=*/0.0});
  for (int i = 0; i < 3; ++i) {
    const DictionaryLookup read = small->lookup(text);
    EXPECT_TRUE(torch::equal(read.neighbours, small->exact_nearest(read.query, 8).first));
  }
  EXPECT_EQ(small->index().builds(), 0) << "a small memory is read exactly";

  DictionaryNetwork large = memory_of(DictionaryIndex::kMinIndexedSlots, 32, 8);
  large->index() = DictionaryIndex(DictionaryIndexMode::Indexed);
  large->train();
  const DictionaryLookup training = large->lookup(text);
  EXPECT_EQ(large->index().builds(), 0) << "a training read is exact: the memory changes every batch";
  EXPECT_TRUE(torch::equal(training.neighbours, large->exact_nearest(training.query, 8).first));
}

TEST(DictionaryIndex, AutoModeBuildsOnceTheExactReadsHaveCostABuild) {
  torch::NoGradGuard no_grad;
  const auto text = torch::randn({4, 384}, at::detail::createCPUGenerator(11));
  DictionaryNetwork expensive = memory_of(DictionaryIndex::kMinIndexedSlots, 32, 8);
  // A build assumed to cost an hour is never worth it for a few reads.
  expensive->index() = DictionaryIndex(DictionaryIndexMode::Auto, DictionaryIndexSettings{16, 200, 128, 3600.0 / 32'768});
  for (int i = 0; i < 3; ++i) expensive->lookup(text);
  EXPECT_EQ(expensive->index().builds(), 0);
  // A build assumed free pays after the first exact read.
  DictionaryNetwork cheap = memory_of(DictionaryIndex::kMinIndexedSlots, 8, 8);
  // (A coarse graph: this test is about when the build happens, and 32,768 slots must be fast.)
  cheap->index() = DictionaryIndex(DictionaryIndexMode::Auto, DictionaryIndexSettings{8, 16, 16, 0.0});
  cheap->lookup(text);
  EXPECT_EQ(cheap->index().builds(), 0) << "the first read after a change is exact";
  cheap->lookup(text);
  EXPECT_EQ(cheap->index().builds(), 1);
  EXPECT_TRUE(cheap->index().current_for(cheap->keys(), left_out_of(*cheap)));
}

TEST(DictionaryIndex, ModeComesFromTheEnvironment) {
  ::setenv("GESTUREGEN_DICTIONARY_INDEX", "exact", 1);
  EXPECT_EQ(dictionary_index_mode_from_environment(), DictionaryIndexMode::Exact);
  ::setenv("GESTUREGEN_DICTIONARY_INDEX", "indexed", 1);
  EXPECT_EQ(dictionary_index_mode_from_environment(), DictionaryIndexMode::Indexed);
  ::setenv("GESTUREGEN_DICTIONARY_INDEX", "fast", 1);
  EXPECT_THROW(dictionary_index_mode_from_environment(), InputError);
  ::unsetenv("GESTUREGEN_DICTIONARY_INDEX");
  EXPECT_EQ(dictionary_index_mode_from_environment(), DictionaryIndexMode::Auto);
}
