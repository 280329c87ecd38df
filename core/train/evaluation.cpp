#include "core/train/evaluation.h"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>

#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_file.h"
#include "core/data/clip.h"
#include "core/metrics/frechet_distance.h"
#include "core/model/compute_device.h"
#include "core/model_files/checkpoint.h"
#include "core/model_inputs/frame_word_features.h"
#include "core/model_inputs/text_featuriser_choice.h"
#include "core/skeleton/normalisation.h"
#include "core/train/dataset_gesture_memory.h"
#include "core/train/evaluation_network.h"
#include "core/train/segment_batch.h"

namespace gesturegen {

namespace {

PoseSequence row_as_sequence(const torch::Tensor& segment) {
  PoseSequence out(segment.size(0), segment.size(1));
  const torch::Tensor contiguous = segment.contiguous();
  std::memcpy(out.data(), contiguous.data_ptr<float>(), sizeof(float) * out.size());
  return out;
}

torch::Tensor sequences_as_batch(const std::vector<PoseSequence>& sequences) {
  auto batch = torch::empty({int64_t(sequences.size()), kSegmentFrames, ted10::kPoseDims});
  for (size_t i = 0; i < sequences.size(); ++i)
    std::memcpy(batch[int64_t(i)].data_ptr<float>(), sequences[i].data(), sizeof(float) * sequences[i].size());
  return batch;
}

void append_rows(std::vector<float>& out, const torch::Tensor& latents) {
  const torch::Tensor contiguous = latents.contiguous();
  out.insert(out.end(), contiguous.data_ptr<float>(), contiguous.data_ptr<float>() + contiguous.numel());
}

Eigen::MatrixXd as_matrix(const std::vector<float>& values, int64_t cols) {
  const int64_t rows = cols ? int64_t(values.size()) / cols : 0;
  return Eigen::Map<const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(values.data(), rows, cols)
      .cast<double>();
}

Clip segment_clip(const PoseSequence& dir_vecs, const Dataset& data, Split split, int64_t index, const char* role,
                  const nlohmann::json& model_provenance) {
  const SegmentView view = data.segment(split, index);
  Clip clip;
  clip.dir_vecs = dir_vecs;
  clip.provenance = {{"role", role},
                     {"split", split_name(split)},
                     {"segment", index},
                     {"source_clip", data.clip_names().at(size_t(view.clip))},
                     {"first_frame", view.first_frame}};
  if (std::string(role) == "generated") clip.provenance["model"] = model_provenance;
  return clip;
}

// The hold windows of each source clip of a dataset, read from FOLDER/NAME.clip.json's
// provenance on first use; clips without a file or without "gestures" have none.
class ClipWindows {
 public:
  ClipWindows(const Dataset& data, std::filesystem::path folder) : data_(data), folder_(std::move(folder)) {}
  const std::vector<HoldWindow>& of(int32_t clip) {
    auto it = cache_.find(clip);
    if (it != cache_.end()) return it->second;
    std::vector<HoldWindow> windows;
    const auto path = folder_ / (data_.clip_names().at(size_t(clip)) + ".clip.json");
    if (!folder_.empty() && std::filesystem::exists(path)) {
      const nlohmann::json document = read_json_file(path);
      const int frames = document.contains("dir_vecs") && document["dir_vecs"].is_array()
                             ? int(document["dir_vecs"].size()) : 0;
      const JsonFields fields(document, path.string(), "");
      windows = hold_windows(fields.object("provenance"), frames, fields.number("fps", 15.0), path.string());
    }
    return cache_.emplace(clip, std::move(windows)).first->second;
  }

 private:
  const Dataset& data_;
  std::filesystem::path folder_;
  std::map<int32_t, std::vector<HoldWindow>> cache_;
};

std::filesystem::path provenance_folder_of(const Dataset& data, const EvaluationOptions& options) {
  if (!options.provenance_folder.empty()) return options.provenance_folder;
  const auto& manifest = data.manifest();
  if (manifest.contains("source") && manifest["source"].is_object() && manifest["source"].contains("folder") &&
      manifest["source"]["folder"].is_string())
    return manifest["source"]["folder"].get<std::string>();
  return {};
}

}  // namespace

nlohmann::json to_json(const EvaluationReport& report) {
  nlohmann::json out;
  out["segments"] = report.segments;
  out["seconds"] = report.seconds;
  out["segments_per_s"] = report.seconds > 0 ? double(report.segments) / report.seconds : 0.0;
  out["generated"] = to_json(report.generated);
  out["ground_truth"] = to_json(report.ground_truth);
  out["fgd"] = report.fgd ? nlohmann::json(*report.fgd) : nlohmann::json(nullptr);
  out["joint_mae"] = report.joint_mae;
  out["l1"] = report.l1;
  out["jitter_ratio"] = report.jitter_ratio ? nlohmann::json(*report.jitter_ratio) : nlohmann::json(nullptr);
  out["memory"] = memory_readout_name(report.memory);
  if (report.semantic) out["semantic"] = to_json(*report.semantic);
  out["motion"] = to_json(report.motion);
  return out;
}

namespace {

// split → the N × latent values (and N × 34 words) given to the generator instead of its own
// reads: every segment's own read, permuted across clips or zeroed (none for a normal readout).
using MemoryReadoutValues = std::map<Split, std::pair<torch::Tensor, torch::Tensor>>;
MemoryReadoutValues memory_readout_values(GestureNetwork& network, const Dataset& data, const EvaluationOptions& options,
                                          int64_t seed_frames) {
  MemoryReadoutValues readout;
  if (options.memory == MemoryReadout::Normal) return readout;
  for (Split split : options.splits) {
    std::vector<torch::Tensor> values, words;
    std::vector<int32_t> clips;
    for_each_batch(data, split, options.batch_size, seed_frames, [&](const SegmentBatch& batch, int64_t) {
      const DictionaryLookup read = network->dictionary()->lookup(batch.inputs.text_feature.to(device_of(*network)));
      values.push_back(read.value.cpu());
      words.push_back(read.words.cpu());
      for (int64_t i = 0; i < batch.clip.size(0); ++i) clips.push_back(int32_t(batch.clip[i].item<int64_t>()));
    });
    torch::Tensor all = torch::cat(values), all_words = torch::cat(words);
    if (options.memory == MemoryReadout::Zeroed) {
      // A zero value that matches no word.
      readout[split] = {torch::zeros_like(all), torch::zeros_like(all_words)};
    } else {
      const auto order = torch::tensor(cross_clip_permutation(clips), torch::kInt64);
      readout[split] = {all.index_select(0, order), all_words.index_select(0, order)};
    }
  }
  return readout;
}

// The mean pose of every segment of `splits`, the semantic error's reference.
PoseFrame mean_pose_of_splits(const Dataset& data, const std::vector<Split>& splits) {
  std::vector<PoseSequence> truth_segments;
  for (Split split : splits)
    for (int64_t i = 0; i < data.size(split); ++i)
      truth_segments.push_back(Eigen::Map<const PoseSequence>(data.segment(split, i).poses, kSegmentFrames, ted10::kPoseDims));
  std::vector<const PoseSequence*> truth_pointers;
  for (const auto& t : truth_segments) truth_pointers.push_back(&t);
  return mean_pose_of(truth_pointers);
}

}  // namespace

EvaluationReport evaluate_network(GestureNetwork& network, const Dataset& data, const std::filesystem::path& data_folder,
                                  const EvaluationOptions& options, GestureNetwork* feature_network) {
  int64_t total = 0;
  std::string names;
  for (Split split : options.splits) {
    total += data.size(split);
    names += (names.empty() ? "" : "+") + std::string(split_name(split));
  }
  if (total == 0)
    throw InputError(data_folder.string(), "splits." + names, "has no segments to evaluate (see gesturegen dataset info)");
  if (!options.save_clips.empty()) std::filesystem::create_directories(options.save_clips);

  const auto start = std::chrono::steady_clock::now();
  torch::NoGradGuard no_grad;
  network->eval();
  GestureNetwork& features = feature_network ? *feature_network : network;
  features->eval();
  const int64_t seed_frames = network->config().generator.seed_frames;
  const int64_t latent_dims = features->config().pose_autoencoder.latent_dims;
  const nlohmann::json model_provenance = {{"config", network->config().name}};

  // The memory readout: the values every segment retrieves, permuted across clips or zeroed.
  if (options.memory != MemoryReadout::Normal && network->gesture_memory())
    throw InputError("arguments", "--memory",
                     std::string("is ") + memory_readout_name(options.memory) + ", but model " + network->config().name +
                         " has a gesture memory, whose ablation is long-form only: use --corpus");
  check_memory_readout(options.memory, bool(network->dictionary()), network->config().name);
  const MemoryReadoutValues readout = memory_readout_values(network, data, options, seed_frames);

  // A gesture-memory model's tracks: the caller's, or each segment's nearest entries of the model file.
  std::unique_ptr<DatasetGestureMemory> own_gesture_memory;
  const DatasetGestureMemory* gesture_memory = options.gesture_memory;
  if (network->gesture_memory() && !gesture_memory) {
    const auto featuriser = text_featuriser_for(network->config().text_features, "model " + network->config().name);
    own_gesture_memory = std::make_unique<DatasetGestureMemory>(data, *featuriser);
    own_gesture_memory->use_model_entries(network->gesture_memory(), int(network->config().gesture_memory.top_k));
    gesture_memory = own_gesture_memory.get();
  }

  // Semantic error: windows from the clips' provenance, against the corpus's mean pose.
  ClipWindows clip_windows(data, provenance_folder_of(data, options));
  SemanticErrorAccumulator semantic(mean_pose_of_splits(data, options.splits));

  DiversityAccumulator generated_metrics(options.thresholds_deg), truth_metrics(options.thresholds_deg);
  double generated_jitter = 0, truth_jitter = 0;
  MotionSamples generated_motion, truth_motion;
  std::vector<float> generated_latents, truth_latents;
  double abs_error_sum = 0, model_space_error_sum = 0;
  int64_t abs_error_count = 0, model_space_error_count = 0;
  for (Split split : options.splits) {
    for_each_batch(data, split, options.batch_size, seed_frames, [&](const SegmentBatch& batch, int64_t first) {
      SegmentInputs inputs = batch.inputs;
      attach_word_features(inputs, batch.words, network->config(), "model " + network->config().name);
      if (gesture_memory) {
        const torch::Tensor rows = batch.segment.contiguous();
        const std::vector<int64_t> indices(rows.data_ptr<int64_t>(), rows.data_ptr<int64_t>() + rows.numel());
        inputs.gesture_track = gesture_memory->tracks(split, indices, nullptr).to(inputs.log_mel.device());
      }
      if (readout.count(split)) {
        inputs.value_override = readout.at(split).first.narrow(0, first, batch.poses.size(0));
        inputs.value_words_override = readout.at(split).second.narrow(0, first, batch.poses.size(0));
      }
      const torch::Tensor output = network->generate(inputs).poses;
      model_space_error_sum += (output - batch.poses).abs().sum().item<double>();
      model_space_error_count += batch.poses.numel();
      std::vector<PoseSequence> generated, truth;
      for (int64_t i = 0; i < output.size(0); ++i) {
        generated.push_back(add_mean_pose(row_as_sequence(output[i])));
        truth.push_back(Eigen::Map<const PoseSequence>(data.segment(split, first + i).poses, kSegmentFrames, ted10::kPoseDims));
        generated_metrics.add(generated.back(), truth.back());
        truth_metrics.add(truth.back(), truth.back());
        generated_jitter += absolute_diversity(generated.back(), kJitterThresholdDeg);
        truth_jitter += absolute_diversity(truth.back(), kJitterThresholdDeg);
        const std::string segment_name = std::string(split_name(split)) + " segment " + std::to_string(first + i);
        generated_motion.add({generated.back(), CoordinateFrame::Dataset, kMotionFps}, "generated " + segment_name);
        truth_motion.add({truth.back(), CoordinateFrame::Dataset, kMotionFps}, segment_name);
        const SegmentView view = data.segment(split, first + i);
        semantic.add(generated.back(), truth.back(), clip_windows.of(view.clip), view.first_frame, int(seed_frames));
        const auto after_seed = kSegmentFrames - seed_frames;
        abs_error_sum += (generated.back().bottomRows(after_seed) - truth.back().bottomRows(after_seed)).cwiseAbs().sum();
        abs_error_count += after_seed * ted10::kPoseDims;
        if (!options.save_clips.empty()) {
          char stem[48];
          std::snprintf(stem, sizeof stem, "%s-%06lld", split_name(split), static_cast<long long>(first + i));
          write_clip(options.save_clips / (std::string(stem) + ".generated.clip.json"),
                     segment_clip(generated.back(), data, split, first + i, "generated", model_provenance));
          write_clip(options.save_clips / (std::string(stem) + ".reference.clip.json"),
                     segment_clip(truth.back(), data, split, first + i, "reference", model_provenance));
        }
      }
      // FGD's features: the autoencoder sees what it was trained on, mean-subtracted poses.
      auto encode = [&](const std::vector<PoseSequence>& poses) {
        std::vector<PoseSequence> centred;
        for (const auto& p : poses) centred.push_back(subtract_mean_pose(p));
        return features->pose_autoencoder()->encode(sequences_as_batch(centred).to(device_of(*features))).cpu();
      };
      append_rows(generated_latents, encode(generated));
      append_rows(truth_latents, encode(truth));
    });
  }

  EvaluationReport report;
  report.generated = generated_metrics.report();
  report.ground_truth = truth_metrics.report();
  report.segments = total;
  report.joint_mae = abs_error_count ? abs_error_sum / double(abs_error_count) : 0.0;
  report.l1 = model_space_error_count ? model_space_error_sum / double(model_space_error_count) : 0.0;
  if (truth_jitter > 0) report.jitter_ratio = generated_jitter / truth_jitter;
  if (!semantic.empty()) report.semantic = semantic.report();
  report.motion = compare_motion(generated_motion, truth_motion);
  report.memory = options.memory;
  if (total >= 2) report.fgd = frechet_distance(as_matrix(generated_latents, latent_dims), as_matrix(truth_latents, latent_dims));
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

EvaluationReport evaluate_model_file(const std::filesystem::path& model, const Dataset& data,
                                     const std::filesystem::path& data_folder, const EvaluationOptions& options) {
  if (!std::filesystem::exists(model))
    throw InputError(model.string(), "", "model file does not exist (pass --model or train one with gesturegen train)");
  const torch::Device device = compute_device(options.device);
  LoadedCheckpoint loaded = load_checkpoint(model, device);
  std::unique_ptr<Dataset> featured_holder;  // the segments with the model's own text features
  const Dataset& featured = dataset_for_model(data, loaded.network->config(), model.string(), featured_holder, nullptr);
  if (options.feature_model.empty()) return evaluate_network(loaded.network, featured, data_folder, options);
  if (!std::filesystem::exists(options.feature_model))
    throw InputError(options.feature_model.string(), "", "feature model file does not exist");
  LoadedCheckpoint features = load_checkpoint(options.feature_model, device);
  return evaluate_network(loaded.network, featured, data_folder, options, &features.network);
}

}  // namespace gesturegen
