#include "core/model/dictionary_network.h"

#include <sstream>
#include <unordered_map>

#include "core/data/dataset.h"

namespace gesturegen {

namespace {

namespace F = torch::nn::functional;

// The ranking of nearest(): a cosine lies in [−1, 1], so these offsets put every eligible
// written slot before every never-written one, and those before the reader's own clip's.
constexpr float kUnwrittenOffset = 4.0f;
constexpr float kOwnClipOffset = 8.0f;

torch::Tensor own_clip_mask(const torch::Tensor& slot_clips, const torch::Tensor& reader_clips) {
  // B × L: slot written by the reader's clip (a reader clip of −1 matches nothing; a slot of −1
  // was never written and belongs to no clip).
  return slot_clips.unsqueeze(0).eq(reader_clips.unsqueeze(1)) & reader_clips.ge(0).unsqueeze(1) &
         slot_clips.ge(0).unsqueeze(0);
}

}  // namespace

void RetrievalStats::add_lookup(const DictionaryLookup& lookup) {
  lookups += lookup.neighbours.size(0);
  answered_unwritten += lookup.unwritten.select(1, 0).sum().item<int64_t>();
  answered_own_clip += lookup.own_clip.select(1, 0).sum().item<int64_t>();
}

void RetrievalStats::add_updates(const std::vector<DictionaryUpdate>& list) {
  for (const auto& u : list) {
    ++updates;
    merges += u.positive;
    own_refreshes += u.own_slot;
    new_slots += !u.positive;
  }
}

DictionaryNetworkImpl::DictionaryNetworkImpl(const DictionaryConfig& config, int64_t text_dims,
                                             int64_t value_dims)
    : config_(config), rng_(config.seed) {
  query_encoder_ = register_module("query_encoder", torch::nn::Linear(text_dims, config.key_dims));
  // Random initial memory (paper: keys and values random, ages 0), drawn from a generator
  // seeded by the config so two builds of one config start from the same memory.
  auto generator = at::detail::createCPUGenerator(config.seed);
  torch::Tensor keys = torch::randn({config.memory_size, config.key_dims}, generator);
  keys_ = register_buffer("keys", F::normalize(keys, F::NormalizeFuncOptions().dim(1)));
  values_ = register_buffer("values", torch::randn({config.memory_size, value_dims}, generator));
  ages_ = register_buffer("ages", torch::zeros({config.memory_size}, torch::kInt64));
  slot_segment_ = register_buffer("slot_segment", torch::full({config.memory_size}, int64_t(-1), torch::kInt64));
  slot_clip_ = register_buffer("slot_clip", torch::full({config.memory_size}, kNeverWritten, torch::kInt64));
  slot_words_ = register_buffer("slot_words", torch::zeros({config.memory_size, kSegmentFrames}, torch::kInt64));
}

int64_t DictionaryNetworkImpl::written_slots() const { return slot_clip_.ne(kNeverWritten).sum().item<int64_t>(); }

std::pair<torch::Tensor, torch::Tensor> DictionaryNetworkImpl::nearest(const torch::Tensor& unit_queries, int64_t k,
                                                                       const torch::Tensor& reader_clips) const {
  // Training reads stay exact (the memory changes after every batch), and so do reads that leave
  // out their own clip's slots: the index cannot leave out slots per query (dictionary_index.h).
  if (is_training() || reader_clips.defined()) return exact_nearest(unit_queries, k, reader_clips);
  return index_.nearest(keys_, unit_queries, k, [&] { return exact_nearest(unit_queries, k); },
                        LeftOutSlots{slot_clip_, kNeverWritten});
}

std::pair<torch::Tensor, torch::Tensor> DictionaryNetworkImpl::exact_nearest(const torch::Tensor& unit_queries, int64_t k,
                                                                             const torch::Tensor& reader_clips) const {
  torch::NoGradGuard no_grad;
  const int64_t m = keys_.size(0);
  const int64_t chunk = std::max<int64_t>(config_.lookup_chunk, k);
  const bool by_clip = reader_clips.defined();
  // Per block: the cosines (exact matmul values, returned) and the ranking keys (cosine minus
  // the offsets), the block's top k by key.
  struct Block {
    torch::Tensor keys, cosines, slots;
  };
  auto best_of = [&](int64_t start, int64_t length) {
    auto cosines = unit_queries.matmul(keys_.narrow(0, start, length).t());
    const auto clips = slot_clip_.narrow(0, start, length);
    auto ranking = cosines - kUnwrittenOffset * clips.eq(kNeverWritten).to(cosines.dtype()).unsqueeze(0);
    if (by_clip) ranking = ranking - kOwnClipOffset * own_clip_mask(clips, reader_clips).to(cosines.dtype());
    auto [top, local] = ranking.topk(std::min(k, length), 1, true, true);
    return Block{top, cosines.gather(1, local), local + start};
  };
  if (m <= chunk) {
    Block b = best_of(0, m);
    return {b.slots, b.cosines};
  }
  std::vector<torch::Tensor> keys, cosines, slots;
  for (int64_t start = 0; start < m; start += chunk) {
    Block b = best_of(start, std::min(chunk, m - start));
    keys.push_back(b.keys), cosines.push_back(b.cosines), slots.push_back(b.slots);
  }
  auto order = std::get<1>(torch::cat(keys, 1).topk(k, 1, true, true));
  auto idx = torch::cat(slots, 1).gather(1, order);
  auto sims = torch::cat(cosines, 1).gather(1, order);
  return {idx, sims};
}

DictionaryLookup DictionaryNetworkImpl::lookup(const torch::Tensor& text_feature, const torch::Tensor& reader_clips) const {
  DictionaryLookup result;
  result.query = F::normalize(F::linear(text_feature, query_encoder_->weight, query_encoder_->bias),
                              F::NormalizeFuncOptions().dim(1));
  auto [idx, sims] = nearest(result.query.detach(), config_.top_k, reader_clips);
  result.neighbours = idx;
  result.similarities = sims;
  result.value = values_.index_select(0, idx.select(1, 0)).detach();
  result.words = slot_words_.index_select(0, idx.select(1, 0));
  const auto clips = slot_clip_.index_select(0, idx.reshape({-1})).reshape(idx.sizes());
  result.unwritten = clips.eq(kNeverWritten);
  result.own_clip = reader_clips.defined()
                        ? clips.eq(reader_clips.unsqueeze(1)) & reader_clips.ge(0).unsqueeze(1) & clips.ge(0)
                        : torch::zeros(idx.sizes(), torch::kBool);
  return result;
}

torch::Tensor DictionaryNetworkImpl::softmax_kl(const torch::Tensor& a, const torch::Tensor& b) {
  auto log_p = torch::log_softmax(a, -1);
  auto log_q = torch::log_softmax(b, -1);
  return (log_p.exp() * (log_p - log_q)).sum(-1);
}

torch::Tensor DictionaryNetworkImpl::value_divergence(const torch::Tensor& value, const torch::Tensor& target) const {
  const auto options = F::NormalizeFuncOptions().dim(-1);
  return softmax_kl(F::normalize(value, options) / config_.temperature, F::normalize(target, options) / config_.temperature);
}

torch::Tensor DictionaryNetworkImpl::triplet_loss(const DictionaryLookup& lookup, const torch::Tensor& target_value,
                                                  RetrievalStats* stats) const {
  const int64_t batch = lookup.query.size(0), k = lookup.neighbours.size(1);
  torch::Tensor positive_slot, negative_slot, has_both;
  {
    torch::NoGradGuard no_grad;
    auto neighbour_values = values_.index_select(0, lookup.neighbours.reshape({-1})).reshape({batch, k, -1});
    auto divergence = value_divergence(neighbour_values, target_value.detach().unsqueeze(1).expand_as(neighbour_values));
    // A never-written neighbour's value is random: it is neither a positive nor a negative.
    auto written = lookup.unwritten.logical_not();
    auto positive = divergence.le(config_.triplet_delta) & written;  // B × k
    auto negative = divergence.gt(config_.triplet_delta) & written;
    // The first index of each kind in neighbour order: argmax over a 0/1 mask picks the first 1.
    auto first_positive = positive.to(torch::kInt32).argmax(1);
    auto first_negative = negative.to(torch::kInt32).argmax(1);
    has_both = positive.any(1).logical_and(negative.any(1));
    positive_slot = lookup.neighbours.gather(1, first_positive.unsqueeze(1)).squeeze(1);
    negative_slot = lookup.neighbours.gather(1, first_negative.unsqueeze(1)).squeeze(1);
  }
  auto key_positive = keys_.index_select(0, positive_slot).detach();
  auto key_negative = keys_.index_select(0, negative_slot).detach();
  auto margin = (lookup.query * key_negative).sum(1) - (lookup.query * key_positive).sum(1) +
                config_.triplet_margin;
  auto terms = torch::relu(margin) * has_both.to(margin.dtype());
  if (stats) {
    stats->triplet_candidates += has_both.sum().item<int64_t>();
    stats->triplet_fired += terms.detach().gt(0).sum().item<int64_t>();
  }
  return terms.sum() / static_cast<double>(std::max<int64_t>(batch, 1));
}

std::vector<DictionaryUpdate> DictionaryNetworkImpl::update(const torch::Tensor& query, const torch::Tensor& target_value,
                                                            const PairWriters& writers) {
  torch::NoGradGuard no_grad;
  auto queries = query.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  auto targets = target_value.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  auto segments = writers.segment.to(torch::kCPU, torch::kInt64).contiguous();
  auto clips = writers.clip.to(torch::kCPU, torch::kInt64).contiguous();
  auto words = writers.words.defined() ? writers.words.to(torch::kCPU, torch::kInt64).contiguous()
                                       : torch::zeros({queries.size(0), kSegmentFrames}, torch::kInt64);
  // The memory is edited on the CPU, slot by slot, then copied back (a no-op on CPU).
  auto keys = keys_.to(torch::kCPU).contiguous();
  auto values = values_.to(torch::kCPU).contiguous();
  auto ages = ages_.to(torch::kCPU).contiguous();
  auto slot_segment = slot_segment_.to(torch::kCPU).contiguous();
  auto slot_clip = slot_clip_.to(torch::kCPU).contiguous();
  auto slot_words = slot_words_.to(torch::kCPU).contiguous();
  const int64_t m = keys.size(0), d = keys.size(1), vd = values.size(1);
  float* key_data = keys.data_ptr<float>();
  float* value_data = values.data_ptr<float>();
  int64_t* age_data = ages.data_ptr<int64_t>();
  int64_t* segment_data = slot_segment.data_ptr<int64_t>();
  int64_t* clip_data = slot_clip.data_ptr<int64_t>();
  std::unordered_map<int64_t, int64_t> slot_of_segment;  // segment → the slot holding its value
  for (int64_t s = 0; s < m; ++s)
    if (clip_data[s] >= 0) slot_of_segment[segment_data[s]] = s;
  const auto written = slot_clip.ne(kNeverWritten);

  auto merge = [&](int64_t slot, const float* q) {
    float* key = key_data + slot * d;
    double norm = 0;
    for (int64_t j = 0; j < d; ++j) { key[j] += q[j]; norm += double(key[j]) * key[j]; }
    norm = std::sqrt(norm);
    // q = −key would leave no direction: keep q itself then.
    for (int64_t j = 0; j < d; ++j) key[j] = norm > 1e-12 ? float(key[j] / norm) : q[j];
    age_data[slot] = 0;
  };

  std::vector<DictionaryUpdate> updates;
  std::vector<int64_t> oldest;
  for (int64_t i = 0; i < queries.size(0); ++i) {
    const float* q = queries.data_ptr<float>() + i * d;
    const float* y = targets.data_ptr<float>() + i * vd;
    const int64_t segment = segments.data_ptr<int64_t>()[i], clip = clips.data_ptr<int64_t>()[i];
    for (int64_t s = 0; s < m; ++s) age_data[s] += 1;
    // 1. The slot this segment wrote before: refresh its key (its value is this sample's own).
    if (auto own = slot_of_segment.find(segment); own != slot_of_segment.end()) {
      merge(own->second, q);
      updates.push_back({own->second, true, true});
      continue;
    }
    // 2. The nearest written slot, against the memory as earlier samples of this batch left it.
    int64_t best = -1;
    if (written.any().item<bool>()) {
      auto scores = keys.mv(queries[i]).masked_fill(written.logical_not(), -1e9f);
      best = scores.argmax().item<int64_t>();
    }
    if (best >= 0) {
      auto v_n1 = torch::from_blob(value_data + best * vd, {vd}, torch::kFloat32);
      auto y_t = torch::from_blob(const_cast<float*>(y), {vd}, torch::kFloat32);
      if (value_divergence(v_n1, y_t).item<double>() <= config_.delta) {
        merge(best, q);
        updates.push_back({best, true, false});
        continue;
      }
    }
    // 3. A new pair in one of the oldest slots (never-written slots are the oldest).
    const int64_t max_age = *std::max_element(age_data, age_data + m);
    oldest.clear();
    for (int64_t s = 0; s < m; ++s)
      if (age_data[s] == max_age) oldest.push_back(s);
    const int64_t slot = oldest[std::uniform_int_distribution<size_t>(0, oldest.size() - 1)(rng_)];
    if (clip_data[slot] >= 0) slot_of_segment.erase(segment_data[slot]);
    std::copy(q, q + d, key_data + slot * d);
    std::copy(y, y + vd, value_data + slot * vd);
    age_data[slot] = 0;
    segment_data[slot] = segment;
    clip_data[slot] = clip;
    slot_words[slot].copy_(words[i]);
    written[slot] = true;
    slot_of_segment[segment] = slot;
    updates.push_back({slot, false, false});
  }
  keys_.copy_(keys);
  values_.copy_(values);
  ages_.copy_(ages);
  slot_segment_.copy_(slot_segment);
  slot_clip_.copy_(slot_clip);
  slot_words_.copy_(slot_words);
  return updates;
}

std::string DictionaryNetworkImpl::rng_state() const {
  std::ostringstream out;
  out << rng_;
  return out.str();
}

void DictionaryNetworkImpl::set_rng_state(const std::string& state) {
  std::istringstream in(state);
  in >> rng_;
}

}  // namespace gesturegen
