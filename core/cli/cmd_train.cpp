// gesturegen train: the memory-network generator from a dataset (docs/model.md).
#include <atomic>
#include <chrono>
#include <csignal>
#include <ctime>
#include <iostream>

#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/exit_codes.h"
#include "core/common/input_error.h"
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
    int threads = 0;
    std::string init_audio_encoder, init_pose_autoencoder;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "train",
      "Train the memory-network generator: the pose autoencoder first, then the GAN with the dictionary.\n"
      "Writes RUN/config.json, RUN/log.jsonl (every loss), RUN/checkpoint.safetensors (for --resume)\n"
      "and RUN/model.safetensors (for generate). Ctrl-C saves a checkpoint and exits; --resume continues it.");
  sub->add_option("--config", options->config, "Model config JSON (assets/configs/*.json)")->required();
  sub->add_option("--data", options->data, "Dataset folder (gesturegen dataset build)")->required();
  sub->add_option("--out", options->out, "Run folder to write")->required();
  sub->add_flag("--resume", options->resume, "Continue from RUN/checkpoint.safetensors exactly where it stopped");
  sub->add_option("--threads", options->threads, "CPU threads for libtorch (default: libtorch's choice)");
  sub->add_option("--stage", options->stage, "pose-ae, gan (needs a finished pose-ae in RUN) or all")
      ->check(CLI::IsMember({"pose-ae", "gan", "all"}));
  sub->add_option("--init-audio-encoder", options->init_audio_encoder,
                  "Start the audio encoder from pretrained weights (safetensors: a model.safetensors with the same\n"
                  "backbone sizes, or the encoder's tensors alone); ignored by --resume");
  sub->add_option("--init-pose-autoencoder", options->init_pose_autoencoder,
                  "Take the pose autoencoder from this model file (one trained on the same data: the autoencoder is\n"
                  "the same network for every system) and skip the pose-ae stage; ignored by --resume");
#if defined(GESTUREGEN_HAVE_MODEL)
  sub->callback([options] {
    const ModelConfig config = networks().read_model_config(options->config);
    const auto data = Dataset::open(options->data);
    TrainOptions train;
    train.run_dir = options->out;
    train.resume = options->resume;
    train.threads = options->threads;
    train.init_audio_encoder = options->init_audio_encoder;
    train.init_pose_autoencoder = options->init_pose_autoencoder;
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
