// bench generator: each backbone's preset (UNet, AST, Mixed; dynamic memory, initial weights)
// generating 34-frame segments at batch 1 and 64, beside its FLOPs per segment and the GFLOP/s
// it achieves (flop_counter.h), on libtorch and on the torch-free runtime.
#include <torch/torch.h>

#include "core/bench/bench_harness.h"
#include "core/bench/benchmark_list.h"
#include "core/bench/flop_counter.h"
#include "core/generate/network_weights.h"
#include "core/data/dataset.h"
#include "core/model/compute_device.h"
#include "core/model/gesture_network.h"
#include "core/model/model_config.h"
#include "core/runtime/segment_generation.h"
#include "core/text/text_featuriser.h"

namespace gesturegen {

namespace {

SegmentInputs random_inputs(int64_t batch, int64_t seed_frames) {
  SegmentInputs in;
  in.log_mel = torch::rand({batch, kMels, kSegmentMelFrames}) * -80.0;
  in.text_feature = torch::nn::functional::normalize(torch::randn({batch, kTextFeatureDims}),
                                                     torch::nn::functional::NormalizeFuncOptions().dim(1));
  in.word_tokens = torch::randint(1, 8192, {batch, kSegmentFrames}, torch::kInt64);
  in.audio = torch::randn({batch, int64_t(kSegmentAudioSamples)}) * 0.1;
  in.speaker = torch::full({batch}, int64_t(-1), torch::kInt64);
  in.seed = torch::randn({batch, seed_frames, 27}) * 0.1;
  in.seed_mask = torch::ones({batch});
  return in;
}

}  // namespace

GeneratorSpeed generator_speed(const std::string& preset, int64_t batch, const BenchOptions& options) {
  const torch::Device device = compute_device(options.device);
  const ModelConfig config =
      read_model_config(std::filesystem::path(GESTUREGEN_SOURCE_DIR) / "assets" / "configs" / (preset + ".json"));
  GestureNetwork network(config);
  network->eval();
  network->to(device);
  torch::NoGradGuard no_grad;
  const SegmentInputs in = with_each_tensor(random_inputs(batch, config.generator.seed_frames),
                                            [&](const torch::Tensor& t) { return t.to(device); });
  GeneratorSpeed speed;
  speed.backbone = to_string(config.generator.backbone);
  speed.generator_parameters = network->parameter_counts()["generator_total"];
  {
    FlopCounter counter;
    network->generate(in);
    speed.flops_per_call = counter.flops();
  }
  const double s = seconds_per_call([&] {
    network->generate(in);
    if (device.is_cuda()) torch::cuda::synchronize();  // CUDA calls return before the work is done
  }, options.min_seconds);
  speed.segments_per_s = double(batch) / s;
  return speed;
}

// The same preset, weights and inputs on the torch-free runtime (core/runtime), one thread's
// worth of Eigen unless it was built with OpenMP.
double runtime_segments_per_s(const std::string& preset, int64_t batch, const BenchOptions& options) {
  const ModelConfig config =
      read_model_config(std::filesystem::path(GESTUREGEN_SOURCE_DIR) / "assets" / "configs" / (preset + ".json"));
  GestureNetwork network(config);
  const runtime::RuntimeModel model(network_weights(*network, preset), network->config());
  const SegmentInputs in = random_inputs(batch, config.generator.seed_frames);
  runtime::SegmentBatch segments;
  segments.batch = batch;
  const torch::Tensor mel = in.log_mel.transpose(1, 2).contiguous();  // B × 70 × 128: a column per mel frame
  segments.log_mel = {Eigen::Map<const runtime::Matrix>(mel.data_ptr<float>(), kMels, batch * kSegmentMelFrames), batch,
                      kSegmentMelFrames};
  segments.text_feature = Eigen::Map<const runtime::Matrix>(in.text_feature.data_ptr<float>(), kTextFeatureDims, batch);
  segments.word_tokens.assign(in.word_tokens.data_ptr<int64_t>(), in.word_tokens.data_ptr<int64_t>() + batch * kSegmentFrames);
  segments.seed = {Eigen::Map<const runtime::Matrix>(in.seed.data_ptr<float>(), 27, batch * config.generator.seed_frames), batch,
                   config.generator.seed_frames};
  segments.seed_mask = runtime::Vector::Ones(batch);
  const double s = seconds_per_call([&] { runtime::generate_segments(model, segments); }, options.min_seconds);
  return double(batch) / s;
}

// segments_per_s and generator_gflop_per_s per backbone and batch, generator_gflop_per_segment
// and generator_parameters per backbone, generator_device.
nlohmann::json bench_generator(const BenchOptions& options) {
  nlohmann::json part;
  part["generator_device"] = options.device;
  for (const char* preset : {"unet-dynamic", "ast-dynamic", "mixed-dynamic"}) {
    for (int64_t batch : {int64_t(1), int64_t(64)}) {
      const GeneratorSpeed speed = generator_speed(preset, batch, options);
      const std::string& backbone = speed.backbone;
      const double gflop_per_s = speed.flops_per_call * speed.segments_per_s / double(batch) / 1e9;
      const std::string key = std::to_string(batch);
      part["generator_parameters"][backbone] = speed.generator_parameters;
      part["segments_per_s"][backbone][key] = speed.segments_per_s;
      part["generator_gflop_per_s"][backbone][key] = gflop_per_s;
      part["generator_gflop_per_segment"][backbone] = speed.flops_per_call / double(batch) / 1e9;
      say(options, std::string(preset) + " batch " + key + ": " + std::to_string(speed.segments_per_s) +
                       " segments/s, " + std::to_string(gflop_per_s) + " GFLOP/s");
      const double runtime_speed = runtime_segments_per_s(preset, batch, options);
      const double runtime_gflop_per_s = speed.flops_per_call * runtime_speed / double(batch) / 1e9;
      part["runtime_segments_per_s"][backbone][key] = runtime_speed;
      part["runtime_gflop_per_s"][backbone][key] = runtime_gflop_per_s;
      say(options, std::string(preset) + " batch " + key + " on the runtime: " + std::to_string(runtime_speed) +
                       " segments/s, " + std::to_string(runtime_gflop_per_s) + " GFLOP/s");
    }
  }
  return part;
}

}  // namespace gesturegen
