// gesturegen train: the memory-network generator from a dataset (docs/model.md).
#include <atomic>
#include <chrono>
#include <csignal>
#include <ctime>
#include <cstdlib>
#include <iostream>

#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/device_option.h"
#include "core/cli/exit_codes.h"
#include "core/cli/local_ranks.h"
#include "core/common/input_error.h"
#include "core/common/rank_layout.h"
#include "core/data/dataset.h"
#include "core/model/model_config.h"
#include "core/train/trainer.h"
#include "core/networks/networks_library.h"

namespace gesturegen::cli {

namespace {
std::atomic<bool> g_stop_training{false};
extern "C" void on_train_interrupt(int) { g_stop_training = true; }
}  // namespace

void add_train_command(CLI::App& app) {
  struct Options {
    std::string config, data, out, stage = "all";
    bool resume = false;
    int threads = 0, nproc = 1, rank_timeout = 300;
    std::string init_audio_encoder, init_pose_autoencoder, device = "cpu";

    // This command line for one rank of a --nproc run (--nproc itself left out).
    std::vector<std::string> rank_command_line() const {
      std::vector<std::string> argv = {"train", "--config", config, "--data", data, "--out", out, "--stage", stage,
                                       "--rank-timeout", std::to_string(rank_timeout), "--device", device,
                                       // one libtorch thread per rank unless told otherwise
                                       "--threads", std::to_string(threads > 0 ? threads : 1)};
      if (resume) argv.push_back("--resume");
      if (!init_audio_encoder.empty()) argv.insert(argv.end(), {"--init-audio-encoder", init_audio_encoder});
      if (!init_pose_autoencoder.empty()) argv.insert(argv.end(), {"--init-pose-autoencoder", init_pose_autoencoder});
      return argv;
    }
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "train",
      "Train the memory-network generator: the pose autoencoder first, then the GAN with the dictionary.\n"
      "Writes RUN/config.json, RUN/log.jsonl (every loss), RUN/checkpoint.safetensors (for --resume)\n"
      "and RUN/model.safetensors (for generate). Ctrl-C saves a checkpoint and exits; --resume continues it.\n"
      "Data-parallel (docs/training.md): --nproc N ranks on this machine, or one process per rank started by\n"
      "torchrun-style variables (MASTER_ADDR, MASTER_PORT, WORLD_SIZE, RANK, LOCAL_RANK) or by Slurm's srun.");
  sub->add_option("--config", options->config, "Model config JSON (assets/configs/*.json)")->required();
  sub->add_option("--data", options->data, "Dataset folder (gesturegen dataset build)")->required();
  sub->add_option("--out", options->out, "Run folder to write")->required();
  sub->add_flag("--resume", options->resume, "Continue from RUN/checkpoint.safetensors exactly where it stopped");
  sub->add_option("--threads", options->threads, "CPU threads for libtorch (default: libtorch's choice)");
  sub->add_option("--stage", options->stage, "pose-ae, gan (needs a finished pose-ae in RUN) or all")
      ->check(CLI::IsMember({"pose-ae", "gan", "all"}));
  sub->add_option("--nproc", options->nproc,
                  "Train as N data-parallel ranks on this machine (one libtorch thread each unless --threads);\n"
                  "training.batch_size stays the global batch and must divide by N")
      ->check(CLI::Range(1, 1024));
  sub->add_option("--rank-timeout", options->rank_timeout,
                  "Seconds a rank waits for the others in one exchange before it gives up (default 300)")
      ->check(CLI::Range(1, 86400));
  add_device_option(sub, options->device)->description(
      "Where training runs: cpu (default), cuda or cuda:N (needs a libtorch built with CUDA); with several\n"
      "ranks, cuda means each rank's cuda:LOCAL_RANK");
  sub->add_option("--init-audio-encoder", options->init_audio_encoder,
                  "Start the audio encoder from pretrained weights (safetensors: a model.safetensors with the same\n"
                  "backbone sizes, or the encoder's tensors alone); ignored by --resume");
  sub->add_option("--init-pose-autoencoder", options->init_pose_autoencoder,
                  "Take the pose autoencoder from this model file (one trained on the same data: the autoencoder is\n"
                  "the same network for every system) and skip the pose-ae stage; ignored by --resume");
#if defined(GESTUREGEN_HAVE_MODEL)
  sub->callback([options] {
    const RankLayout ranks = rank_layout_from_environment([](const char* name) { return std::getenv(name); });
    if (options->nproc > 1) {
      if (ranks.distributed())
        throw InputError("arguments", "--nproc",
                         "starts its own ranks, but this process is already rank " + std::to_string(ranks.rank) + " of " +
                             std::to_string(ranks.world) + " (" + ranks.source + "); leave --nproc out");
      throw ExitStatus{run_local_ranks(options->rank_command_line(), options->nproc, options->rank_timeout + 10)};
    }
    const ModelConfig config = networks().read_model_config(options->config);
    const auto data = Dataset::open(options->data);
    TrainOptions train;
    train.run_dir = options->out;
    train.resume = options->resume;
    train.threads = options->threads;
    train.init_audio_encoder = options->init_audio_encoder;
    train.init_pose_autoencoder = options->init_pose_autoencoder;
    train.ranks = ranks;
    train.rank_timeout_seconds = options->rank_timeout;
    train.device = options->device;
    train.stage = options->stage == "pose-ae" ? TrainingStage::PoseAutoencoder
                  : options->stage == "gan"   ? TrainingStage::Gan
                                              : TrainingStage::All;
    train.progress = &std::cerr;
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    train.provenance = {{"config", options->config}, {"data", options->data}, {"started", stamp},
                        {"train_segments", data->size(Split::Train)}, {"gesturegen", GESTUREGEN_VERSION}};
    if (!options->init_audio_encoder.empty()) train.provenance["init_audio_encoder"] = options->init_audio_encoder;
    if (!options->init_pose_autoencoder.empty()) train.provenance["init_pose_autoencoder"] = options->init_pose_autoencoder;
    g_stop_training = false;
    auto previous = std::signal(SIGINT, on_train_interrupt);
    train.should_stop = [] { return g_stop_training.load(); };
    if (ranks.rank == 0)
      fmt::print(stderr, "training {} on {} ({} train / {} val segments) into {}\n", config.name, options->data,
                 data->size(Split::Train), data->size(Split::Val), options->out);
    TrainResult result;
    try {
      result = networks().train_model(config, *data, train);
    } catch (...) {
      std::signal(SIGINT, previous);
      throw;
    }
    std::signal(SIGINT, previous);
    if (ranks.rank != 0) {
      fmt::print(stderr, "rank {} of {}: {} {} segments with the others\n", ranks.rank, ranks.world,
                 result.stopped_early ? "stopped after" : "finished;", result.segments_trained);
      return;
    }
    fmt::print(stderr, "parameters {}\n", result.parameter_counts.dump());
    fmt::print("{} segments in {:.1f} s ({:.1f} segments/s); validation L1 {:.5f} (mean pose {:.5f})\n",
               result.segments_trained, result.seconds,
               result.seconds > 0 ? result.segments_trained / result.seconds : 0.0, result.validation_l1,
               result.mean_pose_l1);
    if (result.stopped_early)
      fmt::print("stopped: {} saved; continue with --resume\n", result.checkpoint.string());
    else if (!result.model.empty())
      fmt::print("model: {}\n", result.model.string());
  });
#else
  sub->callback([] { throw PendingCommand("train", "this gesturegen was built without libtorch; nothing was done"); });
#endif
}

}  // namespace gesturegen::cli
