// bench text_features: featurising a 2 s unit's words, hashed and MiniLM (when its weights are
// installed), one unit at a time and 64 at once, ms per unit, beside the UNet generator's ms per
// unit.
#include <torch/torch.h>

#include "core/bench/bench_harness.h"
#include "core/bench/benchmark_list.h"
#include "core/data/dataset.h"
#include "core/data/synthetic_sentences.h"
#include "core/model_inputs/text_featuriser_choice.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

namespace {

// The words of `count` 34-frame units as a 2 s stretch of speech has them: one generated
// sentence of the synthetic corpus (5–9 words) per unit, each word held for 4 frames, pads after.
std::vector<std::vector<std::string>> unit_words(int count) {
  SyntheticRandom random(17);
  std::vector<std::vector<std::string>> units;
  for (int u = 0; u < count; ++u) {
    std::vector<std::string> frames;
    for (const SyntheticWord& word : generate_sentence(random).words)
      for (int f = 0; f < 4 && int(frames.size()) < kSegmentFrames; ++f) frames.push_back(word.text);
    frames.resize(kSegmentFrames, "");
    units.push_back(frames);
  }
  return units;
}

}  // namespace

// Text featurisation per 2 s unit, hashed and MiniLM, one unit at a time and 64 at once (a
// long clip's units are featurised together), beside the UNet generator's own time per unit.
nlohmann::json bench_text_features(const BenchOptions& options) {
  nlohmann::json out;
  const auto batch = unit_words(64);
  const std::vector<std::vector<std::string>> one = {batch.front()};
  auto measure = [&](const TextFeaturiser& featuriser) {
    nlohmann::json entry;
    entry["ms_per_unit"]["1"] = seconds_per_call([&] { (void)featuriser.featurise_all(one); }, options.min_seconds) * 1e3;
    entry["ms_per_unit"]["64"] =
        seconds_per_call([&] { (void)featuriser.featurise_all(batch); }, options.min_seconds) * 1e3 / double(batch.size());
    say(options, std::string("text features ") + featuriser.name() + ": " + entry["ms_per_unit"]["1"].dump() +
                     " ms per unit (one at a time), " + entry["ms_per_unit"]["64"].dump() + " (64 units at once)");
    return entry;
  };
  out["hashed"] = measure(HashedTextFeaturiser());
  if (const auto weights = find_minilm_weights()) {
    torch::NoGradGuard no_grad;
    out["minilm"] = measure(*text_featuriser_for(TextFeatures::MiniLM, "bench"));
    out["minilm"]["weights"] = weights->string();
  } else {
    out["minilm"] = nullptr;
    say(options, "text features minilm: no MiniLM weights (scripts/setup.sh fetches them); not measured");
  }
  // The generator's own time per unit, measured here (not read from the generator section).
  for (int64_t batch : {int64_t(1), int64_t(64)})
    out["unet_generator_ms_per_unit"][std::to_string(batch)] = 1e3 / generator_speed("unet-dynamic", batch, options).segments_per_s;
  return {{"text_features", out}};
}

}  // namespace gesturegen
