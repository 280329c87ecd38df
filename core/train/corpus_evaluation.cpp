#include "core/train/corpus_evaluation.h"

#include <chrono>

#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_file.h"
#include "core/data/clip.h"
#include "core/model/compute_device.h"
#include "core/data/dataset_sources.h"
#include "core/generate/long_form_generation.h"
#include "core/train/checkpoint.h"

namespace gesturegen {

nlohmann::json to_json(const CorpusEvaluationReport& report) {
  nlohmann::json out = {{"mode", "long-form"},
                        {"clips", report.clips},
                        {"frames", report.frames},
                        {"seconds", report.seconds},
                        {"generated", to_json(report.generated)},
                        {"ground_truth", to_json(report.ground_truth)},
                        {"jitter_ratio", report.jitter_ratio ? nlohmann::json(*report.jitter_ratio) : nlohmann::json(nullptr)}};
  if (report.semantic) out["semantic"] = to_json(*report.semantic);
  out["motion"] = to_json(report.motion);
  return out;
}

CorpusEvaluationReport evaluate_corpus(const std::filesystem::path& model, const std::filesystem::path& corpus,
                                       const CorpusEvaluationOptions& options) {
  if (!std::filesystem::exists(model))
    throw InputError(model.string(), "", "model file does not exist (pass --model or train one with gesturegen train)");
  const torch::Device device = compute_device(options.device);
  const auto start = std::chrono::steady_clock::now();
  const DatasetSource source = find_dataset_source(corpus, "auto");
  LoadedCheckpoint loaded = load_checkpoint(model, device);
  const TextFeaturiser& featuriser = text_featuriser_for(loaded.network);
  if (!options.save_clips.empty()) std::filesystem::create_directories(options.save_clips);

  struct Scored {
    PoseSequence generated, truth;
    std::vector<HoldWindow> windows;
  };
  std::vector<Scored> clips;
  for (const SourceClipRef& ref : source.clips) {
    if (options.max_clips > 0 && int(clips.size()) >= options.max_clips) break;
    const LoadedClip clip = load_source_clip(source, ref);
    GenerationInput input;
    input.samples = clip.audio.samples;
    input.words = clip.transcript;
    Scored scored;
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
    const std::string name = "clip " + std::to_string(&c - clips.data());
    generated_motion.add({c.generated, CoordinateFrame::Dataset, kMotionFps}, "generated " + name);
    truth_motion.add({c.truth, CoordinateFrame::Dataset, kMotionFps}, "ground truth of " + name);
    generated.add(c.generated, c.truth);
    truth.add(c.truth, c.truth);
    generated_jitter += absolute_diversity(c.generated, kJitterThresholdDeg);
    truth_jitter += absolute_diversity(c.truth, kJitterThresholdDeg);
    semantic.add(c.generated, c.truth, c.windows);
    report.frames += c.truth.rows();
  }
  report.clips = int(clips.size());
  report.generated = generated.report();
  report.ground_truth = truth.report();
  if (truth_jitter > 0) report.jitter_ratio = generated_jitter / truth_jitter;
  if (!semantic.empty()) report.semantic = semantic.report();
  report.motion = compare_motion(generated_motion, truth_motion);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace gesturegen
