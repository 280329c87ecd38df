#pragma once
// Training (DESIGN §5, paper §3.4/§4.3), in two stages over a Dataset's train split:
//   pose-ae  the pose autoencoder alone: L1 + velocity L1 (unsupervised), Adam.
//   gan      the pose autoencoder frozen; per batch, in this order:
//              1. Y = pose encoder(y), the dictionary is READ (q, k-NN, V_{n1}),
//              2. ŷ = G(mel, seed = first 4 ground-truth frames, V_{n1}),
//              3. discriminator step on y vs ŷ (log loss or LSGAN),
//              4. generator step on 100·L1 + 10·L_adv + triplet (query encoder only),
//              5. the dictionary is UPDATED with (q, Y) and who wrote them (segment, clip)
//                 — after the generator read it.
//            The read of step 1 ranks the slots written by the batch's own clips last, so a
//            segment never retrieves its own (or an overlapping segment's) motion in any epoch.
//            Each epoch's validation line carries "retrieval": what the reads and writes did.
//            Adam β = (0.5, 0.999) for G and D. Adversarial terms start at
//            training.adversarial_start_epoch.
//            A baseline family (config.family, core/model/baseline.h) trains its module here on
//            its own loss (BaselineImpl::training_step); Trimodal also against the same
//            discriminator, through the same discriminator step, from the same epoch on.
//            Every family's batch lines log each loss term by name, l1 and loss_g.
// Run folder: config.json, log.jsonl (one JSON object per batch and per validation),
// checkpoint.safetensors (everything, for --resume; rewritten atomically after every epoch and
// on a stop request), model.safetensors (the inference model, no training state).
// This header is torch-free so the CLI can include it; segment_batch.h has the tensor helpers,
// training_run.h the steps train_model takes.
// With several ranks (TrainOptions::ranks) every rank reads RUN/checkpoint.safetensors to resume,
// so RUN must be the same folder for all (one machine, or a shared file system).
// Resuming from checkpoint.safetensors continues at the exact batch: shuffles derive from
// (seed, stage, epoch), optimiser moments and both RNG states are restored, so the same seed
// gives the same weights as an uninterrupted run.
#include <atomic>
#include <filesystem>
#include <functional>
#include <ostream>

#include <nlohmann/json.hpp>

#include "core/common/rank_layout.h"
#include "core/data/dataset.h"
#include "core/model/model_config.h"

namespace gesturegen {

enum class TrainingStage { PoseAutoencoder, Gan, All };

struct TrainOptions {
  std::filesystem::path run_dir;
  bool resume = false;
  TrainingStage stage = TrainingStage::All;
  std::ostream* progress = nullptr;            // human-readable progress lines (nullptr: quiet)
  std::function<bool()> should_stop;           // polled after every batch (Ctrl-C, tests)
  nlohmann::json provenance = nlohmann::json::object();  // recorded in checkpoints
  int threads = 0;                             // > 0: torch intra-op threads
  std::filesystem::path init_pose_autoencoder; // non-empty: a fresh run copies its pose autoencoder
                                               // from this model file (pose_autoencoder.* tensors)
                                               // and skips the pose-ae stage
  std::filesystem::path init_audio_encoder;    // non-empty: a fresh run's audio encoder starts
                                               // from these weights (pretrained_start.h)
  // Data-parallel training (data_parallel.h, docs/training.md): this process is ranks.rank of
  // ranks.world. Each rank trains on its contiguous shard of every global batch
  // (training.batch_size, which must divide by the world size); gradients are averaged, batch
  // norm statistics cover the global batch, every rank applies the dictionary updates of the
  // whole batch in the global order, and rank 0 alone writes the run folder. The result equals
  // a one-process run's up to float rounding, whatever the world size.
  RankLayout ranks;
  int rank_timeout_seconds = 300;              // a collective waiting longer than this fails
  std::string device = "cpu";                  // cpu, cuda or cuda:N (compute_device.h)
};

struct TrainResult {
  bool stopped_early = false;         // should_stop() said so; checkpoint.safetensors saved
  int64_t segments_trained = 0;       // in this call
  double seconds = 0;                 // wall time of this call's training batches
  double validation_l1 = -1;          // last validation L1 of the generator (or the pose AE)
  double mean_pose_l1 = -1;           // L1 of always answering the mean pose, same split
  std::filesystem::path checkpoint;   // checkpoint.safetensors
  std::filesystem::path model;        // model.safetensors (after a completed GAN epoch)
  nlohmann::json parameter_counts;    // GestureNetworkImpl::parameter_counts()
};

// Throws InputError for a dataset with an empty train split, a --resume without a checkpoint,
// a checkpoint of another config, or (trimodal) a dataset with more speakers than
// baseline.speaker_count or segments of another audio length; std::runtime_error when a loss becomes NaN/Inf (the last
// good checkpoint is kept).
TrainResult train_model(const ModelConfig& config, const Dataset& data, const TrainOptions& options);

// The config as train_model builds it: "memory_size": "dataset" (kMemorySizedFromDataset)
// becomes one slot per training segment (at least top_k), so every training pair has a slot;
// with generator.word_retrieval_similarity > 0 and no word_vocabulary yet, the words of the
// training segments become the vocabulary (frame_word_features.h, WordRetrieval).
ModelConfig sized_for(const ModelConfig& config, const Dataset& data);

}  // namespace gesturegen
