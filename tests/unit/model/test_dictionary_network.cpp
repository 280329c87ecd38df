// The dictionary network's rules (DESIGN §5, paper §3.3), each pinned on a memory whose keys,
// values and ages the test sets by hand, with answers computed here independently.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <random>
#include <set>

#include "core/model/dictionary_network.h"

using namespace gesturegen;

namespace {

constexpr int64_t kText = 384, kKey = 4, kValue = 3;

// A dictionary whose query encoder is the identity on the first 4 text dims, so the query of
// text (a, b, c, d, 0, …) is normalise(a, b, c, d).
DictionaryNetwork make_dictionary(int64_t slots, int64_t k, double delta, uint64_t seed = 1) {
  DictionaryConfig config;
  config.memory_size = slots;
  config.key_dims = kKey;
  config.top_k = k;
  config.delta = delta;
  config.seed = seed;
  DictionaryNetwork dictionary(config, kText, kValue);
  torch::NoGradGuard no_grad;
  auto& w = dictionary->query_encoder()->weight;
  w.zero_();
  for (int64_t i = 0; i < kKey; ++i) w[i][i] = 1.0;
  dictionary->query_encoder()->bias.zero_();
  return dictionary;
}

torch::Tensor unit(std::vector<float> v) {
  auto t = torch::tensor(v);
  return t / t.norm();
}

torch::Tensor text_for(const std::vector<float>& direction) {
  auto x = torch::zeros({1, kText});
  for (size_t i = 0; i < direction.size(); ++i) x[0][i] = direction[i];
  return x;
}

// Marks slot s as written by segment 1000 + s of clip 100 + s (a clip of its own each).
void mark_written(DictionaryNetwork& d, int64_t slots) {
  torch::NoGradGuard no_grad;
  for (int64_t s = 0; s < slots; ++s) {
    d->slot_segment()[s] = 1000 + s;
    d->slot_clip()[s] = 100 + s;
  }
}

// Slots whose keys are the axes e0..e3, written, with values pointing in different directions.
void set_axes_memory(DictionaryNetwork& d, int64_t slots) {
  torch::NoGradGuard no_grad;
  d->keys().zero_();
  for (int64_t s = 0; s < slots; ++s) d->keys()[s][s % kKey] = 1.0;
  for (int64_t s = 0; s < slots; ++s) {
    d->values()[s] = torch::tensor({float(3 * s), float(-2 * s), float(s % 2)});
  }
  mark_written(d, slots);
}

PairWriters writers(std::vector<int64_t> segments, std::vector<int64_t> clips) {
  return {torch::tensor(segments, torch::kInt64), torch::tensor(clips, torch::kInt64)};
}
PairWriters writer(int64_t segment, int64_t clip = 0) { return writers({segment}, {clip}); }

double kl_by_hand(const std::vector<double>& a, const std::vector<double>& b) {
  auto softmax = [](std::vector<double> v) {
    double sum = 0;
    for (double& x : v) sum += (x = std::exp(x));
    for (double& x : v) x /= sum;
    return v;
  };
  const auto p = softmax(a), q = softmax(b);
  double kl = 0;
  for (size_t i = 0; i < p.size(); ++i) kl += p[i] * std::log(p[i] / q[i]);
  return kl;
}

}  // namespace

TEST(DictionaryNetwork, SoftmaxKlMatchesTheDefinition) {
  const std::vector<double> a = {0.5, -1.0, 2.0}, b = {1.0, 0.0, -0.5};
  const double expected = kl_by_hand(a, b);
  const double got = DictionaryNetworkImpl::softmax_kl(torch::tensor({0.5f, -1.0f, 2.0f}),
                                                       torch::tensor({1.0f, 0.0f, -0.5f})).item<double>();
  EXPECT_NEAR(got, expected, 1e-6);
  EXPECT_NEAR(DictionaryNetworkImpl::softmax_kl(torch::tensor({0.5f, -1.0f, 2.0f}),
                                                torch::tensor({0.5f, -1.0f, 2.0f})).item<double>(), 0.0, 1e-7);
}

TEST(DictionaryNetwork, LookupReturnsNearestSlotsByCosineAndTheFirstValue) {
  auto d = make_dictionary(4, 3, 0.8);
  set_axes_memory(d, 4);
  // q ∝ (0.2, 1, 0.5, 0): nearest e1, then e2, then e0.
  auto lookup = d->lookup(text_for({0.2f, 1.0f, 0.5f, 0.0f}));
  EXPECT_EQ(lookup.neighbours[0][0].item<int64_t>(), 1);
  EXPECT_EQ(lookup.neighbours[0][1].item<int64_t>(), 2);
  EXPECT_EQ(lookup.neighbours[0][2].item<int64_t>(), 0);
  EXPECT_TRUE(torch::allclose(lookup.query[0], unit({0.2f, 1.0f, 0.5f, 0.0f})));
  EXPECT_TRUE(torch::equal(lookup.value[0], d->values()[1]));
  EXPECT_NEAR(lookup.similarities[0][0].item<float>(), unit({0.2f, 1.0f, 0.5f, 0.0f})[1].item<float>(), 1e-6);
}

TEST(DictionaryNetwork, ChunkedLookupEqualsOneMatmul) {
  DictionaryConfig big;
  big.memory_size = 1000;
  big.key_dims = 8;
  big.top_k = 7;
  DictionaryConfig chunked = big;
  chunked.lookup_chunk = 64;
  DictionaryNetwork a(big, kText, kValue), b(chunked, kText, kValue);
  auto queries = torch::nn::functional::normalize(torch::randn({5, 8}),
                                                  torch::nn::functional::NormalizeFuncOptions().dim(1));
  auto [ia, sa] = a->nearest(queries, 7);
  auto [ib, sb] = b->nearest(queries, 7);
  EXPECT_TRUE(torch::equal(ia, ib));
  EXPECT_TRUE(torch::allclose(sa, sb));
  // And it is the true top 7: no slot outside scores higher than the 7th.
  auto all = queries.matmul(a->keys().t());
  for (int64_t i = 0; i < 5; ++i)
    EXPECT_EQ((all[i] > sa[i][6]).sum().item<int64_t>(), 6);
}

TEST(DictionaryNetwork, EveryUpdateAgesAllSlotsByOneAndResetsTheChangedSlot) {
  auto d = make_dictionary(6, 2, 0.8);
  set_axes_memory(d, 6);
  d->ages().copy_(torch::tensor({4, 1, 7, 0, 2, 7}, torch::kInt64));
  auto before = d->ages().clone();
  // Positive: target equals the 1-NN's value (KL = 0).
  auto lookup = d->lookup(text_for({0, 1, 0.1f, 0}));
  const int64_t n1 = lookup.neighbours[0][0].item<int64_t>();
  auto updates = d->update(lookup.query, d->values()[n1].unsqueeze(0).clone(), writer(7));
  ASSERT_EQ(updates.size(), 1u);
  for (int64_t s = 0; s < 6; ++s) {
    if (s == updates[0].slot) EXPECT_EQ(d->ages()[s].item<int64_t>(), 0);
    else EXPECT_EQ(d->ages()[s].item<int64_t>(), before[s].item<int64_t>() + 1) << "slot " << s;
  }
}

TEST(DictionaryNetwork, PositiveNearestMergesItsKeyAndResetsItsAgeOnly) {
  auto d = make_dictionary(4, 3, 0.8);
  set_axes_memory(d, 4);
  d->ages().fill_(5);
  const auto keys_before = d->keys().clone(), values_before = d->values().clone();
  const std::vector<float> direction = {0.3f, 1.0f, 0.2f, 0.0f};
  auto lookup = d->lookup(text_for(direction));
  ASSERT_EQ(lookup.neighbours[0][0].item<int64_t>(), 1);
  // A target close to V_1 = (3, −2, 1) in direction: divergence well under 0.8.
  auto target = values_before[1].unsqueeze(0) * 2.0 + 0.05;
  ASSERT_LE(d->value_divergence(values_before[1], target[0]).item<double>(), 0.8);
  auto updates = d->update(lookup.query, target, writer(7));
  EXPECT_TRUE(updates[0].positive);
  EXPECT_FALSE(updates[0].own_slot);
  EXPECT_EQ(updates[0].slot, 1);
  auto expected_key = unit(direction) + keys_before[1];
  expected_key = expected_key / expected_key.norm();
  EXPECT_TRUE(torch::allclose(d->keys()[1], expected_key, 1e-5, 1e-6));
  EXPECT_NEAR(d->keys()[1].norm().item<float>(), 1.0f, 1e-5);
  EXPECT_EQ(d->ages()[1].item<int64_t>(), 0);
  // The value is kept; the other neighbours (slots 2 and 0) and the rest are untouched.
  EXPECT_TRUE(torch::equal(d->values(), values_before));
  for (int64_t s : {0, 2, 3}) {
    EXPECT_TRUE(torch::equal(d->keys()[s], keys_before[s])) << s;
    EXPECT_EQ(d->ages()[s].item<int64_t>(), 6) << s;
  }
}

TEST(DictionaryNetwork, NegativeNearestOverwritesOneOfTheOldestSlots) {
  std::set<int64_t> chosen;
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    auto d = make_dictionary(6, 3, 0.8, seed);
    set_axes_memory(d, 6);
    d->ages().copy_(torch::tensor({3, 9, 2, 9, 0, 1}, torch::kInt64));
    const auto keys_before = d->keys().clone(), values_before = d->values().clone();
    auto lookup = d->lookup(text_for({1.0f, 0.1f, 0, 0}));
    // V_{n1} = slot 0's (0, 0, 0) — no direction — vs a target: divergence ≫ 0.8.
    auto target = torch::tensor({{-20.0f, 20.0f, 0.0f}});
    ASSERT_GT(d->value_divergence(d->values()[lookup.neighbours[0][0].item<int64_t>()], target[0]).item<double>(), 0.8);
    auto updates = d->update(lookup.query, target, writer(7, 3));
    ASSERT_FALSE(updates[0].positive);
    const int64_t slot = updates[0].slot;
    ASSERT_TRUE(slot == 1 || slot == 3) << "overwrote slot " << slot << ", not one of the oldest (1, 3)";
    chosen.insert(slot);
    EXPECT_TRUE(torch::allclose(d->keys()[slot], lookup.query[0].detach()));
    EXPECT_TRUE(torch::equal(d->values()[slot], target[0]));
    EXPECT_EQ(d->ages()[slot].item<int64_t>(), 0);
    EXPECT_EQ(d->slot_segment()[slot].item<int64_t>(), 7) << "the slot records who wrote it";
    EXPECT_EQ(d->slot_clip()[slot].item<int64_t>(), 3);
    for (int64_t s = 0; s < 6; ++s) {
      if (s == slot) continue;
      EXPECT_TRUE(torch::equal(d->keys()[s], keys_before[s]));   // the 1-NN (slot 0) included
      EXPECT_TRUE(torch::equal(d->values()[s], values_before[s]));
    }
  }
  EXPECT_EQ(chosen.size(), 2u) << "the oldest slot is picked at random, so both should occur over 20 seeds";
}

TEST(DictionaryNetwork, SameSeedPicksTheSameRandomSlot) {
  auto run = [](uint64_t seed) {
    auto d = make_dictionary(16, 2, 0.0, seed);
    std::vector<int64_t> slots;
    for (int i = 0; i < 3; ++i) {
      auto lookup = d->lookup(text_for({1, float(i), 0, 0}));
      slots.push_back(d->update(lookup.query, torch::randn({1, kValue}), writer(i))[0].slot);
    }
    return slots;
  };
  EXPECT_EQ(run(5), run(5));
}

TEST(DictionaryNetwork, StaticMemoryStoresEverySample) {
  const int64_t slots = 8;
  auto d = make_dictionary(slots, 2, 0.0);
  std::vector<torch::Tensor> queries, targets;
  for (int64_t i = 0; i < slots; ++i) {
    auto lookup = d->lookup(text_for({float(i), 1.0f, float(i % 3), 0.5f}));
    // A target close to V_{n1} still has a divergence > 0 = δ: stored. (A rescaled copy would
    // not do: the test compares directions, its divergence would be 0 and the sample would merge.)
    auto target = d->values()[lookup.neighbours[0][0].item<int64_t>()].unsqueeze(0) +
                  torch::tensor({{0.05f * (i + 1), -0.05f, 0.0f}});
    auto updates = d->update(lookup.query, target, writer(i));
    EXPECT_FALSE(updates[0].positive);
    queries.push_back(lookup.query[0].detach());
    targets.push_back(target[0]);
  }
  // Every (q, Y) sits in its own slot, the latest with age 0, the first with age 7.
  std::set<int64_t> used;
  for (int64_t i = 0; i < slots; ++i) {
    int64_t found = -1;
    for (int64_t s = 0; s < slots; ++s)
      if (torch::equal(d->values()[s], targets[i]) && torch::allclose(d->keys()[s], queries[i])) found = s;
    ASSERT_GE(found, 0) << "sample " << i << " is not in the memory";
    used.insert(found);
    EXPECT_EQ(d->ages()[found].item<int64_t>(), slots - 1 - i);
  }
  EXPECT_EQ(used.size(), size_t(slots));
}

TEST(DictionaryNetwork, TripletLossUsesFirstPositiveAndFirstNegativeInNeighbourOrder) {
  auto d = make_dictionary(4, 4, 0.8);
  set_axes_memory(d, 4);
  // q ∝ (0.5, 1, 0.8, 0.3): neighbour order 1, 2, 0, 3.
  const std::vector<float> direction = {0.5f, 1.0f, 0.8f, 0.3f};
  auto lookup = d->lookup(text_for(direction));
  ASSERT_EQ(lookup.neighbours[0][0].item<int64_t>(), 1);
  ASSERT_EQ(lookup.neighbours[0][1].item<int64_t>(), 2);
  ASSERT_EQ(lookup.neighbours[0][2].item<int64_t>(), 0);
  ASSERT_EQ(lookup.neighbours[0][3].item<int64_t>(), 3);
  {
    torch::NoGradGuard no_grad;
    // Target Y = (1, 0, 0) → positives point (nearly) the same way, whatever their length.
    d->values()[1] = torch::tensor({-1.0f, 0.0f, 0.0f});   // negative (1st neighbour)
    d->values()[2] = torch::tensor({0.0f, 1.0f, 0.0f});    // negative (2nd)
    d->values()[0] = torch::tensor({3.0f, 0.1f, 0.0f});    // positive (3rd) ← first positive
    d->values()[3] = torch::tensor({1.0f, 0.0f, 0.0f});    // positive (4th)
  }
  auto target = torch::tensor({{1.0f, 0.0f, 0.0f}});
  const auto q = unit(direction);
  const double expected = std::max(0.0, double(q[1].item<float>() - q[0].item<float>()) + 0.3);  // q·e1 − q·e0 + α
  ASSERT_GT(expected, 0.0);
  EXPECT_NEAR(d->triplet_loss(lookup, target).item<double>(), expected, 1e-6);
}

TEST(DictionaryNetwork, TripletLossIsZeroOnceSeparatedByTheMarginOrWithoutBothKinds) {
  auto d = make_dictionary(4, 4, 0.8);
  set_axes_memory(d, 4);
  const std::vector<float> direction = {0.1f, 1.0f, 0.05f, 0.0f};  // order 1, 0, 2, 3
  auto lookup = d->lookup(text_for(direction));
  auto target = torch::tensor({{1.0f, 0.0f, 0.0f}});
  {
    torch::NoGradGuard no_grad;
    d->values()[1] = torch::tensor({2.0f, 0.0f, 0.0f});           // positive, nearest
    d->values()[0] = torch::tensor({-1.0f, 1.0f, 0.0f});          // negative
    d->values()[2] = torch::tensor({-1.0f, 1.0f, 0.0f});
    d->values()[3] = torch::tensor({-1.0f, 1.0f, 0.0f});
  }
  const auto q = unit(direction);
  ASSERT_GT(q[1].item<float>() - q[0].item<float>(), 0.3f);   // already separated by more than α
  EXPECT_EQ(d->triplet_loss(lookup, target).item<double>(), 0.0);
  {
    torch::NoGradGuard no_grad;
    d->values().fill_(0).select(1, 0).fill_(5.0f);   // all positive: no negative among the k → no term
  }
  EXPECT_EQ(d->triplet_loss(lookup, target).item<double>(), 0.0);
  {
    torch::NoGradGuard no_grad;
    d->values().fill_(0).select(1, 1).fill_(5.0f);   // all negative → no term
  }
  EXPECT_EQ(d->triplet_loss(lookup, target).item<double>(), 0.0);
  {
    torch::NoGradGuard no_grad;
    // A positive and a negative that were never written count as neither: no term.
    d->values()[1] = torch::tensor({2.0f, 0.0f, 0.0f});
    d->slot_clip().fill_(-1);
    d->slot_segment().fill_(-1);
  }
  EXPECT_EQ(d->triplet_loss(d->lookup(text_for(direction)), target).item<double>(), 0.0);
}

TEST(DictionaryNetwork, TripletLossTrainsOnlyTheQueryEncoder) {
  auto d = make_dictionary(4, 4, 0.8);
  set_axes_memory(d, 4);
  {
    torch::NoGradGuard no_grad;
    d->values()[1] = torch::tensor({-5.0f, 5.0f, 0.0f});   // nearest: negative
    d->values()[0] = torch::tensor({1.0f, 0.0f, 0.0f});    // positive
    d->values()[2] = torch::tensor({-5.0f, 5.0f, 0.0f});
    d->values()[3] = torch::tensor({-5.0f, 5.0f, 0.0f});
  }
  const auto keys_before = d->keys().clone(), values_before = d->values().clone();
  auto target = torch::tensor({{1.0f, 0.0f, 0.0f}}, torch::requires_grad());
  auto text = text_for({0.5f, 1.0f, 0.1f, 0.0f}).requires_grad_(true);
  auto lookup = d->lookup(text);
  auto loss = d->triplet_loss(lookup, target);
  ASSERT_GT(loss.item<double>(), 0.0);
  loss.backward();
  EXPECT_TRUE(d->query_encoder()->weight.grad().defined());
  EXPECT_GT(d->query_encoder()->weight.grad().abs().sum().item<double>(), 0.0);
  EXPECT_FALSE(target.grad().defined()) << "the target pose feature must get no gradient";
  for (const auto& buffer : d->buffers()) EXPECT_FALSE(buffer.requires_grad());
  // A few optimiser steps on the triplet loss move the query towards the positive key e0
  // and leave the memory as it was.
  torch::optim::SGD sgd(d->parameters(), 0.5);
  double last = loss.item<double>();
  for (int i = 0; i < 20; ++i) {
    sgd.zero_grad();
    auto l = d->triplet_loss(d->lookup(text.detach()), target.detach());
    l.backward();
    sgd.step();
    last = l.item<double>();
  }
  EXPECT_LT(last, loss.item<double>());
  EXPECT_TRUE(torch::equal(d->keys(), keys_before));
  EXPECT_TRUE(torch::equal(d->values(), values_before));
}

TEST(DictionaryNetwork, ReadBeforeUpdateNeverRetrievesTheOwnTarget) {
  // Static memory: the update stores (q, Y); a lookup before it must not return Y, the same
  // lookup after it does — so the generator, which reads first, never sees its own target.
  auto d = make_dictionary(8, 2, 0.0);
  auto text = text_for({0.3f, 0.7f, 0.1f, 0.9f});
  auto target = torch::tensor({{1.5f, -0.5f, 2.5f}});
  auto read = d->lookup(text);
  const auto value_read = read.value.clone();
  d->update(read.query, target, writer(0));
  EXPECT_FALSE(torch::equal(value_read[0], target[0]));
  EXPECT_TRUE(torch::equal(d->lookup(text).value[0], target[0]));
}

TEST(DictionaryNetwork, BatchUpdatesApplyInBatchOrder) {
  // Two identical samples in one batch with δ = 0: the first overwrites a slot, the second sees
  // that slot as its 1-NN — still negative at δ = 0 unless equal — and overwrites another one.
  auto d = make_dictionary(8, 2, 0.0);
  auto text = torch::cat({text_for({1, 0, 0, 0}), text_for({1, 0, 0, 0})});
  auto targets = torch::tensor({{1.0f, 2.0f, 3.0f}, {1.0f, 2.0f, 3.0f}});
  auto read = d->lookup(text);
  auto updates = d->update(read.query, targets, writers({0, 1}, {0, 0}));
  ASSERT_EQ(updates.size(), 2u);
  EXPECT_FALSE(updates[0].positive);
  EXPECT_TRUE(updates[1].positive) << "the second sample's 1-NN holds exactly its target (divergence 0 ≤ δ)";
  EXPECT_EQ(updates[1].slot, updates[0].slot);
}

// ---- the positive test: what δ means ------------------------------------------------------

// A unit vector at cosine c to `u` (u unit), in the plane of u and `w`.
torch::Tensor at_cosine(const torch::Tensor& u, torch::Tensor w, double c) {
  w = w - (w * u).sum() * u;
  w = w / w.norm();
  return c * u + std::sqrt(1 - c * c) * w;
}

TEST(DictionaryNetwork, PositiveTestComparesDirectionsNotScale) {
  DictionaryConfig config;
  config.memory_size = 4;
  config.key_dims = 4;
  DictionaryNetwork d(config, kText, 32);
  torch::manual_seed(3);
  const auto v = torch::randn({32});
  // The same direction at any length: divergence 0 — the old raw-softmax KL followed the scale.
  EXPECT_NEAR(d->value_divergence(v, 7.5 * v).item<double>(), 0.0, 1e-6);
  EXPECT_GT(DictionaryNetworkImpl::softmax_kl(v, 7.5 * v).item<double>(), 0.8);
}

TEST(DictionaryNetwork, DeltaPointEightSeparatesNearFromFarLatents) {
  // docs/model.md: with τ = 0.1 and 32-d latents, half the pairs at cosine 0.67 pass δ = 0.8;
  // at cosine 0.9 all but ~0.1 % pass, at cosine 0.3 ~1.5 % do (the divergence depends on more
  // than the cosine, so the bounds are shares, not every draw).
  DictionaryConfig config;
  config.memory_size = 4;
  config.key_dims = 4;
  DictionaryNetwork d(config, kText, 32);
  torch::manual_seed(11);
  int near_positive = 0, far_negative = 0, middle_positive = 0;
  const int pairs = 200;
  for (int i = 0; i < pairs; ++i) {
    auto u = torch::randn({32});
    u = u / u.norm();
    const auto w = torch::randn({32});
    const double scale = 0.5 + 3.0 * (i % 5);  // lengths must not matter
    near_positive += d->value_divergence(scale * at_cosine(u, w, 0.9), u).item<double>() <= 0.8;
    far_negative += d->value_divergence(scale * at_cosine(u, w, 0.3), u).item<double>() > 0.8;
    middle_positive += d->value_divergence(at_cosine(u, w, 0.65), u).item<double>() <= 0.8;
  }
  EXPECT_GE(near_positive, pairs - 2);
  EXPECT_GE(far_negative, pairs - 8);
  EXPECT_GT(middle_positive, pairs / 4);       // the threshold sits in the middle band
  EXPECT_LT(middle_positive, 3 * pairs / 4);
}

// ---- who wrote a slot: no segment reads its own clip --------------------------------------

TEST(DictionaryNetwork, TrainingReadNeverReturnsASlotOfItsOwnClip) {
  auto d = make_dictionary(4, 2, 0.8);
  set_axes_memory(d, 4);
  {
    torch::NoGradGuard no_grad;
    d->slot_clip()[1] = 9;   // the nearest slot of the query below, written by clip 9
  }
  auto text = text_for({0.2f, 1.0f, 0.5f, 0.0f});   // nearest e1, then e2
  auto evaluation = d->lookup(text);
  EXPECT_EQ(evaluation.neighbours[0][0].item<int64_t>(), 1) << "outside training nothing is excluded";
  EXPECT_FALSE(evaluation.own_clip.any().item<bool>());
  auto training = d->lookup(text, torch::tensor({int64_t(9)}));
  EXPECT_EQ(training.neighbours[0][0].item<int64_t>(), 2);
  EXPECT_TRUE(torch::equal(training.value[0], d->values()[2]));
  EXPECT_FALSE(training.own_clip.select(1, 0).item<bool>());
  // Another clip's read is not affected; the similarities stay true cosines.
  auto other = d->lookup(text, torch::tensor({int64_t(4)}));
  EXPECT_EQ(other.neighbours[0][0].item<int64_t>(), 1);
  EXPECT_NEAR(training.similarities[0][0].item<float>(), unit({0.2f, 1.0f, 0.5f, 0.0f})[2].item<float>(), 1e-6);
}

TEST(DictionaryNetwork, OwnClipAnswersOnlyWhenNothingElseIsLeftAndIsFlagged) {
  auto d = make_dictionary(3, 3, 0.8);
  set_axes_memory(d, 3);
  {
    torch::NoGradGuard no_grad;
    d->slot_clip().fill_(5);
  }
  auto read = d->lookup(text_for({0.0f, 1.0f, 0.0f, 0.0f}), torch::tensor({int64_t(5)}));
  EXPECT_TRUE(read.own_clip.all().item<bool>());
  RetrievalStats stats;
  stats.add_lookup(read);
  EXPECT_EQ(stats.answered_own_clip, 1);
}

TEST(DictionaryNetwork, NeverWrittenSlotsAnswerLastAndAreNeverMergedInto) {
  auto d = make_dictionary(6, 2, 0.8);
  set_axes_memory(d, 6);
  {
    torch::NoGradGuard no_grad;
    // Slot 3 (key e3) was never written: its random value must not answer while slot 1 can.
    d->slot_clip()[3] = -1;
    d->slot_segment()[3] = -1;
  }
  auto text = text_for({0.0f, 0.3f, 0.0f, 1.0f});   // cosine: e3 0.96, e1 0.29
  auto read = d->lookup(text);
  EXPECT_NE(read.neighbours[0][0].item<int64_t>(), 3);
  EXPECT_FALSE(read.unwritten.any().item<bool>()) << "five written slots are there to answer";
  // Even with a target in the direction of its (random) value, the never-written slot is not
  // merged into: the pair goes to a slot of its own (the never-written slot is the oldest, so it
  // is that one), and the slot now holds a real value. The written slots' values point elsewhere.
  {
    torch::NoGradGuard no_grad;
    d->values()[3] = torch::tensor({-1.0f, -1.0f, 5.0f});
    d->ages().fill_(0);
    d->ages()[3] = 50;
  }
  const auto random_value = d->values()[3].clone();
  auto updates = d->update(read.query, random_value.unsqueeze(0) * 3.0, writer(77, 8));
  ASSERT_EQ(updates.size(), 1u);
  EXPECT_FALSE(updates[0].positive);
  EXPECT_EQ(updates[0].slot, 3);
  EXPECT_EQ(d->slot_segment()[3].item<int64_t>(), 77);
  EXPECT_EQ(d->slot_clip()[3].item<int64_t>(), 8);
  EXPECT_EQ(d->written_slots(), 6);
}

TEST(DictionaryNetwork, ASegmentSeenAgainRefreshesItsOwnSlot) {
  auto d = make_dictionary(8, 2, 0.0);
  auto text = text_for({0.3f, 0.7f, 0.1f, 0.9f});
  auto target = torch::tensor({{1.5f, -0.5f, 2.5f}});
  auto first = d->update(d->lookup(text).query, target, writer(4, 1));
  ASSERT_FALSE(first[0].positive);
  // The query encoder moved: a slightly different query of the same segment.
  auto second = d->update(d->lookup(text_for({0.35f, 0.7f, 0.1f, 0.9f})).query, target, writer(4, 1));
  EXPECT_TRUE(second[0].positive);
  EXPECT_TRUE(second[0].own_slot);
  EXPECT_EQ(second[0].slot, first[0].slot);
  EXPECT_EQ(d->written_slots(), 1);
}

TEST(DictionaryNetwork, MemorySizedFromTheDataHoldsEveryTrainingPairOnce) {
  // Static memory, one slot per training segment, three epochs in shuffled batches: afterwards
  // every segment's value sits in exactly one slot and no slot is left unwritten.
  const int64_t n = 40;
  auto d = make_dictionary(n, 4, 0.0);
  torch::manual_seed(5);
  auto texts = torch::randn({n, kText});
  auto values = torch::randn({n, kValue});
  std::mt19937 rng(2);
  for (int epoch = 0; epoch < 3; ++epoch) {
    std::vector<int64_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::shuffle(order.begin(), order.end(), rng);
    for (int64_t start = 0; start < n; start += 8) {
      std::vector<int64_t> idx(order.begin() + start, order.begin() + start + 8), clips;
      for (int64_t i : idx) clips.push_back(i / 5);   // 5 segments per clip
      auto index = torch::tensor(idx, torch::kInt64);
      auto read = d->lookup(texts.index_select(0, index), torch::tensor(clips, torch::kInt64));
      if (epoch > 0) EXPECT_FALSE(read.own_clip.select(1, 0).any().item<bool>());
      d->update(read.query, values.index_select(0, index), writers(idx, clips));
    }
  }
  EXPECT_EQ(d->written_slots(), n);
  auto segments = std::get<0>(torch::sort(d->slot_segment()));
  EXPECT_TRUE(torch::equal(segments, torch::arange(n, torch::kInt64)));
  for (int64_t s = 0; s < n; ++s) {
    const int64_t segment = d->slot_segment()[s].item<int64_t>();
    EXPECT_TRUE(torch::equal(d->values()[s], values[segment])) << "slot " << s;
    EXPECT_EQ(d->slot_clip()[s].item<int64_t>(), segment / 5);
  }
}

TEST(DictionaryNetwork, WhoWroteEachSlotIsPartOfTheSavedBuffers) {
  auto d = make_dictionary(4, 2, 0.8);
  std::set<std::string> names;
  for (const auto& item : d->named_buffers()) names.insert(item.key());
  for (const char* name : {"keys", "values", "ages", "slot_segment", "slot_clip"}) EXPECT_TRUE(names.count(name)) << name;
  EXPECT_EQ(d->written_slots(), 0);
  EXPECT_TRUE(d->slot_clip().eq(-1).all().item<bool>());
}

TEST(DictionaryNetwork, ChunkedRankingEqualsOneMatmulWithExclusions) {
  DictionaryConfig big;
  big.memory_size = 500;
  big.key_dims = 8;
  big.top_k = 5;
  DictionaryConfig chunked = big;
  chunked.lookup_chunk = 64;
  DictionaryNetwork a(big, kText, kValue), b(chunked, kText, kValue);
  {
    torch::NoGradGuard no_grad;
    for (auto* d : {&a, &b}) {
      (*d)->slot_clip().copy_(torch::arange(500, torch::kInt64) % 7 - 1);   // −1: never written
      (*d)->slot_segment().copy_(torch::arange(500, torch::kInt64));
    }
  }
  auto queries = torch::nn::functional::normalize(torch::randn({6, 8}),
                                                  torch::nn::functional::NormalizeFuncOptions().dim(1));
  auto clips = torch::tensor(std::vector<int64_t>{0, 1, 2, 3, -1, 5});
  auto [ia, sa] = a->nearest(queries, 5, clips);
  auto [ib, sb] = b->nearest(queries, 5, clips);
  EXPECT_TRUE(torch::equal(ia, ib));
  EXPECT_TRUE(torch::allclose(sa, sb));
  // Never a slot of the reader's clip, never a never-written slot (plenty of others exist).
  auto slot_clips = a->slot_clip().index_select(0, ia.reshape({-1})).reshape(ia.sizes());
  EXPECT_FALSE(slot_clips.lt(0).any().item<bool>());
  for (int64_t i = 0; i < 6; ++i)
    if (clips[i].item<int64_t>() >= 0) EXPECT_FALSE(slot_clips[i].eq(clips[i]).any().item<bool>()) << i;
}
