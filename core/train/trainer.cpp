#include "core/train/trainer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <numeric>
#include <optional>
#include <random>
#include <sstream>

#include <ATen/CPUGeneratorImpl.h>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/model/compute_device.h"
#include "core/skeleton/normalisation.h"
#include "core/text/text_featuriser.h"
#include "core/train/adam_state.h"
#include "core/train/checkpoint.h"
#include "core/train/data_parallel.h"
#include "core/train/evaluation_network.h"
#include "core/train/frame_word_features.h"
#include "core/train/motion_losses.h"
#include "core/train/pretrained_start.h"
#include "core/train/rank_agreement.h"
#include "core/train/segment_batch.h"
#include "core/train/text_featuriser_choice.h"
#include "core/train/weight_average.h"
#include "core/train/word_audio_swap.h"

namespace gesturegen {

namespace {

using Clock = std::chrono::steady_clock;
const char* stage_name(TrainingStage s) { return s == TrainingStage::PoseAutoencoder ? "pose-ae" : "gan"; }

// ---- the RNG state as a tensor (resume) -----------------------------------------------------

torch::Tensor torch_rng_state() {
  at::Generator generator = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(generator.mutex());
  return generator.get_state();
}
void set_torch_rng_state(const torch::Tensor& state) {
  at::Generator generator = at::detail::getDefaultCPUGenerator();
  std::lock_guard<std::mutex> lock(generator.mutex());
  generator.set_state(state);
}

std::vector<int64_t> epoch_order(int64_t size, uint64_t seed, TrainingStage stage, int64_t epoch) {
  std::vector<int64_t> order(size);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed * 1000003ull + uint64_t(stage) * 7919ull + uint64_t(epoch));
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

torch::Tensor adversarial_target_loss(const torch::Tensor& logits, bool real, AdversarialLoss kind) {
  if (kind == AdversarialLoss::LSGAN) return (torch::sigmoid(logits) - (real ? 1.0 : 0.0)).pow(2).mean();
  // The paper's log loss: −log D(y) / −log(1 − D(ŷ)) for D; −log D(ŷ) (non-saturating) for G.
  return torch::binary_cross_entropy_with_logits(logits, real ? torch::ones_like(logits) : torch::zeros_like(logits));
}

void check_finite(double value, const char* what, const std::string& where) {
  if (!std::isfinite(value))
    throw std::runtime_error(std::string("training stopped: ") + what + " became " + std::to_string(value) + " at " +
                             where + "; the last good checkpoint was kept. Lower the learning rate or check the data.");
}

std::string format_duration(double seconds) {
  const int64_t s = int64_t(std::max(0.0, seconds));
  char text[32];
  std::snprintf(text, sizeof text, "%02lld:%02lld:%02lld", (long long)(s / 3600), (long long)(s / 60 % 60), (long long)(s % 60));
  return text;
}

double mean_pose_l1_on(const Dataset& data, Split split) {
  // The mean-pose baseline answers zeros in the model's mean-subtracted space.
  double sum = 0;
  int64_t count = 0;
  for (int64_t i = 0; i < data.size(split); ++i) {
    PoseSequence poses = Eigen::Map<const PoseSequence>(data.segment(split, i).poses, kSegmentFrames, ted10::kPoseDims);
    sum += subtract_mean_pose(poses).cwiseAbs().sum();
    count += poses.size();
  }
  return count ? sum / double(count) : 0.0;
}

double pose_ae_validation_l1(GestureNetwork& network, const Dataset& data, Split split, int64_t batch_size) {
  return mean_abs_error_on(network, data, split, batch_size, [&](const SegmentBatch& batch) {
    return network->pose_autoencoder()->forward(batch.poses);
  });
}

// The generator side of one "gan"-stage step: the prediction and the weighted terms of its loss
// (the trainer adds the adversarial term). The memory GAN: L1 and the triplet loss, with the
// dictionary read (not yet updated); a baseline family: its own training_step.
struct GeneratorStep {
  torch::Tensor poses;
  std::vector<LossTerm> losses;
  std::optional<DictionaryLookup> lookup;
  torch::Tensor target_value;  // the pose encoder's latent of the target (memory GAN only)
};

GeneratorStep generator_step(GestureNetwork& network, SegmentBatch& batch, const TrainingConfig& t,
                             RetrievalStats& retrieval) {
  GeneratorStep g;
  if (const auto& baseline = network->baseline()) {
    BaselineTrainingStep step = baseline->training_step(batch.inputs, batch.poses);
    g.poses = step.poses;
    g.losses = std::move(step.losses);
    return g;
  }
  {
    torch::NoGradGuard no_grad;
    g.target_value = network->pose_autoencoder()->encode(batch.poses);
  }
  // A training read ranks the slots its own clip wrote last (dictionary_network.h): no
  // segment retrieves its own motion, nor a neighbouring segment's of the same clip.
  batch.inputs.reader_clip = batch.clip;
  attach_word_features(batch.inputs, batch.words, network->config(), "config " + network->config().name);
  auto out = network->generate(batch.inputs);
  g.poses = out.poses;
  g.lookup = out.lookup;
  g.losses.push_back({"l1", torch::l1_loss(out.poses, batch.poses), t.l1_weight});
  // Smoothness (motion_losses.h): the generated velocities and accelerations follow the data's.
  if (t.motion_velocity_weight > 0)
    g.losses.push_back({"velocity", velocity_l1(out.poses, batch.poses), t.motion_velocity_weight});
  if (t.motion_acceleration_weight > 0)
    g.losses.push_back({"acceleration", acceleration_l1(out.poses, batch.poses), t.motion_acceleration_weight});
  if (t.motion_direction_weight > 0)
    g.losses.push_back({"direction", velocity_reversal_loss(out.poses, batch.poses), t.motion_direction_weight});
  if (out.lookup) {
    retrieval.add_lookup(*out.lookup);
    g.losses.push_back({"triplet", network->dictionary()->triplet_loss(*out.lookup, g.target_value, &retrieval),
                        t.triplet_weight});
  }
  return g;
}

// What the trimodal family needs of a dataset, refused before any training.
void check_dataset_fits(const ModelConfig& config, const Dataset& data) {
  if (config.family != ModelFamily::Trimodal) return;
  if (data.speaker_count() > config.baseline.speaker_count)
    throw InputError("dataset", "speaker_count",
                     "is " + std::to_string(data.speaker_count()) + " but the config's baseline.speaker_count is " +
                         std::to_string(config.baseline.speaker_count) +
                         ": the trimodal speaker embedding would not know every speaker; raise baseline.speaker_count");
  if (data.audio_samples() != kSegmentAudioSamples)
    throw InputError("dataset", "audio_samples",
                     "is " + std::to_string(data.audio_samples()) + " per segment; the trimodal audio encoder reads " +
                         std::to_string(kSegmentAudioSamples) + " (34 frames at 16 kHz)");
}

struct Position {
  TrainingStage stage = TrainingStage::PoseAutoencoder;
  int64_t epoch = 0, batch = 0, step = 0;
  bool pose_ae_done = false;
};

}  // namespace

namespace {
// The per-epoch summary of the dictionary's reads and writes (log.jsonl "retrieval").
nlohmann::json retrieval_json(const RetrievalStats& r, DictionaryNetworkImpl& dictionary) {
  auto share = [](int64_t part, int64_t whole) { return whole > 0 ? double(part) / double(whole) : 0.0; };
  return {{"lookups", r.lookups},
          {"answered_unwritten", share(r.answered_unwritten, r.lookups)},
          {"answered_own_clip", share(r.answered_own_clip, r.lookups)},
          {"updates", r.updates},
          {"merges", share(r.merges, r.updates)},
          {"own_refreshes", share(r.own_refreshes, r.updates)},
          {"new_slots", share(r.new_slots, r.updates)},
          {"triplet_candidates", share(r.triplet_candidates, r.lookups)},
          {"triplet_fired", share(r.triplet_fired, r.lookups)},
          {"written_slots", dictionary.written_slots()},
          {"memory_size", dictionary.keys().size(0)}};
}

}  // namespace

ModelConfig sized_for(const ModelConfig& config, const Dataset& data) {
  ModelConfig sized = config;
  if (sized.dictionary.enabled && sized.dictionary.memory_size == kMemorySizedFromDataset)
    sized.dictionary.memory_size = std::max<int64_t>(data.size(Split::Train), sized.dictionary.top_k);
  auto& g = sized.generator;
  if (g.word_retrieval_similarity > 0 && g.word_vocabulary.empty()) {
    // The words the model learns gestures for: every word of a training segment, in the
    // dataset's vocabulary order (so the file is the same on every run).
    std::vector<bool> spoken(data.vocabulary().size(), false);
    for (int64_t i = 0; i < data.size(Split::Train); ++i) {
      const SegmentView segment = data.segment(Split::Train, i);
      for (int t = 0; t < kSegmentFrames; ++t)
        if (segment.word_ids[t] > 0 && size_t(segment.word_ids[t]) < spoken.size()) spoken[size_t(segment.word_ids[t])] = true;
    }
    for (size_t id = 1; id < spoken.size(); ++id)
      if (spoken[id]) g.word_vocabulary.push_back(data.vocabulary()[id]);
  }
  return sized;
}

TrainResult train_model(const ModelConfig& requested, const Dataset& stored_data, const TrainOptions& options) {
  // The text featuriser the run really uses (MiniLM falls back to hashed, said once, on a
  // machine without its weights; the checkpoint records which), and the segments' features by it.
  ModelConfig config = requested;
  config.text_features = available_text_features(requested.text_features, options.progress);
  std::unique_ptr<Dataset> featured;
  const Dataset& data = dataset_for_model(stored_data, config, "config " + config.name, featured, options.progress);
  // "memory_size": "dataset" becomes one slot per training segment, recorded in config.json and
  // in every checkpoint, so the file loads with the right shapes.
  config = sized_for(config, data);
  const auto& t = config.training;
  const int64_t train_size = data.size(Split::Train);
  if (train_size == 0) throw InputError("dataset", "train split", "has no segments to train on");
  check_dataset_fits(config, data);
  std::filesystem::create_directories(options.run_dir);
  const auto checkpoint_path = options.run_dir / "checkpoint.safetensors";
  const auto model_path = options.run_dir / "model.safetensors";
  const auto log_path = options.run_dir / "log.jsonl";

  if (options.threads > 0) torch::set_num_threads(options.threads);
  // Data-parallel training: this rank's shard of every global batch is rows
  // [shard_begin, shard_begin + shard_size); rank 0 alone writes RUN.
  std::unique_ptr<DataParallelGroup> group;
  const int64_t batch_size = std::min(t.batch_size, train_size);
  int64_t shard_begin = 0, shard_size = batch_size;
  if (options.ranks.distributed()) {
    const int world = options.ranks.world;
    if (batch_size % world != 0)
      throw InputError("config " + config.name, "training.batch_size",
                       "is " + std::to_string(batch_size) + (batch_size < t.batch_size ? " (the train split's size)" : "") +
                           ", which " + std::to_string(world) +
                           " ranks cannot share equally: the global batch must be a multiple of the world size");
    group = std::make_unique<DataParallelGroup>(options.ranks, std::chrono::seconds(options.rank_timeout_seconds));
    shard_size = batch_size / world;
    shard_begin = shard_size * options.ranks.rank;
  }
  const BatchShardsScope global_batch_layers(group.get());
  const bool writes_run = !group || group->rank() == 0;
  std::ostream* const progress = writes_run ? options.progress : nullptr;
  if (group && options.progress)
    *options.progress << "rank " << group->rank() << " of " << group->world() << " (local rank "
                      << options.ranks.local_rank << ", " << options.ranks.source << ") joined "
                      << options.ranks.master_address << ":" << options.ranks.master_port << "; trains rows "
                      << shard_begin << "-" << shard_begin + shard_size - 1 << " of every " << batch_size
                      << "-segment batch" << (writes_run ? "; writes " + options.run_dir.string() : "; rank 0 writes the run folder")
                      << "\n" << std::flush;
  // torchrun's convention: each rank of a machine takes its own GPU, cuda:LOCAL_RANK.
  const torch::Device device = compute_device(options.device == "cuda" && group
                                                  ? "cuda:" + std::to_string(options.ranks.local_rank)
                                                  : options.device);
  GestureNetwork network(config);
  // Before the optimisers see the parameters (Module::to keeps each parameter's identity).
  network->to(device);
  auto& dictionary = network->dictionary();
  const auto betas = std::make_tuple(t.beta1, t.beta2);
  torch::optim::Adam ae_opt(network->pose_autoencoder()->parameters(),
                            torch::optim::AdamOptions(t.pose_ae_learning_rate).betas(betas));
  torch::optim::Adam g_opt(network->generator_parameters(), torch::optim::AdamOptions(t.generator_learning_rate).betas(betas));
  std::optional<torch::optim::Adam> d_opt;  // only for families with a discriminator
  if (network->discriminator())
    d_opt.emplace(network->discriminator()->parameters(), torch::optim::AdamOptions(t.discriminator_learning_rate).betas(betas));

  Position pos;
  WeightAverage average;  // training.average_last_epochs: the GAN stage's last epochs
  torch::manual_seed(t.seed);
  if (options.resume || options.stage == TrainingStage::Gan) {
    if (!std::filesystem::exists(checkpoint_path))
      throw InputError(checkpoint_path.string(), "", options.resume ? "does not exist: nothing to resume"
                                                                    : "does not exist: --stage gan needs a run whose pose-ae stage is done");
    CheckpointExtras extras = load_checkpoint_into(checkpoint_path, network);
    const JsonFields s(extras.training_state, checkpoint_path.string(), "__metadata__.training_state");
    constexpr int64_t kMaxCount = int64_t(1) << 40;
    pos.pose_ae_done = s.boolean("pose_ae_done", false);
    if (options.resume) {
      pos.stage = s.text("stage", "pose-ae") == "gan" ? TrainingStage::Gan : TrainingStage::PoseAutoencoder;
      pos.epoch = s.integer("epoch", 0, 0, kMaxCount);
      pos.batch = s.integer("batch", 0, 0, kMaxCount);
      pos.step = s.integer("step", 0, 0, kMaxCount);
      take_adam(extras.training_tensors, ae_opt, "training.adam.pose_ae.");
      take_adam(extras.training_tensors, g_opt, "training.adam.generator.");
      if (d_opt) take_adam(extras.training_tensors, *d_opt, "training.adam.discriminator.");
      if (extras.training_tensors.count("training.torch_rng")) set_torch_rng_state(extras.training_tensors.at("training.torch_rng"));
      average.take(network, extras.training_tensors, s.integer("averaged_epochs", 0, 0, kMaxCount), checkpoint_path.string());
    } else {
      if (!pos.pose_ae_done)
        throw InputError(checkpoint_path.string(), "__metadata__.training_state.pose_ae_done",
                         "is false: run --stage pose-ae first");
      pos.stage = TrainingStage::Gan;
    }
  }
  if (options.stage == TrainingStage::Gan && pos.stage == TrainingStage::PoseAutoencoder) pos.stage = TrainingStage::Gan;
  if (!options.init_pose_autoencoder.empty() && !options.resume) {
    // The pose autoencoder is the same network for every system trained on the same data
    // (same config section, data and seed give the same weights): take it from a finished run.
    if (options.stage == TrainingStage::PoseAutoencoder)
      throw InputError("arguments", "--init-pose-autoencoder", "skips the pose-ae stage; it cannot be combined with --stage pose-ae");
    const int64_t copied = load_pretrained_part(*network->pose_autoencoder(), "pose_autoencoder.", options.init_pose_autoencoder);
    pos.pose_ae_done = true;
    pos.stage = TrainingStage::Gan, pos.epoch = 0, pos.batch = 0;
    if (progress)
      *progress << "pose autoencoder: " << copied << " tensors from " << options.init_pose_autoencoder.string()
                        << " (pose-ae stage skipped)\n";
  }
  if (!options.init_audio_encoder.empty() && !options.resume) {
    // A resumed run already holds what the pretrained start gave it.
    if (!network->generator())
      throw InputError("arguments", "--init-audio-encoder", "applies to the memory-network generator's audio encoder only");
    const int64_t copied = load_pretrained_part(*network->generator()->audio_encoder(), "generator.audio_encoder.",
                                                options.init_audio_encoder);
    if (progress)
      *progress << "audio encoder: " << copied << " tensors from " << options.init_audio_encoder.string() << "\n";
  }
  if (writes_run) write_text_atomically(options.run_dir / "config.json", model_config_to_json(config).dump(2) + "\n");
  std::ofstream log;
  if (writes_run) log.open(log_path, std::ios::app);
  auto log_line = [&](const nlohmann::json& j) {
    if (!writes_run) return;
    log << j.dump() << "\n";
    log.flush();
  };
  nlohmann::json start = {{"event", options.resume ? "resume" : "start"}, {"stage", stage_name(pos.stage)}, {"epoch", pos.epoch},
                          {"batch", pos.batch}, {"parameters", network->parameter_counts()}};
  // Every rank starts from the same data, position, weights and memory, or none starts.
  if (group) {
    require_same_on_every_rank(*group, train_size, "number of training segments");
    require_same_on_every_rank(*group, data.size(Split::Val), "number of validation segments");
    require_same_on_every_rank(*group, pos.step, "checkpoint step");
    start["ranks"] = check_ranks_agree(*group, network, "at the start");
  }
  log_line(start);

  TrainResult result;
  result.checkpoint = checkpoint_path;
  result.parameter_counts = network->parameter_counts();
  result.mean_pose_l1 = mean_pose_l1_on(data, data.size(Split::Val) > 0 ? Split::Val : Split::Train);
  const Split val_split = data.size(Split::Val) > 0 ? Split::Val : Split::Train;

  auto save = [&](const std::filesystem::path& path, bool with_training_state) {
    if (!writes_run) return;
    CheckpointExtras extras;
    extras.provenance = options.provenance;
    extras.training_state = {{"stage", stage_name(pos.stage)}, {"epoch", pos.epoch}, {"batch", pos.batch},
                             {"step", pos.step}, {"pose_ae_done", pos.pose_ae_done},
                             {"averaged_epochs", average.epochs()}};
    if (with_training_state) {
      average.put(extras.training_tensors);
      put_adam(extras.training_tensors, ae_opt, "training.adam.pose_ae.");
      put_adam(extras.training_tensors, g_opt, "training.adam.generator.");
      if (d_opt) put_adam(extras.training_tensors, *d_opt, "training.adam.discriminator.");
      extras.training_tensors["training.torch_rng"] = torch_rng_state();
    }
    save_checkpoint(path, network, extras);
  };
  // The inference model: the averaged weights once the averaging window has begun.
  auto save_model = [&] {
    result.model = model_path;
    if (!writes_run) return;
    if (average.epochs() > 0)
      average.with_average(network, [&] { save(model_path, false); });
    else
      save(model_path, false);
  };

  const int64_t batches_per_epoch = train_size / batch_size;  // drops the ragged tail
  const int64_t seed_frames = config.generator.seed_frames;
  const auto start_time = Clock::now();
  int64_t batches_done_here = 0;

  RetrievalStats retrieval;  // this epoch's reads and writes (a resumed epoch counts from its resume point)
  auto run_stage = [&](TrainingStage stage, int64_t epochs) -> bool {  // false: stopped
    // The GAN stage draws its randomness (seed masks, dropout) from its own seed, so a run
    // that took its pose autoencoder from another run trains exactly like one that made it.
    if (stage == TrainingStage::Gan && pos.epoch == 0 && pos.batch == 0) torch::manual_seed(t.seed + 1);
    for (; pos.epoch < epochs; ++pos.epoch, pos.batch = 0) {
      retrieval = RetrievalStats{};
      const auto order = epoch_order(train_size, t.seed, stage, pos.epoch);
      for (; pos.batch < batches_per_epoch; ++pos.batch, ++pos.step) {
        std::vector<int64_t> idx(order.begin() + pos.batch * batch_size, order.begin() + (pos.batch + 1) * batch_size);
        if (group) group->take_collective_seconds();  // the last epoch's checks are not this step's
        auto batch = make_segment_batch(data, Split::Train, idx, seed_frames);
        const std::string where = std::string(stage_name(stage)) + " epoch " + std::to_string(pos.epoch) + " batch " +
                                  std::to_string(pos.batch);
        nlohmann::json line = {{"stage", stage_name(stage)}, {"epoch", pos.epoch}, {"batch", pos.batch}, {"step", pos.step}};
        if (stage == TrainingStage::Gan) {
          // The step's random draws cover the global batch on every rank (the generators are
          // in step), so each rank's rows get the numbers one process would give them.
          batch.inputs.seed_mask = torch::bernoulli(torch::full({batch_size}, 1.0 - t.no_seed_probability));
          if (!network->baseline())
            batch.inputs.log_mel = swap_word_audio(batch.inputs.log_mel, batch.inputs.word_tokens, t.word_audio_swap);
        }
        if (group) batch = rows_of(batch, shard_begin, shard_size);
        if (device != torch::kCPU) batch = on_device(std::move(batch), device);
        // The logged losses are means over the ranks: the global batch's, as one process logs them.
        // A stop request (Ctrl-C) travels with the step's last losses, so one reaching any rank
        // stops them all after this batch.
        auto global_means = [&](std::vector<double> values) { return group ? group->mean_over_ranks(values) : values; };
        bool stop = false;
        auto global_means_and_stop = [&](std::vector<double> values) {
          values.push_back(options.should_stop && options.should_stop() ? 1.0 : 0.0);
          values = global_means(values);
          stop = values.back() > 0;
          values.pop_back();
          return values;
        };
        auto average_gradients = [&](torch::optim::Optimizer& optimiser) {
          if (group) group->average_gradients(optimiser.param_groups().at(0).params());
        };
        if (stage == TrainingStage::PoseAutoencoder) {
          network->pose_autoencoder()->train();
          auto rec = network->pose_autoencoder()->forward(batch.poses);
          auto loss = PoseAutoencoderImpl::reconstruction_loss(rec, batch.poses, t.velocity_weight);
          const double loss_value = global_means_and_stop({loss.item<double>()})[0];
          check_finite(loss_value, "the pose autoencoder loss", where);
          ae_opt.zero_grad();
          loss.backward();
          average_gradients(ae_opt);
          ae_opt.step();
          line["loss_pose_ae"] = loss_value;
        } else {
          network->train();
          network->pose_autoencoder()->eval();
          GeneratorStep g = generator_step(network, batch, t, retrieval);
          // One discriminator step for every family that has one (the memory GAN, Trimodal).
          const bool adversarial = network->discriminator() && pos.epoch >= t.adversarial_start_epoch &&
                                   t.adversarial_weight > 0;
          if (adversarial) {
            auto loss_d = adversarial_target_loss(network->discriminator()->forward(batch.poses), true, t.adversarial_loss) +
                          adversarial_target_loss(network->discriminator()->forward(g.poses.detach()), false, t.adversarial_loss);
            const double loss_d_value = global_means({loss_d.item<double>()})[0];
            check_finite(loss_d_value, "the discriminator loss", where);
            d_opt->zero_grad();
            loss_d.backward();
            average_gradients(*d_opt);
            d_opt->step();
            line["loss_d"] = loss_d_value;
            g.losses.push_back({"adv_g", adversarial_target_loss(network->discriminator()->forward(g.poses), true, t.adversarial_loss),
                                t.adversarial_weight});
          }
          torch::Tensor loss_g = torch::zeros({});
          std::vector<std::string> names;
          std::vector<double> values;
          for (const auto& term : g.losses) {
            loss_g = loss_g + term.weight * term.value;
            names.push_back(term.name), values.push_back(term.value.item<double>());
          }
          // Every family logs the prediction's L1, the one number its curves share.
          if (std::find(names.begin(), names.end(), "l1") == names.end())
            names.push_back("l1"), values.push_back(torch::l1_loss(g.poses.detach(), batch.poses).item<double>());
          names.push_back("loss_g"), values.push_back(loss_g.item<double>());
          values = global_means_and_stop(values);
          for (size_t i = 0; i < names.size(); ++i) line[names[i]] = values[i];
          check_finite(values.back(), "the generator loss", where);
          g_opt.zero_grad();
          loss_g.backward();
          average_gradients(g_opt);
          g_opt.step();
          // The memory changes only now, after the generator read it for this step. Every rank
          // applies the whole global batch's updates in the global order: one dictionary.
          if (g.lookup) {
            PairWriters writers{batch.segment, batch.clip, batch.inputs.word_tokens};
            torch::Tensor query = g.lookup->query, target_value = g.target_value;
            if (group) {  // two all-gathers: the floats and the ids, each packed side by side
              const int64_t d = query.size(1), words = writers.words.size(1);
              const torch::Tensor floats = group->gather_rows(torch::cat({query.detach(), target_value}, 1));
              const torch::Tensor ids = group->gather_rows(
                  torch::cat({writers.segment.unsqueeze(1), writers.clip.unsqueeze(1), writers.words}, 1));
              query = floats.narrow(1, 0, d), target_value = floats.narrow(1, d, floats.size(1) - d);
              writers = {ids.select(1, 0).contiguous(), ids.select(1, 1).contiguous(), ids.narrow(1, 2, words).contiguous()};
            }
            auto updates = dictionary->update(query, target_value, writers);
            retrieval.add_updates(updates);
            int64_t positives = 0;
            for (const auto& u : updates) positives += u.positive;
            line["dictionary_positive"] = positives;
          }
        }
        if (group) line["collective_seconds"] = group->take_collective_seconds();  // this step's, by kind
        log_line(line);
        result.segments_trained += batch_size;
        ++batches_done_here;
        if (progress && (pos.batch % 10 == 0 || pos.batch + 1 == batches_per_epoch)) {
          const double elapsed = std::chrono::duration<double>(Clock::now() - start_time).count();
          const int64_t total = (stage == TrainingStage::PoseAutoencoder ? t.pose_ae_epochs : t.gan_epochs) * batches_per_epoch;
          const int64_t done = pos.epoch * batches_per_epoch + pos.batch + 1;
          const double rate = elapsed > 0 ? batches_done_here / elapsed : 0;
          *progress << stage_name(stage) << " epoch " << pos.epoch + 1 << "/" << epochs << " batch " << pos.batch + 1
                            << "/" << batches_per_epoch << "  loss " << (line.contains("l1") ? line["l1"] : line["loss_pose_ae"])
                            << "  " << int(rate * batch_size) << " seg/s  ETA "
                            << format_duration(rate > 0 ? (total - done) / rate : 0) << "\n" << std::flush;
        }
        if (stop) {
          ++pos.batch, ++pos.step;
          if (pos.batch == batches_per_epoch) ++pos.epoch, pos.batch = 0;
          save(checkpoint_path, true);
          log_line({{"event", "stopped"}, {"stage", stage_name(stage)}, {"epoch", pos.epoch}, {"batch", pos.batch}});
          return false;
        }
      }
      // End of epoch: validate, then save.
      nlohmann::json val = {{"event", "validation"}, {"stage", stage_name(stage)}, {"epoch", pos.epoch},
                            {"mean_pose_l1", result.mean_pose_l1}};
      if (group) {
        val["ranks"] = check_ranks_agree(*group, network,
                                         std::string("after ") + stage_name(stage) + " epoch " + std::to_string(pos.epoch));
        if (dictionary) sum_lookup_counts_over_ranks(*group, retrieval);
      }
      if (!writes_run) {
        // Rank 0 validates alone; the others wait for it, then take its random generator's
        // state (validation may draw) and its validation L1.
        group->wait_for_every_rank("rank 0's validation", std::chrono::hours(24));
      } else if (stage == TrainingStage::PoseAutoencoder) {
        result.validation_l1 = pose_ae_validation_l1(network, data, val_split, t.batch_size);
        val["pose_ae_l1"] = result.validation_l1;
      } else {
        // One pass over the split gives the L1 and the paper's numbers, so a run shows
        // diversity and sync as it trains.
        EvaluationOptions evaluation;
        evaluation.splits = {val_split};
        evaluation.batch_size = t.batch_size;
        const nlohmann::json metrics = to_json(evaluate_network(network, data, "dataset", evaluation));
        result.validation_l1 = metrics["l1"].get<double>();
        for (const char* key : {"l1", "fgd", "joint_mae"}) val[key] = metrics[key];
        for (const char* key : {"e_syn", "e_absdiv", "e_div"}) val[key] = metrics["generated"][key];
        for (const char* key : {"jitter_ratio", "semantic"})
          if (metrics.contains(key)) val[key] = metrics[key];
        if (dictionary) val["retrieval"] = retrieval_json(retrieval, *dictionary);
      }
      if (group) {
        if (writes_run) group->wait_for_every_rank("rank 0's validation", std::chrono::hours(24));
        set_torch_rng_state(group->gather_rows(torch_rng_state().unsqueeze(0))[0]);
        torch::Tensor l1 = torch::tensor({writes_run ? result.validation_l1 : 0.0}, torch::kFloat64);
        group->sum_in_place(l1);
        result.validation_l1 = l1.item<double>();
      }
      check_finite(result.validation_l1, "the validation L1", std::string(stage_name(stage)) + " epoch " + std::to_string(pos.epoch));
      log_line(val);
      if (progress)
        *progress << stage_name(stage) << " epoch " << pos.epoch + 1 << " validation L1 " << result.validation_l1
                          << " (mean pose " << result.mean_pose_l1 << ")\n" << std::flush;
      const int64_t finished_epoch = pos.epoch;
      pos.epoch += 1, pos.batch = 0;
      if (stage == TrainingStage::PoseAutoencoder && pos.epoch == epochs) pos.pose_ae_done = true;
      if (stage == TrainingStage::Gan && finished_epoch >= t.gan_epochs - t.average_last_epochs &&
          t.average_last_epochs > 0)
        average.add(network);
      save(checkpoint_path, true);
      if (stage == TrainingStage::Gan) save_model();
      pos.epoch = finished_epoch;  // the for-loop's ++ moves on
    }
    return true;
  };

  bool completed = true;
  if (pos.stage == TrainingStage::PoseAutoencoder && options.stage != TrainingStage::Gan) {
    completed = run_stage(TrainingStage::PoseAutoencoder, t.pose_ae_epochs);
    if (completed) {
      pos.pose_ae_done = true;
      if (options.stage == TrainingStage::All) {
        pos.stage = TrainingStage::Gan, pos.epoch = 0, pos.batch = 0;
        save(checkpoint_path, true);
      }
    }
  }
  if (completed && pos.stage == TrainingStage::Gan && options.stage != TrainingStage::PoseAutoencoder) {
    completed = run_stage(TrainingStage::Gan, t.gan_epochs);
    if (completed) save_model();
  }
  result.stopped_early = !completed;
  result.seconds = std::chrono::duration<double>(Clock::now() - start_time).count();
  log_line({{"event", completed ? "finished" : "stopped"}, {"segments", result.segments_trained}, {"seconds", result.seconds}});
  return result;
}

}  // namespace gesturegen
