#include "core/model/dictionary_network.h"

#include <sstream>

namespace gesturegen {

DictionaryNetworkImpl::DictionaryNetworkImpl(const DictionaryConfig& config, int64_t text_dims,
                                             int64_t value_dims)
    : config_(config), rng_(config.seed) {
  query_encoder_ = register_module("query_encoder", torch::nn::Linear(text_dims, config.key_dims));
  // Random initial memory (paper: keys and values random, ages 0), drawn from a generator
  // seeded by the config so two builds of one config start from the same memory.
  auto generator = at::detail::createCPUGenerator(config.seed);
  torch::Tensor keys = torch::randn({config.memory_size, config.key_dims}, generator);
  keys_ = register_buffer("keys", torch::nn::functional::normalize(
                                      keys, torch::nn::functional::NormalizeFuncOptions().dim(1)));
  values_ = register_buffer("values", torch::randn({config.memory_size, value_dims}, generator));
  ages_ = register_buffer("ages", torch::zeros({config.memory_size}, torch::kInt64));
}

std::pair<torch::Tensor, torch::Tensor> DictionaryNetworkImpl::nearest(const torch::Tensor& unit_queries,
                                                                       int64_t k) const {
  // Training reads stay exact: the memory changes after every batch (dictionary_index.h).
  if (is_training()) return exact_nearest(unit_queries, k);
  return index_.nearest(keys_, unit_queries, k, [&] { return exact_nearest(unit_queries, k); });
}

std::pair<torch::Tensor, torch::Tensor> DictionaryNetworkImpl::exact_nearest(const torch::Tensor& unit_queries,
                                                                             int64_t k) const {
  torch::NoGradGuard no_grad;
  const int64_t m = keys_.size(0);
  const int64_t chunk = std::max<int64_t>(config_.lookup_chunk, k);
  if (m <= chunk) {
    auto [sims, idx] = unit_queries.matmul(keys_.t()).topk(k, 1, true, true);
    return {idx, sims};
  }
  std::vector<torch::Tensor> block_sims, block_idx;
  for (int64_t start = 0; start < m; start += chunk) {
    const int64_t length = std::min(chunk, m - start);
    auto scores = unit_queries.matmul(keys_.narrow(0, start, length).t());
    auto [sims, idx] = scores.topk(std::min(k, length), 1, true, true);
    block_sims.push_back(sims);
    block_idx.push_back(idx + start);
  }
  auto all_sims = torch::cat(block_sims, 1);
  auto all_idx = torch::cat(block_idx, 1);
  auto [sims, order] = all_sims.topk(k, 1, true, true);
  return {all_idx.gather(1, order), sims};
}

DictionaryLookup DictionaryNetworkImpl::lookup(const torch::Tensor& text_feature) const {
  DictionaryLookup result;
  result.query = torch::nn::functional::normalize(
      torch::nn::functional::linear(text_feature, query_encoder_->weight, query_encoder_->bias),
      torch::nn::functional::NormalizeFuncOptions().dim(1));
  auto [idx, sims] = nearest(result.query.detach(), config_.top_k);
  result.neighbours = idx;
  result.similarities = sims;
  result.value = values_.index_select(0, idx.select(1, 0)).detach();
  return result;
}

torch::Tensor DictionaryNetworkImpl::softmax_kl(const torch::Tensor& a, const torch::Tensor& b) {
  auto log_p = torch::log_softmax(a, -1);
  auto log_q = torch::log_softmax(b, -1);
  return (log_p.exp() * (log_p - log_q)).sum(-1);
}

torch::Tensor DictionaryNetworkImpl::triplet_loss(const DictionaryLookup& lookup,
                                                  const torch::Tensor& target_value) const {
  const int64_t batch = lookup.query.size(0), k = lookup.neighbours.size(1);
  torch::Tensor positive_slot, negative_slot, has_both;
  {
    torch::NoGradGuard no_grad;
    auto neighbour_values = values_.index_select(0, lookup.neighbours.reshape({-1})).reshape({batch, k, -1});
    auto kl = softmax_kl(neighbour_values, target_value.detach().unsqueeze(1).expand_as(neighbour_values));
    auto positive = kl.le(config_.delta);                       // B × k
    // The first index of each kind in neighbour order: argmax over a 0/1 mask picks the first 1.
    auto first_positive = positive.to(torch::kInt32).argmax(1);
    auto first_negative = positive.logical_not().to(torch::kInt32).argmax(1);
    has_both = positive.any(1).logical_and(positive.logical_not().any(1));
    positive_slot = lookup.neighbours.gather(1, first_positive.unsqueeze(1)).squeeze(1);
    negative_slot = lookup.neighbours.gather(1, first_negative.unsqueeze(1)).squeeze(1);
  }
  auto key_positive = keys_.index_select(0, positive_slot).detach();
  auto key_negative = keys_.index_select(0, negative_slot).detach();
  auto margin = (lookup.query * key_negative).sum(1) - (lookup.query * key_positive).sum(1) +
                config_.triplet_margin;
  auto terms = torch::relu(margin) * has_both.to(margin.dtype());
  return terms.sum() / static_cast<double>(std::max<int64_t>(batch, 1));
}

std::vector<DictionaryUpdate> DictionaryNetworkImpl::update(const torch::Tensor& query,
                                                            const torch::Tensor& target_value) {
  torch::NoGradGuard no_grad;
  auto queries = query.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  auto targets = target_value.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  // The memory is edited on the CPU, slot by slot, then copied back (a no-op on CPU).
  auto keys = keys_.to(torch::kCPU).contiguous();
  auto values = values_.to(torch::kCPU).contiguous();
  auto ages = ages_.to(torch::kCPU).contiguous();
  const int64_t m = keys.size(0), d = keys.size(1), vd = values.size(1);
  float* key_data = keys.data_ptr<float>();
  float* value_data = values.data_ptr<float>();
  int64_t* age_data = ages.data_ptr<int64_t>();
  std::vector<DictionaryUpdate> updates;
  std::vector<int64_t> oldest;
  for (int64_t i = 0; i < queries.size(0); ++i) {
    const float* q = queries.data_ptr<float>() + i * d;
    const float* y = targets.data_ptr<float>() + i * vd;
    for (int64_t s = 0; s < m; ++s) age_data[s] += 1;
    // 1-NN against the memory as earlier samples of this batch left it.
    const int64_t best = keys.mv(queries[i]).argmax().item<int64_t>();
    auto v_n1 = torch::from_blob(value_data + best * vd, {vd}, torch::kFloat32);
    auto y_t = torch::from_blob(const_cast<float*>(y), {vd}, torch::kFloat32);
    const double kl = softmax_kl(v_n1, y_t).item<double>();
    if (kl <= config_.delta) {
      float* key = key_data + best * d;
      double norm = 0;
      for (int64_t j = 0; j < d; ++j) { key[j] += q[j]; norm += double(key[j]) * key[j]; }
      norm = std::sqrt(norm);
      // q = −key would leave no direction: keep q itself then.
      for (int64_t j = 0; j < d; ++j) key[j] = norm > 1e-12 ? float(key[j] / norm) : q[j];
      age_data[best] = 0;
      updates.push_back({best, true});
    } else {
      const int64_t max_age = *std::max_element(age_data, age_data + m);
      oldest.clear();
      for (int64_t s = 0; s < m; ++s)
        if (age_data[s] == max_age) oldest.push_back(s);
      const int64_t slot = oldest[std::uniform_int_distribution<size_t>(0, oldest.size() - 1)(rng_)];
      std::copy(q, q + d, key_data + slot * d);
      std::copy(y, y + vd, value_data + slot * vd);
      age_data[slot] = 0;
      updates.push_back({slot, false});
    }
  }
  keys_.copy_(keys);
  values_.copy_(values);
  ages_.copy_(ages);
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
