// bench lookup: the dictionary's k-NN read per query at 10 k, 199,384 (TED's training set) and
// 1 M slots, batch 1 and 64 (the query encoder included), by exact search and through the ANN
// index (dictionary_index.h), with the index's build time, memory, recall@k and first-neighbour
// agreement against exact search.
#include <torch/torch.h>

#include "core/bench/bench_harness.h"
#include "core/bench/benchmark_list.h"
#include "core/bench/speech_words.h"
#include "core/data/dataset.h"
#include "core/model/dictionary_network.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

namespace {

// Recall@k and first-neighbour agreement of the index against exact search. The first
// neighbour agrees when the index names the exact search's slot, or a slot whose key is as similar
// to the query within float rounding (kTieCosine): speech repeats itself, so a memory holds keys
// equal to the last bit or to a few ulps (the same words through other batches), and which of
// them exact search returns first depends on its block and summation order, no better a choice.
// first_slot_agreement counts the slot alone.
constexpr double kTieCosine = 1e-6;
struct IndexQuality {
  double recall_at_k = 0, first_neighbour_agreement = 0, first_slot_agreement = 0;
};
IndexQuality index_quality(DictionaryNetworkImpl& dictionary, const torch::Tensor& unit_queries, int64_t k) {
  const auto [exact, exact_cosines] = dictionary.exact_nearest(unit_queries, k);
  const auto indexed = dictionary.index().search(unit_queries, k).first;
  // A slot of the exact top k counts as found when it is anywhere in the index's top k.
  const auto found = exact.unsqueeze(2).eq(indexed.unsqueeze(1)).any(2);
  const auto same_slot = exact.select(1, 0).eq(indexed.select(1, 0));
  const auto index_first_cosine = (unit_queries * dictionary.keys().index_select(0, indexed.select(1, 0))).sum(1);
  const auto tie = (exact_cosines.select(1, 0) - index_first_cosine).le(kTieCosine);
  IndexQuality quality;
  quality.recall_at_k = found.to(torch::kFloat64).mean().item<double>();
  quality.first_slot_agreement = same_slot.to(torch::kFloat64).mean().item<double>();
  quality.first_neighbour_agreement = same_slot.logical_or(tie).to(torch::kFloat64).mean().item<double>();
  return quality;
}

}  // namespace

// lookup[slots]: the dictionary read (query encoder, k-NN, value gather) per query, exact and
// through the ANN index, at batch 1 and 64; the index's build time, memory and quality.
nlohmann::json bench_lookup(const BenchOptions& options) {
  nlohmann::json out;
  std::vector<int64_t> sizes = {10'000, 199'384, 1'000'000};
  if (options.skip_million_lookup) sizes.pop_back();
  if (options.quick) sizes = {10'000};
  const DictionaryConfig defaults;
  for (int64_t slots : sizes) {
    DictionaryConfig config = defaults;
    config.memory_size = slots;
    DictionaryNetwork dictionary(config, kTextFeatureDims, 32);
    dictionary->eval();
    torch::NoGradGuard no_grad;
    fill_with_speech_keys(*dictionary, 1);
    // Queries: the text of new speech's units (another stream, the generation stride).
    const int64_t query_count = options.quick ? 200 : 2000;
    const torch::Tensor text = speech_text_features(query_count, 30, 1'000'003);
    auto text_batch = [&](int64_t batch, int64_t call) { return text.narrow(0, (call * batch) % (query_count - batch + 1), batch); };
    nlohmann::json entry;
    DictionaryIndex& index = dictionary->index();
    index.set_mode(DictionaryIndexMode::Exact);
    for (int64_t batch : {int64_t(1), int64_t(64)}) {
      int64_t call = 0;
      const double s = seconds_per_call([&] { (void)dictionary->lookup(text_batch(batch, call++)); }, options.min_seconds);
      entry["exact_ms_per_query"][std::to_string(batch)] = s / double(batch) * 1e3;
    }
    entry["ms_per_query"] = entry["exact_ms_per_query"];  // the key of earlier reports: exact search
    index.set_mode(DictionaryIndexMode::Indexed);
    index.build(dictionary->keys());
    entry["index_build_s"] = index.last_build_seconds();
    entry["index_bytes"] = index.memory_bytes();
    for (int64_t batch : {int64_t(1), int64_t(64)}) {
      int64_t call = 0;
      const double s = seconds_per_call([&] { (void)dictionary->lookup(text_batch(batch, call++)); }, options.min_seconds);
      entry["indexed_ms_per_query"][std::to_string(batch)] = s / double(batch) * 1e3;
    }
    const auto queries = dictionary->lookup(text).query;
    const IndexQuality quality = index_quality(*dictionary, queries, config.top_k);
    entry["recall_at_k"] = quality.recall_at_k;
    entry["first_neighbour_agreement"] = quality.first_neighbour_agreement;
    entry["first_slot_agreement"] = quality.first_slot_agreement;
    entry["quality_queries"] = queries.size(0);
    entry["first_neighbour_tie_cosine"] = kTieCosine;
    // The search breadth trades speed for agreement with exact search: each ef on the same graph.
    const int64_t chosen_candidates = index.settings().search_candidates;
    for (int64_t candidates : {int64_t(64), int64_t(128), int64_t(256), int64_t(512), int64_t(1024)}) {
      index.set_search_candidates(candidates);
      int64_t call = 0;
      const double s = seconds_per_call([&] { (void)dictionary->lookup(text_batch(1, call++)); }, options.min_seconds);
      const IndexQuality at = index_quality(*dictionary, queries, config.top_k);
      entry["search_candidates_sweep"][std::to_string(candidates)] = {
          {"indexed_ms_per_query", s * 1e3}, {"recall_at_k", at.recall_at_k},
          {"first_neighbour_agreement", at.first_neighbour_agreement}, {"first_slot_agreement", at.first_slot_agreement}};
      say(options, "  ef " + std::to_string(candidates) + ": " + std::to_string(s * 1e3) + " ms per query at batch 1, recall " +
                       std::to_string(at.recall_at_k) + ", first neighbour " + std::to_string(at.first_neighbour_agreement));
    }
    index.set_search_candidates(chosen_candidates);
    say(options, "lookup " + std::to_string(slots) + " slots, ms per query at batch 1 / 64: exact " +
                     entry["exact_ms_per_query"]["1"].dump() + " / " + entry["exact_ms_per_query"]["64"].dump() +
                     ", indexed " + entry["indexed_ms_per_query"]["1"].dump() + " / " +
                     entry["indexed_ms_per_query"]["64"].dump() + "; recall@" + std::to_string(config.top_k) + " " +
                     std::to_string(quality.recall_at_k) + ", first neighbour " +
                     std::to_string(quality.first_neighbour_agreement) + ", build " +
                     std::to_string(index.last_build_seconds()) + " s");
    entry["slots"] = slots;
    entry["top_k"] = config.top_k;
    entry["key_dims"] = config.key_dims;
    const DictionaryIndexSettings& settings = index.settings();
    entry["memory"] = "speech-like text: query-encoder keys of 34-frame word windows (core/bench/speech_words.h)";
    entry["index"] = {{"library", "hnswlib"}, {"graph_degree", settings.graph_degree},
                      {"build_candidates", settings.build_candidates}, {"search_candidates", settings.search_candidates}};
    out[std::to_string(slots)] = entry;
  }
  nlohmann::json part = {{"lookup", out}};
  if (options.skip_million_lookup && !options.quick) part["lookup_skipped"] = {"1000000"};
  return part;
}

}  // namespace gesturegen
