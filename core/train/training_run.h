#pragma once
// One call of train_model (trainer.h) as the named steps it takes. The constructor sets the run
// up: the config as trained (featuriser, sizing), the ranks, the network and its optimisers, and
// where training starts (fresh, --resume, --stage gan, a copied pose autoencoder); it writes
// RUN/config.json and the log's start line. train() then runs the stages:
//
//   run_stage            epochs of batches, each shuffled by (seed, stage, epoch)
//     train_batch        the global batch, its random draws, this rank's rows
//       pose_autoencoder_step              (pose-ae stage)
//       gan_step         generator_step → discriminator_step → generator_loss → write_memory
//       stop             on a stop request: checkpoint, "stopped" line
//     end_of_epoch       validate (rank 0) → log → average the weights → save_checkpoint, save_model
//
// With data-parallel ranks every step is a collective: each rank takes them in the same order,
// and only rank 0 writes the run folder (writes_run_).
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <torch/torch.h>

#include "core/model/batch_shards.h"
#include "core/model/gesture_network.h"
#include "core/train/data_parallel.h"
#include "core/train/dataset_gesture_memory.h"
#include "core/train/gan_losses.h"
#include "core/train/segment_batch.h"
#include "core/train/trainer.h"
#include "core/train/training_optimisers.h"
#include "core/train/training_progress.h"
#include "core/train/weight_average.h"

namespace gesturegen {

class TrainingRun {
 public:
  // Throws what train_model documents for bad input, before any training.
  TrainingRun(const ModelConfig& requested, const Dataset& stored_data, const TrainOptions& options);
  TrainResult train();

 private:
  // Where the run stands: the checkpoint's training_state.
  struct Position {
    TrainingStage stage = TrainingStage::PoseAutoencoder;
    int64_t epoch = 0, batch = 0, step = 0;
    bool pose_ae_done = false;
  };

  // Set-up, in the constructor's order.
  void prepare_config_and_data(const ModelConfig& requested, const Dataset& stored_data);
  void prepare_gesture_memory();  // the entries and every word's candidates (gesture_memory.enabled)
  void join_ranks();
  void build_network();
  void resume_from_checkpoint();  // --resume, or --stage gan after a pose-ae run
  void take_pretrained_parts();   // --init-pose-autoencoder, --init-audio-encoder
  void open_run_folder();

  // Training.
  bool run_stage(TrainingStage stage, int64_t epochs);  // false: stopped
  bool train_batch(TrainingStage stage, int64_t epochs, const std::vector<int64_t>& order);  // false: stopped
  bool pose_autoencoder_step(const SegmentBatch& batch, nlohmann::json& line, const std::string& where);
  bool gan_step(SegmentBatch& batch, nlohmann::json& line, const std::string& where);
  void discriminator_step(const SegmentBatch& batch, GeneratorStep& g, nlohmann::json& line, const std::string& where);
  torch::Tensor generator_loss(const GeneratorStep& g, const SegmentBatch& batch, nlohmann::json& line,
                               const std::string& where, bool& stop);
  void write_memory_of(const GeneratorStep& g, const SegmentBatch& batch, nlohmann::json& line);
  void descend(torch::optim::Adam& optimiser, const torch::Tensor& loss);
  void stop(TrainingStage stage);
  void end_of_epoch(TrainingStage stage, int64_t epochs);
  nlohmann::json validate(TrainingStage stage);
  void share_rank_zero_validation();

  // The run folder (rank 0 only; the other ranks' calls do nothing).
  void write_network_file(const std::filesystem::path& path, bool with_training_state);
  void save_checkpoint() { write_network_file(checkpoint_path_, true); }
  void save_model();  // the averaged weights once the averaging window has begun
  void log_line(const nlohmann::json& line);

  // The ranks' means of this rank's values (the values themselves in one process); the second
  // also carries this rank's stop request and says whether any rank made one.
  std::vector<double> global_means(std::vector<double> values);
  std::vector<double> global_means_and_stop(std::vector<double> values, bool& stop);

  const TrainOptions& options_;
  const std::filesystem::path checkpoint_path_, model_path_;
  ModelConfig config_;
  std::unique_ptr<Dataset> featured_;  // the dataset with this run's text features, when it needed them
  std::unique_ptr<DatasetGestureMemory> gesture_memory_;  // with gesture_memory.enabled
  const Dataset* data_ = nullptr;
  int64_t batch_size_ = 0;             // the global batch
  int64_t batches_per_epoch_ = 0;      // the ragged tail is dropped

  // Data-parallel training: this rank's rows of every global batch are
  // [shard_begin_, shard_begin_ + shard_size_).
  std::unique_ptr<DataParallelGroup> group_;
  int64_t shard_begin_ = 0, shard_size_ = 0;
  std::optional<BatchShardsScope> global_batch_layers_;
  bool writes_run_ = true;
  std::ostream* progress_stream_ = nullptr;  // rank 0's progress

  torch::Device device_ = torch::kCPU;
  GestureNetwork network_{nullptr};
  std::optional<TrainingOptimisers> optimisers_;
  Position position_;
  WeightAverage average_;  // training.average_last_epochs: the GAN stage's last epochs
  std::ofstream log_;

  TrainResult result_;
  Split validation_split_ = Split::Val;
  RetrievalStats retrieval_;  // this epoch's reads and writes (a resumed epoch counts from its resume point)
  std::optional<TrainingProgress> progress_;
};

}  // namespace gesturegen
