#pragma once
// An approximate nearest-neighbour index over the dictionary's unit keys (hnswlib's HNSW graph
// with inner product, Debian's libhnswlib-dev), so a read of a TED-sized memory (199,384 slots)
// costs a fraction of a millisecond instead of a pass over every key. docs/model.md has the
// measured recall, first-neighbour agreement and speed beside exact search.
//
// The exact block scan (DictionaryNetworkImpl::exact_nearest) stays the reference. It answers
//   • every read of a memory smaller than kMinIndexedSlots (fast enough, nothing to build);
//   • every read while the memory is being written (training mode: the memory changes after
//     every batch, and a training read must be able to leave out the slots of its own clip);
//   • in auto mode, the reads after a change of the memory until their time adds up to what a
//     build is expected to take (ski rental: a one-clip `generate` never waits for a build, a
//     long evaluation builds early and pays at most about twice the better of the two choices).
// The index is rebuilt when the keys change: another tensor, another shape, or an in-place write
// (the tensor's version counter moves: update(), a checkpoint load). It is built on one thread,
// so the same keys give the same graph and the same answers, run after run.
//
// Same answers as exact search, exclusions included: slots that the exact ranking puts after
// every other one (LeftOutSlots: a dictionary's never-written slots, whose value is random) are
// not in the graph, so the index ranks the others by cosine as exact search does; while the graph
// holds fewer than k slots, exact search answers (it fills the rest with left-out slots). A read
// that leaves out slots per query (training's own-clip exclusion) never comes here: it is exact.
//
// Queries and keys are unit vectors (B × d and m × d, float, CPU); the answers are slot indices
// (int64) and cosines (float), B × k, most similar first — the shape exact search returns.
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <utility>

#include <torch/torch.h>

namespace gesturegen {

enum class DictionaryIndexMode {
  Auto,     // exact for small memories and until a build pays (see above), then the index
  Exact,    // never index (the reference; GESTUREGEN_DICTIONARY_INDEX=exact)
  Indexed,  // index every eval-mode read of any size at once (tests, quality comparisons)
};

// GESTUREGEN_DICTIONARY_INDEX = auto (default) | exact | indexed; InputError for another value.
DictionaryIndexMode dictionary_index_mode_from_environment();

struct DictionaryIndexSettings {
  int64_t graph_degree = 16;        // HNSW M: links per node (2M on the bottom layer)
  int64_t build_candidates = 200;   // ef_construction
  int64_t search_candidates = 256;  // ef at search time (at least k; docs/model.md: the sweep)
  // Auto mode's build cost before this index has timed a build of its own (measured here:
  // docs/model.md); after one, that build's seconds per slot.
  double assumed_build_seconds_per_slot = 200e-6;
};

// The slots whose tag equals `tag` (tags: m int64, undefined = none is left out).
struct LeftOutSlots {
  torch::Tensor tags;
  int64_t tag = 0;
};

class DictionaryIndex {
 public:
  static constexpr int64_t kMinIndexedSlots = 32'768;

  using ExactSearch = std::function<std::pair<torch::Tensor, torch::Tensor>()>;

  explicit DictionaryIndex(DictionaryIndexMode mode = dictionary_index_mode_from_environment(),
                           DictionaryIndexSettings settings = {});
  ~DictionaryIndex();
  // A copy starts unbuilt (it rebuilds on its own when it pays).
  DictionaryIndex(const DictionaryIndex& other);
  DictionaryIndex& operator=(const DictionaryIndex& other);

  // The k nearest keys of unit queries: from the index when it is current for `keys` (building
  // it first when the mode says so), else exact() — whose time counts toward the next build.
  // left_out's slots are never answered by the index (see above).
  std::pair<torch::Tensor, torch::Tensor> nearest(const torch::Tensor& keys, const torch::Tensor& unit_queries,
                                                  int64_t k, const ExactSearch& exact,
                                                  const LeftOutSlots& left_out = {});

  // Builds (or rebuilds) the index over `keys` now, whatever the mode and size, without left_out.
  void build(const torch::Tensor& keys, const LeftOutSlots& left_out = {});
  // True when the index was built over exactly these keys and left-out slots, unchanged since.
  bool current_for(const torch::Tensor& keys, const LeftOutSlots& left_out = {}) const;
  // The index's answer alone (current_for(keys) must hold).
  std::pair<torch::Tensor, torch::Tensor> search(const torch::Tensor& unit_queries, int64_t k) const;

  DictionaryIndexMode mode() const { return mode_; }
  void set_mode(DictionaryIndexMode mode) { mode_ = mode; }
  const DictionaryIndexSettings& settings() const { return settings_; }
  // ef at search time, for the built graph too (the graph itself does not depend on it).
  void set_search_candidates(int64_t candidates);
  double last_build_seconds() const { return last_build_seconds_; }
  int64_t memory_bytes() const;     // the graph and its copy of the keys; 0 when unbuilt
  int64_t builds() const { return builds_; }  // how many builds this index has done
  int64_t held_slots() const { return held_slots_; }  // slots in the graph (0 when unbuilt)

 private:
  struct Graph;
  struct KeysStamp {
    const void* data = nullptr;
    int64_t rows = 0, cols = 0;
    int64_t version = 0;
    const void* tags = nullptr;  // the left-out slots' tags and tag
    int64_t tags_version = 0, tag = 0;
    bool operator==(const KeysStamp& o) const {
      return data == o.data && rows == o.rows && cols == o.cols && version == o.version && tags == o.tags &&
             tags_version == o.tags_version && tag == o.tag;
    }
  };
  static KeysStamp stamp_of(const torch::Tensor& keys, const LeftOutSlots& left_out);
  bool build_pays(int64_t slots) const;

  DictionaryIndexMode mode_;
  DictionaryIndexSettings settings_;
  std::unique_ptr<Graph> graph_;
  KeysStamp built_for_;                // the keys the graph holds
  KeysStamp exact_for_;                // the keys exact_seconds_ was spent on
  double exact_seconds_ = 0;           // exact reads' time since the keys last changed
  double last_build_seconds_ = 0;
  int64_t builds_ = 0;
  int64_t held_slots_ = 0;
  std::mutex mutex_;
};

}  // namespace gesturegen
