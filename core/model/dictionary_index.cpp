#include "core/model/dictionary_index.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string_view>
#include <unordered_map>

// hnswlib defines non-inline functions in its headers: this must stay the one file including it.
#include <hnswlib/hnswlib.h>

#include "core/common/input_error.h"

namespace gesturegen {

DictionaryIndexMode dictionary_index_mode_from_environment() {
  const char* value = std::getenv("GESTUREGEN_DICTIONARY_INDEX");
  if (!value || !*value) return DictionaryIndexMode::Auto;
  const std::string mode = value;
  if (mode == "auto") return DictionaryIndexMode::Auto;
  if (mode == "exact") return DictionaryIndexMode::Exact;
  if (mode == "indexed") return DictionaryIndexMode::Indexed;
  throw InputError("GESTUREGEN_DICTIONARY_INDEX", "", "is '" + mode + "'; use auto, exact or indexed");
}

struct DictionaryIndex::Graph {
  Graph(int64_t dims, int64_t slots, const DictionaryIndexSettings& settings)
      : space(size_t(dims)),
        hnsw(&space, size_t(slots), size_t(settings.graph_degree), size_t(settings.build_candidates),
             /*random_seed=*/1) {}
  hnswlib::InnerProductSpace space;  // distance 1 − q·key: the closest is the most similar
  hnswlib::HierarchicalNSW<float> hnsw;
  // A key held by several slots is one point of the graph, labelled by its first slot; this lists
  // every slot of such a key, in slot order. Speech repeats itself, so a memory holds copies of
  // one key, and as separate points they only fill each other's link lists (measured on 199,384
  // speech-like keys at ef 128: recall@16 0.948 with one point per key, 0.935 with one per slot).
  std::unordered_map<int64_t, std::vector<int64_t>> copies;
};

DictionaryIndex::DictionaryIndex(DictionaryIndexMode mode, DictionaryIndexSettings settings)
    : mode_(mode), settings_(settings) {}

DictionaryIndex::~DictionaryIndex() = default;

DictionaryIndex::DictionaryIndex(const DictionaryIndex& other) : mode_(other.mode_), settings_(other.settings_) {}

DictionaryIndex& DictionaryIndex::operator=(const DictionaryIndex& other) {
  if (this != &other) {
    std::lock_guard<std::mutex> lock(mutex_);
    mode_ = other.mode_;
    settings_ = other.settings_;
    graph_.reset();
    built_for_ = exact_for_ = {};
    held_slots_ = 0;
    exact_seconds_ = 0;
  }
  return *this;
}

DictionaryIndex::KeysStamp DictionaryIndex::stamp_of(const torch::Tensor& keys, const LeftOutSlots& left_out) {
  KeysStamp stamp{keys.data_ptr(), keys.size(0), keys.size(1), int64_t(keys._version())};
  if (left_out.tags.defined()) {
    stamp.tags = left_out.tags.data_ptr();
    stamp.tags_version = int64_t(left_out.tags._version());
    stamp.tag = left_out.tag;
  }
  return stamp;
}

bool DictionaryIndex::current_for(const torch::Tensor& keys, const LeftOutSlots& left_out) const {
  return graph_ && built_for_ == stamp_of(keys, left_out);
}

int64_t DictionaryIndex::memory_bytes() const {
  if (!graph_) return 0;
  const auto& h = graph_->hnsw;
  int64_t bytes = int64_t(h.max_elements_ * h.size_data_per_element_);     // bottom layer: links, key, label
  for (size_t i = 0; i < h.cur_element_count; ++i)                          // upper layers' links
    bytes += int64_t(h.element_levels_[i]) * int64_t(h.size_links_per_element_);
  for (const auto& [slot, all] : graph_->copies) bytes += int64_t(sizeof(int64_t) * (all.size() + 1));
  return bytes;
}

void DictionaryIndex::build(const torch::Tensor& keys, const LeftOutSlots& left_out) {
  const auto start = std::chrono::steady_clock::now();
  const torch::Tensor rows = keys.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  const int64_t m = rows.size(0), d = rows.size(1);
  // The graph's slots: all, or those whose tag is not left_out.tag (labels stay slot indices).
  torch::Tensor held;
  if (left_out.tags.defined()) {
    if (left_out.tags.numel() != m) throw std::invalid_argument("DictionaryIndex::build: one tag per slot expected");
    held = left_out.tags.to(torch::kCPU, torch::kInt64).ne(left_out.tag).nonzero().reshape(-1).contiguous();
  } else {
    held = torch::arange(m, torch::kInt64);
  }
  const int64_t count = held.numel();
  const float* data = rows.data_ptr<float>();
  const int64_t* slots = held.data_ptr<int64_t>();
  // Equal keys (bit for bit) become one point, labelled by their first slot.
  std::unordered_map<std::string_view, int64_t> first_slot_of_key;
  std::vector<int64_t> points;
  std::unordered_map<int64_t, std::vector<int64_t>> copies;
  first_slot_of_key.reserve(size_t(count));
  for (int64_t i = 0; i < count; ++i) {
    const std::string_view key(reinterpret_cast<const char*>(data + slots[i] * d), sizeof(float) * size_t(d));
    const auto [it, first] = first_slot_of_key.emplace(key, slots[i]);
    if (first) {
      points.push_back(slots[i]);
    } else {
      auto& all = copies[it->second];
      if (all.empty()) all.push_back(it->second);
      all.push_back(slots[i]);
    }
  }
  auto graph = std::make_unique<Graph>(d, std::max<int64_t>(int64_t(points.size()), 1), settings_);
  graph->copies = std::move(copies);
  // One thread, in slot order: the graph depends on the keys alone, so answers are reproducible.
  for (const int64_t slot : points) graph->hnsw.addPoint(data + slot * d, hnswlib::labeltype(slot));
  graph->hnsw.setEf(size_t(settings_.search_candidates));
  graph_ = std::move(graph);
  built_for_ = stamp_of(keys, left_out);
  held_slots_ = count;
  last_build_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ++builds_;
}

std::pair<torch::Tensor, torch::Tensor> DictionaryIndex::search(const torch::Tensor& unit_queries, int64_t k) const {
  const torch::Tensor queries = unit_queries.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  const int64_t batch = queries.size(0), d = queries.size(1);
  const int64_t points = int64_t(graph_->hnsw.cur_element_count);
  k = std::min(k, held_slots_);
  torch::Tensor indices = torch::full({batch, k}, int64_t(-1), torch::kInt64);  // −1: no answer
  torch::Tensor similarities = torch::empty({batch, k}, torch::kFloat32);
  const float* q = queries.data_ptr<float>();
  int64_t* out_index = indices.data_ptr<int64_t>();
  float* out_similarity = similarities.data_ptr<float>();
  // Searches only read the graph, so queries run in parallel (libtorch's intra-op threads).
  at::parallel_for(0, batch, 1, [&](int64_t begin, int64_t end) {
    std::vector<std::pair<float, int64_t>> nearest_points;  // (cosine, first slot), most similar first
    for (int64_t b = begin; b < end; ++b) {
      // k points hold at least k slots: a point stands for every slot of its key.
      auto found = graph_->hnsw.searchKnn(q + b * d, size_t(std::min(k, points)));  // a max-heap: farthest on top
      nearest_points.clear();
      for (; !found.empty(); found.pop()) nearest_points.emplace_back(1.0f - found.top().first, int64_t(found.top().second));
      std::reverse(nearest_points.begin(), nearest_points.end());
      int64_t j = 0;
      for (const auto& [similarity, slot] : nearest_points) {
        const auto copies = graph_->copies.find(slot);
        const int64_t* first = copies == graph_->copies.end() ? &slot : copies->second.data();
        const int64_t n = copies == graph_->copies.end() ? 1 : int64_t(copies->second.size());
        for (int64_t c = 0; c < n && j < k; ++c, ++j) {
          out_index[b * k + j] = first[c];
          out_similarity[b * k + j] = similarity;
        }
        if (j == k) break;
      }
    }
  });
  return {indices.to(unit_queries.device()), similarities.to(unit_queries.device())};
}

void DictionaryIndex::set_search_candidates(int64_t candidates) {
  std::lock_guard<std::mutex> lock(mutex_);
  settings_.search_candidates = candidates;
  if (graph_) graph_->hnsw.setEf(size_t(candidates));
}

bool DictionaryIndex::build_pays(int64_t slots) const {
  if (mode_ == DictionaryIndexMode::Indexed) return true;
  if (mode_ == DictionaryIndexMode::Exact || slots < kMinIndexedSlots) return false;
  const double per_slot = builds_ > 0 && built_for_.rows > 0 ? last_build_seconds_ / double(built_for_.rows)
                                                             : settings_.assumed_build_seconds_per_slot;
  return exact_seconds_ > per_slot * double(slots);
}

std::pair<torch::Tensor, torch::Tensor> DictionaryIndex::nearest(const torch::Tensor& keys,
                                                                 const torch::Tensor& unit_queries, int64_t k,
                                                                 const ExactSearch& exact, const LeftOutSlots& left_out) {
  std::lock_guard<std::mutex> lock(mutex_);
  const KeysStamp now = stamp_of(keys, left_out);
  if (!(exact_for_ == now)) {  // the memory changed: the rent paid so far was for other keys
    exact_for_ = now;
    exact_seconds_ = 0;
  }
  if (mode_ != DictionaryIndexMode::Exact) {
    if (!current_for(keys, left_out) && build_pays(keys.size(0))) build(keys, left_out);
    if (current_for(keys, left_out) && held_slots_ >= k) {
      auto answer = search(unit_queries, k);
      // A graph walk that found fewer than k slots (never seen; possible in a disconnected
      // graph) is not an answer: exact search gives it.
      if (answer.first.size(1) == k && answer.first.min().item<int64_t>() >= 0) return answer;
    }
  }
  const auto start = std::chrono::steady_clock::now();
  auto answer = exact();
  exact_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return answer;
}

}  // namespace gesturegen
