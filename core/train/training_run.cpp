#include "core/train/training_run.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/model/compute_device.h"
#include "core/model_files/checkpoint.h"
#include "core/model_inputs/text_featuriser_choice.h"
#include "core/train/inference_tables.h"
#include "core/train/memory_write.h"
#include "core/train/pretrained_start.h"
#include "core/train/rank_agreement.h"
#include "core/train/torch_rng_state.h"
#include "core/train/training_validation.h"
#include "core/train/word_audio_swap.h"

namespace gesturegen {

namespace {

const char* stage_name(TrainingStage s) { return s == TrainingStage::PoseAutoencoder ? "pose-ae" : "gan"; }

// The epoch's order of the train split: a shuffle derived from (seed, stage, epoch) alone, so a
// resumed run takes the same batches as an uninterrupted one.
std::vector<int64_t> epoch_order(int64_t size, uint64_t seed, TrainingStage stage, int64_t epoch) {
  std::vector<int64_t> order(size);
  std::iota(order.begin(), order.end(), 0);
  std::mt19937_64 rng(seed * 1000003ull + uint64_t(stage) * 7919ull + uint64_t(epoch));
  std::shuffle(order.begin(), order.end(), rng);
  return order;
}

void check_finite(double value, const char* what, const std::string& where) {
  if (!std::isfinite(value))
    throw std::runtime_error(std::string("training stopped: ") + what + " became " + std::to_string(value) + " at " +
                             where + "; the last good checkpoint was kept. Lower the learning rate or check the data.");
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

}  // namespace

// ---- set-up ---------------------------------------------------------------------------------

TrainingRun::TrainingRun(const ModelConfig& requested, const Dataset& stored_data, const TrainOptions& options)
    : options_(options),
      checkpoint_path_(options.run_dir / "checkpoint.safetensors"),
      model_path_(options.run_dir / "model.safetensors") {
  prepare_config_and_data(requested, stored_data);
  std::filesystem::create_directories(options.run_dir);
  if (options.threads > 0) torch::set_num_threads(options.threads);
  join_ranks();
  build_network();
  torch::manual_seed(config_.training.seed);
  resume_from_checkpoint();
  take_pretrained_parts();
  open_run_folder();
}

void TrainingRun::prepare_config_and_data(const ModelConfig& requested, const Dataset& stored_data) {
  // The text featuriser the run really uses (MiniLM falls back to hashed, said once, on a
  // machine without its weights; the checkpoint records which), and the segments' features by it.
  config_ = requested;
  config_.text_features = available_text_features(requested.text_features, options_.progress);
  data_ = &dataset_for_model(stored_data, config_, "config " + config_.name, featured_, options_.progress);
  // "memory_size": "dataset" becomes one slot per training segment, recorded in config.json and
  // in every checkpoint, so the file loads with the right shapes.
  config_ = sized_for(config_, *data_);
  prepare_gesture_memory();
  const int64_t train_size = data_->size(Split::Train);
  if (train_size == 0) throw InputError("dataset", "train split", "has no segments to train on");
  check_dataset_fits(config_, *data_);
  batch_size_ = std::min(config_.training.batch_size, train_size);
  batches_per_epoch_ = train_size / batch_size_;
}

void TrainingRun::prepare_gesture_memory() {
  GestureMemoryConfig& g = config_.gesture_memory;
  if (!g.enabled) return;
  const auto featuriser = text_featuriser_for(config_.text_features, "config " + config_.name);
  gesture_memory_ = std::make_unique<DatasetGestureMemory>(*data_, *featuriser);
  const int64_t entries = gesture_memory_->use_training_entries(int(g.top_k));
  if (entries == 0)
    throw InputError("dataset", "train split",
                     "has no spoken word with its whole gesture window inside one segment: the gesture memory would be empty");
  if (g.entries != kMemorySizedFromDataset && g.entries != entries)
    throw InputError("config " + config_.name, "gesture_memory.entries",
                     "is " + std::to_string(g.entries) + " but the train split gives " + std::to_string(entries) +
                         " entries (write \"dataset\" to take the count from the data)");
  g.entries = entries;
  gesture_memory_->record_names(g);
  if (options_.progress)
    *options_.progress << "gesture memory: " << entries << " entries from the train split; "
                       << 100.0 * gesture_memory_->same_word_share()
                       << " % of the spoken words find an entry of the same word first\n";
}

void TrainingRun::join_ranks() {
  shard_size_ = batch_size_;
  if (options_.ranks.distributed()) {
    const int world = options_.ranks.world;
    if (batch_size_ % world != 0)
      throw InputError("config " + config_.name, "training.batch_size",
                       "is " + std::to_string(batch_size_) +
                           (batch_size_ < config_.training.batch_size ? " (the train split's size)" : "") + ", which " +
                           std::to_string(world) +
                           " ranks cannot share equally: the global batch must be a multiple of the world size");
    group_ = std::make_unique<DataParallelGroup>(options_.ranks, std::chrono::seconds(options_.rank_timeout_seconds));
    shard_size_ = batch_size_ / world;
    shard_begin_ = shard_size_ * options_.ranks.rank;
  }
  global_batch_layers_.emplace(group_.get());
  writes_run_ = !group_ || group_->rank() == 0;
  progress_stream_ = writes_run_ ? options_.progress : nullptr;
  if (group_ && options_.progress)
    *options_.progress << "rank " << group_->rank() << " of " << group_->world() << " (local rank "
                       << options_.ranks.local_rank << ", " << options_.ranks.source << ") joined "
                       << options_.ranks.master_address << ":" << options_.ranks.master_port << "; trains rows "
                       << shard_begin_ << "-" << shard_begin_ + shard_size_ - 1 << " of every " << batch_size_
                       << "-segment batch"
                       << (writes_run_ ? "; writes " + options_.run_dir.string() : "; rank 0 writes the run folder")
                       << "\n" << std::flush;
}

void TrainingRun::build_network() {
  // torchrun's convention: each rank of a machine takes its own GPU, cuda:LOCAL_RANK.
  device_ = compute_device(options_.device == "cuda" && group_ ? "cuda:" + std::to_string(options_.ranks.local_rank)
                                                               : options_.device);
  network_ = GestureNetwork(config_);
  if (gesture_memory_) gesture_memory_->store_into(network_->gesture_memory());
  // Before the optimisers see the parameters (Module::to keeps each parameter's identity).
  network_->to(device_);
  optimisers_.emplace(network_, config_.training);
}

void TrainingRun::resume_from_checkpoint() {
  if (options_.resume || options_.stage == TrainingStage::Gan) {
    if (!std::filesystem::exists(checkpoint_path_))
      throw InputError(checkpoint_path_.string(), "",
                       options_.resume ? "does not exist: nothing to resume"
                                       : "does not exist: --stage gan needs a run whose pose-ae stage is done");
    CheckpointExtras extras = load_checkpoint_into(checkpoint_path_, network_);
    const JsonFields s(extras.training_state, checkpoint_path_.string(), "__metadata__.training_state");
    constexpr int64_t kMaxCount = int64_t(1) << 40;
    position_.pose_ae_done = s.boolean("pose_ae_done", false);
    if (options_.resume) {
      position_.stage = s.text("stage", "pose-ae") == "gan" ? TrainingStage::Gan : TrainingStage::PoseAutoencoder;
      position_.epoch = s.integer("epoch", 0, 0, kMaxCount);
      position_.batch = s.integer("batch", 0, 0, kMaxCount);
      position_.step = s.integer("step", 0, 0, kMaxCount);
      optimisers_->take(extras.training_tensors);
      if (extras.training_tensors.count("training.torch_rng"))
        set_torch_rng_state(extras.training_tensors.at("training.torch_rng"));
      average_.take(network_, extras.training_tensors, s.integer("averaged_epochs", 0, 0, kMaxCount),
                    checkpoint_path_.string());
    } else {
      if (!position_.pose_ae_done)
        throw InputError(checkpoint_path_.string(), "__metadata__.training_state.pose_ae_done",
                         "is false: run --stage pose-ae first");
      position_.stage = TrainingStage::Gan;
    }
  }
  if (options_.stage == TrainingStage::Gan && position_.stage == TrainingStage::PoseAutoencoder)
    position_.stage = TrainingStage::Gan;
}

void TrainingRun::take_pretrained_parts() {
  // A resumed run already holds what a pretrained start gave it.
  if (options_.resume) return;
  if (!options_.init_pose_autoencoder.empty()) {
    // The pose autoencoder is the same network for every system trained on the same data
    // (same config section, data and seed give the same weights): take it from a finished run.
    if (options_.stage == TrainingStage::PoseAutoencoder)
      throw InputError("arguments", "--init-pose-autoencoder", "skips the pose-ae stage; it cannot be combined with --stage pose-ae");
    const int64_t copied =
        load_pretrained_part(*network_->pose_autoencoder(), "pose_autoencoder.", options_.init_pose_autoencoder);
    position_.pose_ae_done = true;
    position_.stage = TrainingStage::Gan, position_.epoch = 0, position_.batch = 0;
    if (progress_stream_)
      *progress_stream_ << "pose autoencoder: " << copied << " tensors from " << options_.init_pose_autoencoder.string()
                        << " (pose-ae stage skipped)\n";
  }
  if (!options_.init_audio_encoder.empty()) {
    if (!network_->generator())
      throw InputError("arguments", "--init-audio-encoder", "applies to the memory-network generator's audio encoder only");
    const int64_t copied = load_pretrained_part(*network_->generator()->audio_encoder(), "generator.audio_encoder.",
                                                options_.init_audio_encoder);
    if (progress_stream_)
      *progress_stream_ << "audio encoder: " << copied << " tensors from " << options_.init_audio_encoder.string() << "\n";
  }
}

void TrainingRun::open_run_folder() {
  if (writes_run_) {
    write_text_atomically(options_.run_dir / "config.json", model_config_to_json(config_).dump(2) + "\n");
    log_.open(options_.run_dir / "log.jsonl", std::ios::app);
  }
  nlohmann::json start = {{"event", options_.resume ? "resume" : "start"}, {"stage", stage_name(position_.stage)},
                          {"epoch", position_.epoch}, {"batch", position_.batch},
                          {"parameters", network_->parameter_counts()}};
  // Every rank starts from the same data, position, weights and memory, or none starts.
  if (group_) {
    require_same_on_every_rank(*group_, data_->size(Split::Train), "number of training segments");
    require_same_on_every_rank(*group_, data_->size(Split::Val), "number of validation segments");
    require_same_on_every_rank(*group_, position_.step, "checkpoint step");
    start["ranks"] = check_ranks_agree(*group_, network_, "at the start");
  }
  log_line(start);
}

// ---- the stages -----------------------------------------------------------------------------

TrainResult TrainingRun::train() {
  const auto& t = config_.training;
  result_.checkpoint = checkpoint_path_;
  result_.parameter_counts = network_->parameter_counts();
  validation_split_ = data_->size(Split::Val) > 0 ? Split::Val : Split::Train;
  result_.mean_pose_l1 = mean_pose_l1_on(*data_, validation_split_);
  progress_.emplace(progress_stream_);

  bool completed = true;
  if (position_.stage == TrainingStage::PoseAutoencoder && options_.stage != TrainingStage::Gan) {
    completed = run_stage(TrainingStage::PoseAutoencoder, t.pose_ae_epochs);
    if (completed) {
      position_.pose_ae_done = true;
      if (options_.stage == TrainingStage::All) {
        position_.stage = TrainingStage::Gan, position_.epoch = 0, position_.batch = 0;
        save_checkpoint();
      }
    }
  }
  if (completed && position_.stage == TrainingStage::Gan && options_.stage != TrainingStage::PoseAutoencoder) {
    completed = run_stage(TrainingStage::Gan, t.gan_epochs);
    if (completed) save_model();
  }
  result_.stopped_early = !completed;
  result_.seconds = progress_->seconds();
  log_line({{"event", completed ? "finished" : "stopped"}, {"segments", result_.segments_trained},
            {"seconds", result_.seconds}});
  return result_;
}

bool TrainingRun::run_stage(TrainingStage stage, int64_t epochs) {
  // The GAN stage draws its randomness (seed masks, dropout) from its own seed, so a run
  // that took its pose autoencoder from another run trains exactly like one that made it.
  if (stage == TrainingStage::Gan && position_.epoch == 0 && position_.batch == 0)
    torch::manual_seed(config_.training.seed + 1);
  for (; position_.epoch < epochs; ++position_.epoch, position_.batch = 0) {
    retrieval_ = RetrievalStats{};
    const auto order = epoch_order(data_->size(Split::Train), config_.training.seed, stage, position_.epoch);
    for (; position_.batch < batches_per_epoch_; ++position_.batch, ++position_.step)
      if (!train_batch(stage, epochs, order)) return false;
    end_of_epoch(stage, epochs);
  }
  return true;
}

// ---- one batch ------------------------------------------------------------------------------

bool TrainingRun::train_batch(TrainingStage stage, int64_t epochs, const std::vector<int64_t>& order) {
  const auto& t = config_.training;
  const auto first = order.begin() + position_.batch * batch_size_;
  const std::vector<int64_t> rows(first, first + batch_size_);
  if (group_) group_->take_collective_seconds();  // the last epoch's checks are not this step's
  SegmentBatch batch = make_segment_batch(*data_, Split::Train, rows, config_.generator.seed_frames);
  const std::string where = std::string(stage_name(stage)) + " epoch " + std::to_string(position_.epoch) + " batch " +
                            std::to_string(position_.batch);
  nlohmann::json line = {{"stage", stage_name(stage)}, {"epoch", position_.epoch}, {"batch", position_.batch},
                         {"step", position_.step}};
  if (stage == TrainingStage::Gan) {
    // The step's random draws cover the global batch on every rank (the generators are
    // in step), so each rank's rows get the numbers one process would give them.
    batch.inputs.seed_mask = torch::bernoulli(torch::full({batch_size_}, 1.0 - t.no_seed_probability));
    if (!network_->baseline())
      batch.inputs.log_mel = swap_word_audio(batch.inputs.log_mel, batch.inputs.word_tokens, t.word_audio_swap);
    if (gesture_memory_) batch.inputs.gesture_track = gesture_memory_->tracks(Split::Train, rows, &config_.gesture_memory);
  }
  if (group_) batch = rows_of(batch, shard_begin_, shard_size_);
  if (device_ != torch::kCPU) batch = on_device(std::move(batch), device_);
  const bool stop_requested = stage == TrainingStage::PoseAutoencoder ? pose_autoencoder_step(batch, line, where)
                                                                      : gan_step(batch, line, where);
  if (group_) line["collective_seconds"] = group_->take_collective_seconds();  // this step's, by kind
  log_line(line);
  result_.segments_trained += batch_size_;
  progress_->batch_done(stage_name(stage), position_.epoch, epochs, position_.batch, batches_per_epoch_, batch_size_,
                        line.contains("l1") ? line["l1"] : line["loss_pose_ae"]);
  if (stop_requested) stop(stage);
  return !stop_requested;
}

bool TrainingRun::pose_autoencoder_step(const SegmentBatch& batch, nlohmann::json& line, const std::string& where) {
  auto& autoencoder = network_->pose_autoencoder();
  autoencoder->train();
  auto reconstruction = autoencoder->forward(batch.poses);
  auto loss = PoseAutoencoderImpl::reconstruction_loss(reconstruction, batch.poses, config_.training.velocity_weight);
  bool stop = false;
  const double loss_value = global_means_and_stop({loss.item<double>()}, stop)[0];
  check_finite(loss_value, "the pose autoencoder loss", where);
  descend(optimisers_->pose_autoencoder, loss);
  line["loss_pose_ae"] = loss_value;
  return stop;
}

bool TrainingRun::gan_step(SegmentBatch& batch, nlohmann::json& line, const std::string& where) {
  const auto& t = config_.training;
  network_->train();
  network_->pose_autoencoder()->eval();
  GeneratorStep g = generator_step(network_, batch, t, retrieval_);
  // One discriminator step for every family that has one (the memory GAN, Trimodal).
  if (network_->discriminator() && position_.epoch >= t.adversarial_start_epoch && t.adversarial_weight > 0)
    discriminator_step(batch, g, line, where);
  bool stop = false;
  const torch::Tensor loss_g = generator_loss(g, batch, line, where, stop);
  descend(optimisers_->generator, loss_g);
  // The memory changes only now, after the generator read it for this step.
  if (g.lookup) write_memory_of(g, batch, line);
  return stop;
}

void TrainingRun::discriminator_step(const SegmentBatch& batch, GeneratorStep& g, nlohmann::json& line,
                                     const std::string& where) {
  const auto& t = config_.training;
  auto& discriminator = network_->discriminator();
  // The generated poses pass through the discriminator first, then the real ones: the order in
  // which GCC evaluated the two operands of `real + fake` when that was one expression, and the
  // order its batch norms' running statistics (and tests/fixtures/trainer_fingerprints.json)
  // depend on. Spelled out, it no longer rests on the compiler.
  const auto loss_fake = adversarial_target_loss(discriminator->forward(g.poses.detach()), false, t.adversarial_loss);
  const auto loss_real = adversarial_target_loss(discriminator->forward(batch.poses), true, t.adversarial_loss);
  auto loss_d = loss_real + loss_fake;
  const double loss_d_value = global_means({loss_d.item<double>()})[0];
  check_finite(loss_d_value, "the discriminator loss", where);
  descend(*optimisers_->discriminator, loss_d);
  line["loss_d"] = loss_d_value;
  g.losses.push_back({"adv_g", adversarial_target_loss(discriminator->forward(g.poses), true, t.adversarial_loss),
                      t.adversarial_weight});
}

torch::Tensor TrainingRun::generator_loss(const GeneratorStep& g, const SegmentBatch& batch, nlohmann::json& line,
                                          const std::string& where, bool& stop) {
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
  values = global_means_and_stop(values, stop);
  for (size_t i = 0; i < names.size(); ++i) line[names[i]] = values[i];
  check_finite(values.back(), "the generator loss", where);
  return loss_g;
}

void TrainingRun::write_memory_of(const GeneratorStep& g, const SegmentBatch& batch, nlohmann::json& line) {
  const auto updates = write_memory(*network_->dictionary(), group_.get(), g.lookup->query, g.target_value,
                                    {batch.segment, batch.clip, batch.inputs.word_tokens});
  retrieval_.add_updates(updates);
  int64_t positives = 0;
  for (const auto& u : updates) positives += u.positive;
  line["dictionary_positive"] = positives;
}

void TrainingRun::descend(torch::optim::Adam& optimiser, const torch::Tensor& loss) {
  optimiser.zero_grad();
  loss.backward();
  if (group_) group_->average_gradients(optimiser.param_groups().at(0).params());
  optimiser.step();
}

std::vector<double> TrainingRun::global_means(std::vector<double> values) {
  // The logged losses are means over the ranks: the global batch's, as one process logs them.
  return group_ ? group_->mean_over_ranks(values) : values;
}

std::vector<double> TrainingRun::global_means_and_stop(std::vector<double> values, bool& stop) {
  // A stop request (Ctrl-C) travels with the step's last losses, so one reaching any rank
  // stops them all after this batch.
  values.push_back(options_.should_stop && options_.should_stop() ? 1.0 : 0.0);
  values = global_means(values);
  stop = values.back() > 0;
  values.pop_back();
  return values;
}

void TrainingRun::stop(TrainingStage stage) {
  // The checkpoint's position is the next batch, so --resume neither repeats nor skips one.
  ++position_.batch, ++position_.step;
  if (position_.batch == batches_per_epoch_) ++position_.epoch, position_.batch = 0;
  save_checkpoint();
  log_line({{"event", "stopped"}, {"stage", stage_name(stage)}, {"epoch", position_.epoch},
            {"batch", position_.batch}});
}

// ---- the end of an epoch ----------------------------------------------------------------------

void TrainingRun::end_of_epoch(TrainingStage stage, int64_t epochs) {
  const auto& t = config_.training;
  log_line(validate(stage));
  progress_->validation(stage_name(stage), position_.epoch, result_.validation_l1, result_.mean_pose_l1);
  // The checkpoint records the next epoch; the caller's loop moves position_ on itself.
  const int64_t finished_epoch = position_.epoch;
  position_.epoch += 1, position_.batch = 0;
  if (stage == TrainingStage::PoseAutoencoder && position_.epoch == epochs) position_.pose_ae_done = true;
  if (stage == TrainingStage::Gan && finished_epoch >= t.gan_epochs - t.average_last_epochs && t.average_last_epochs > 0)
    average_.add(network_);
  save_checkpoint();
  if (stage == TrainingStage::Gan) save_model();
  position_.epoch = finished_epoch;
}

nlohmann::json TrainingRun::validate(TrainingStage stage) {
  auto& dictionary = network_->dictionary();
  nlohmann::json line = {{"event", "validation"}, {"stage", stage_name(stage)}, {"epoch", position_.epoch},
                         {"mean_pose_l1", result_.mean_pose_l1}};
  if (group_) {
    line["ranks"] = check_ranks_agree(*group_, network_, std::string("after ") + stage_name(stage) + " epoch " +
                                                             std::to_string(position_.epoch));
    if (dictionary) sum_lookup_counts_over_ranks(*group_, retrieval_);
  }
  const int64_t batch_size = config_.training.batch_size;
  if (!writes_run_) {
    // Rank 0 validates alone; the others wait for it.
    group_->wait_for_every_rank("rank 0's validation", std::chrono::hours(24));
  } else if (stage == TrainingStage::PoseAutoencoder) {
    result_.validation_l1 = validate_pose_autoencoder(network_, *data_, validation_split_, batch_size, line);
  } else {
    result_.validation_l1 = validate_generator(network_, *data_, validation_split_, batch_size, line, gesture_memory_.get());
    if (dictionary) line["retrieval"] = retrieval_json(retrieval_, *dictionary);
  }
  if (group_) share_rank_zero_validation();
  check_finite(result_.validation_l1, "the validation L1",
               std::string(stage_name(stage)) + " epoch " + std::to_string(position_.epoch));
  return line;
}

void TrainingRun::share_rank_zero_validation() {
  // Every rank takes rank 0's random generator state (validation may draw) and validation L1.
  if (writes_run_) group_->wait_for_every_rank("rank 0's validation", std::chrono::hours(24));
  set_torch_rng_state(group_->gather_rows(torch_rng_state().unsqueeze(0))[0]);
  torch::Tensor l1 = torch::tensor({writes_run_ ? result_.validation_l1 : 0.0}, torch::kFloat64);
  group_->sum_in_place(l1);
  result_.validation_l1 = l1.item<double>();
}

// ---- the run folder -------------------------------------------------------------------------

void TrainingRun::write_network_file(const std::filesystem::path& path, bool with_training_state) {
  if (!writes_run_) return;
  CheckpointExtras extras;
  extras.provenance = options_.provenance;
  extras.training_state = {{"stage", stage_name(position_.stage)}, {"epoch", position_.epoch},
                           {"batch", position_.batch},             {"step", position_.step},
                           {"pose_ae_done", position_.pose_ae_done}, {"averaged_epochs", average_.epochs()}};
  if (with_training_state) {
    average_.put(extras.training_tensors);
    optimisers_->put(extras.training_tensors);
    extras.training_tensors["training.torch_rng"] = torch_rng_state();
  } else {
    extras.inference_tensors = inference_tables(config_);
  }
  gesturegen::save_checkpoint(path, network_, extras);
}

void TrainingRun::save_model() {
  result_.model = model_path_;
  if (!writes_run_) return;
  if (average_.epochs() > 0)
    average_.with_average(network_, [&] { write_network_file(model_path_, false); });
  else
    write_network_file(model_path_, false);
}

void TrainingRun::log_line(const nlohmann::json& line) {
  if (!writes_run_) return;
  log_ << line.dump() << "\n";
  log_.flush();
}

}  // namespace gesturegen
