#include "core/evaluate/corpus_evaluation.h"

#include <chrono>
#include <numeric>

#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_file.h"
#include "core/data/clip.h"
#include "core/model/compute_device.h"
#include "core/data/dataset_sources.h"
#include "core/generate/gesture_memory_generation.h"
#include "core/generate/long_form_generation.h"
#include "core/model_files/checkpoint.h"

namespace gesturegen {

nlohmann::json to_json(const CorpusEvaluationReport& report) {
  nlohmann::json out = {{"mode", "long-form"},
                        {"clips", report.clips},
                        {"frames", report.frames},
                        {"seconds", report.seconds},
                        {"generated", to_json(report.generated)},
                        {"ground_truth", to_json(report.ground_truth)},
                        {"jitter_ratio", report.jitter_ratio ? nlohmann::json(*report.jitter_ratio) : nlohmann::json(nullptr)},
                        {"memory", memory_readout_name(report.memory)}};
  if (report.semantic) out["semantic"] = to_json(*report.semantic);
  out["motion"] = to_json(report.motion);
  return out;
}

namespace {

// What one clip's units are given instead of their own dictionary reads (memory_readout.h).
struct UnitReadout {
  torch::Tensor values, words;  // units × value_dims, units × 34 int64
  nlohmann::json provenance;    // the clip's provenance.memory_readout
};

// The readouts of every clip, from a first pass that reads the dictionary for each clip's units
// exactly as generation does. Shuffled: one cross-clip permutation over all units of all clips.
std::vector<UnitReadout> memory_readouts(GestureNetwork& network, const TextFeaturiser& featuriser,
                                         const DatasetSource& source, const std::vector<SourceClipRef>& clips,
                                         MemoryReadout memory) {
  if (memory == MemoryReadout::Shuffled && clips.size() < 2)
    throw InputError("arguments", "--memory",
                     "is shuffled but only one clip is evaluated: a unit needs another clip to take its read from");
  std::vector<torch::Tensor> values, words;
  std::vector<int32_t> unit_clip;
  std::vector<int64_t> unit_index, first_unit;
  for (size_t c = 0; c < clips.size(); ++c) {
    const LoadedClip clip = load_source_clip(source, clips[c]);
    GenerationInput input;
    input.samples = clip.audio.samples;
    input.words = clip.transcript;
    const DictionaryLookup read = read_unit_memory(network, input, featuriser);
    first_unit.push_back(int64_t(unit_clip.size()));
    for (int64_t u = 0; u < read.value.size(0); ++u) {
      unit_clip.push_back(int32_t(c));
      unit_index.push_back(u);
    }
    values.push_back(read.value.cpu());
    words.push_back(read.words.cpu());
  }
  first_unit.push_back(int64_t(unit_clip.size()));
  const torch::Tensor all_values = torch::cat(values), all_words = torch::cat(words);
  std::vector<int64_t> order(unit_clip.size());
  std::iota(order.begin(), order.end(), 0);
  if (memory == MemoryReadout::Shuffled) order = cross_clip_permutation(unit_clip);

  std::vector<UnitReadout> readouts(clips.size());
  for (size_t c = 0; c < clips.size(); ++c) {
    UnitReadout& r = readouts[c];
    r.provenance = {{"mode", memory_readout_name(memory)}};
    const int64_t first = first_unit[c], count = first_unit[c + 1] - first;
    if (memory == MemoryReadout::Zeroed) {
      // A zero value whose words (pads) match nothing.
      r.values = torch::zeros({count, all_values.size(1)});
      r.words = torch::zeros({count, all_words.size(1)}, torch::kInt64);
      continue;
    }
    const std::vector<int64_t> taken(order.begin() + first, order.begin() + first + count);
    const torch::Tensor rows = torch::tensor(taken, torch::kInt64);
    r.values = all_values.index_select(0, rows);
    r.words = all_words.index_select(0, rows);
    nlohmann::json units = nlohmann::json::array();
    for (int64_t u = 0; u < count; ++u) {
      const int64_t from = taken[size_t(u)];
      units.push_back({{"unit", u},
                       {"from_clip", clips[size_t(unit_clip[size_t(from)])].name},
                       {"from_unit", unit_index[size_t(from)]}});
    }
    r.provenance["units"] = std::move(units);
  }
  return readouts;
}

// A gesture-memory model's readouts: per clip, the entry each spoken word follows. Normal: its own
// retrieval (nothing to override); shuffled: the entry retrieved for a spoken word of ANOTHER clip
// (one cross-clip permutation over every spoken word of the clips evaluated), placed at this
// word's onset; zeroed: none, so the decoder gets no track at all.
std::vector<std::optional<std::vector<std::vector<int64_t>>>> gesture_memory_readouts(GestureNetwork& network,
                                                                         const TextFeaturiser& featuriser,
                                                                         const DatasetSource& source,
                                                                         const std::vector<SourceClipRef>& clips,
                                                                         MemoryReadout memory) {
  std::vector<std::optional<std::vector<std::vector<int64_t>>>> readouts(clips.size());
  if (memory == MemoryReadout::Normal) return readouts;
  if (memory == MemoryReadout::Shuffled && clips.size() < 2)
    throw InputError("arguments", "--memory",
                     "is shuffled but only one clip is evaluated: a word needs another clip to take its entry from");
  std::vector<std::vector<int64_t>> entries;
  std::vector<int32_t> word_clip;
  for (size_t c = 0; c < clips.size(); ++c) {
    const LoadedClip clip = load_source_clip(source, clips[c]);
    GenerationInput input;
    input.samples = clip.audio.samples;
    input.words = clip.transcript;
    for (const SpokenGesture& g : retrieve_spoken_gestures(network, input, featuriser)) {
      auto& list = entries.emplace_back();
      if (memory != MemoryReadout::Zeroed)
        for (const RetrievedEntry& e : g.entries) list.push_back(e.entry);
      word_clip.push_back(int32_t(c));
    }
    readouts[c].emplace();
  }
  const std::vector<int64_t> order = memory == MemoryReadout::Shuffled ? cross_clip_permutation(word_clip) : std::vector<int64_t>();
  for (size_t w = 0; w < entries.size(); ++w)
    readouts[size_t(word_clip[w])]->push_back(order.empty() ? entries[w] : entries[size_t(order[w])]);
  return readouts;
}

}  // namespace

CorpusEvaluationReport evaluate_corpus(const std::filesystem::path& model, const std::filesystem::path& corpus,
                                       const CorpusEvaluationOptions& options) {
  if (!std::filesystem::exists(model))
    throw InputError(model.string(), "", "model file does not exist (pass --model or train one with gesturegen train)");
  const torch::Device device = compute_device(options.device);
  const auto start = std::chrono::steady_clock::now();
  const DatasetSource source = find_dataset_source(corpus, "auto");
  LoadedCheckpoint loaded = load_checkpoint(model, device);
  const TextFeaturiser& featuriser = text_featuriser_for(loaded.network);
  const bool gesture_memory = bool(loaded.network->gesture_memory());
  check_memory_readout(options.memory, bool(loaded.network->dictionary()) || gesture_memory, loaded.network->config().name);
  std::vector<SourceClipRef> selected = source.clips;
  if (options.max_clips > 0 && int(selected.size()) > options.max_clips) selected.resize(size_t(options.max_clips));
  const std::vector<UnitReadout> readouts =
      options.memory == MemoryReadout::Normal || gesture_memory
          ? std::vector<UnitReadout>()
          : memory_readouts(loaded.network, featuriser, source, selected, options.memory);
  const auto gesture_readouts =
      gesture_memory ? gesture_memory_readouts(loaded.network, featuriser, source, selected, options.memory)
                     : std::vector<std::optional<std::vector<std::vector<int64_t>>>>(selected.size());
  if (!options.save_clips.empty()) std::filesystem::create_directories(options.save_clips);

  struct Scored {
    std::string name;  // the corpus clip's, so the motion report names the clip a reader can open
    PoseSequence generated, truth;
    std::vector<HoldWindow> windows;
  };
  std::vector<Scored> clips;
  for (size_t c = 0; c < selected.size(); ++c) {
    const SourceClipRef& ref = selected[c];
    const LoadedClip clip = load_source_clip(source, ref);
    GenerationInput input;
    input.samples = clip.audio.samples;
    input.words = clip.transcript;
    if (!readouts.empty()) {
      input.value_override = readouts[c].values;
      input.value_words_override = readouts[c].words;
    }
    input.gesture_entries = gesture_readouts[c];
    Scored scored;
    scored.name = ref.name;
    scored.generated = generate_gestures(loaded.network, input, featuriser);
    const Eigen::Index frames = std::min(scored.generated.rows(), clip.dir_vecs.rows());
    scored.generated.conservativeResize(frames, Eigen::NoChange);
    scored.truth = clip.dir_vecs.topRows(frames);
    const auto motion = source.folder / (ref.name + ".clip.json");
    if (std::filesystem::exists(motion)) {
      const nlohmann::json document = read_json_file(motion);
      scored.windows = hold_windows(JsonFields(document, motion.string(), "").object("provenance"), int(frames), 15.0,
                                    motion.string());
    }
    if (!options.save_clips.empty()) {
      Clip out;
      out.dir_vecs = scored.generated;
      out.transcript = clip.transcript;
      out.audio = AudioReference{std::filesystem::absolute(source.folder / (ref.name + ".wav")).string(), 0.0};
      out.provenance = {{"model", model.string()}, {"config", loaded.network->config().name}, {"source_clip", ref.name}};
      if (!readouts.empty()) out.provenance["memory_readout"] = readouts[c].provenance;
      write_clip(options.save_clips / (ref.name + ".generated.clip.json"), out);
    }
    clips.push_back(std::move(scored));
  }

  std::vector<const PoseSequence*> truths;
  for (const auto& c : clips) truths.push_back(&c.truth);
  SemanticErrorAccumulator semantic(mean_pose_of(truths));
  DiversityAccumulator generated(options.thresholds_deg), truth(options.thresholds_deg);
  double generated_jitter = 0, truth_jitter = 0;
  MotionSamples generated_motion, truth_motion;
  CorpusEvaluationReport report;
  for (const auto& c : clips) {
    generated_motion.add({c.generated, CoordinateFrame::Dataset, kMotionFps}, "generated " + c.name);
    truth_motion.add({c.truth, CoordinateFrame::Dataset, kMotionFps}, "ground truth of " + c.name);
    generated.add(c.generated, c.truth);
    truth.add(c.truth, c.truth);
    generated_jitter += absolute_diversity(c.generated, kJitterThresholdDeg);
    truth_jitter += absolute_diversity(c.truth, kJitterThresholdDeg);
    semantic.add(c.generated, c.truth, c.windows);
    report.frames += c.truth.rows();
  }
  report.clips = int(clips.size());
  report.memory = options.memory;
  report.generated = generated.report();
  report.ground_truth = truth.report();
  if (truth_jitter > 0) report.jitter_ratio = generated_jitter / truth_jitter;
  if (!semantic.empty()) report.semantic = semantic.report();
  report.motion = compare_motion(generated_motion, truth_motion);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace gesturegen
