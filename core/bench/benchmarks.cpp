#include "core/bench/benchmarks.h"

#include <chrono>
#include <cmath>
#include <functional>
#include <random>
#include <thread>

#include <sys/wait.h>
#include <unistd.h>

#include <torch/torch.h>

#include "core/audio/audio_io.h"
#include "core/bench/flop_counter.h"
#include "core/data/dataset.h"
#include "core/generate/clip_generation.h"
#include "core/model/gesture_network.h"
#include "core/data/synthetic_sentences.h"
#include "core/text/text_featuriser.h"
#include "core/train/text_featuriser_choice.h"

namespace gesturegen {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// Seconds per call: one warm-up call, then calls until min_seconds have passed (at least 3).
double seconds_per_call(const std::function<void()>& call, double min_seconds) {
  call();
  int calls = 0;
  const auto start = Clock::now();
  do {
    call();
    ++calls;
  } while (calls < 3 || seconds_since(start) < min_seconds);
  return seconds_since(start) / calls;
}

void say(const BenchOptions& options, const std::string& line) {
  if (options.progress) *options.progress << "bench: " << line << "\n" << std::flush;
}

nlohmann::json gemm(const BenchOptions& options) {
  const int64_t n = options.quick ? 512 : 1024;
  const auto a = torch::randn({n, n}), b = torch::randn({n, n});
  const double s = seconds_per_call([&] { (void)torch::mm(a, b); }, options.min_seconds);
  const double gflops = 2.0 * double(n) * double(n) * double(n) / s / 1e9;
  say(options, "GEMM " + std::to_string(n) + "² : " + std::to_string(gflops) + " GFLOP/s");
  return {{"n", n}, {"gflop_per_s", gflops}};
}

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

// Fills report["segments_per_s"], ["generator_gflop_per_s"] (both per backbone and batch),
// ["generator_gflop_per_segment"] and ["generator_parameters"] (per backbone).
void generator_speed(const BenchOptions& options, nlohmann::json& report) {
  for (const char* preset : {"unet-dynamic", "ast-dynamic", "mixed-dynamic"}) {
    const ModelConfig config = read_model_config(std::filesystem::path(GESTUREGEN_SOURCE_DIR) / "assets" / "configs" /
                                                 (std::string(preset) + ".json"));
    GestureNetwork network(config);
    network->eval();
    torch::NoGradGuard no_grad;
    const std::string backbone = to_string(config.generator.backbone);
    report["generator_parameters"][backbone] = network->parameter_counts()["generator_total"];
    for (int64_t batch : {int64_t(1), int64_t(64)}) {
      const SegmentInputs in = random_inputs(batch, config.generator.seed_frames);
      double flops = 0;
      {
        FlopCounter counter;
        network->generate(in);
        flops = counter.flops();
      }
      const double s = seconds_per_call([&] { network->generate(in); }, options.min_seconds);
      const std::string key = std::to_string(batch);
      report["segments_per_s"][backbone][key] = double(batch) / s;
      report["generator_gflop_per_s"][backbone][key] = flops / s / 1e9;
      report["generator_gflop_per_segment"][backbone] = flops / double(batch) / 1e9;
      say(options, std::string(preset) + " batch " + key + ": " + std::to_string(double(batch) / s) + " segments/s, " +
                       std::to_string(flops / s / 1e9) + " GFLOP/s");
    }
  }
}

nlohmann::json lookup_speed(const BenchOptions& options) {
  nlohmann::json out;
  std::vector<int64_t> sizes = {10'000, 199'384, 1'000'000};
  if (options.quick) sizes = {10'000};
  const DictionaryConfig defaults;
  for (int64_t slots : sizes) {
    DictionaryConfig config = defaults;
    config.memory_size = slots;
    DictionaryNetwork dictionary(config, kTextFeatureDims, 32);
    dictionary->eval();
    torch::NoGradGuard no_grad;
    nlohmann::json entry;
    for (int64_t batch : {int64_t(1), int64_t(64)}) {
      const auto queries = torch::randn({batch, kTextFeatureDims});
      const double s = seconds_per_call([&] { (void)dictionary->lookup(queries); }, options.min_seconds);
      entry["ms_per_query"][std::to_string(batch)] = s / double(batch) * 1e3;
    }
    say(options, "lookup " + std::to_string(slots) + " slots: " + entry["ms_per_query"]["1"].dump() + " ms per query (batch 1), " +
                     entry["ms_per_query"]["64"].dump() + " (batch 64)");
    entry["slots"] = slots;
    entry["top_k"] = config.top_k;
    entry["key_dims"] = config.key_dims;
    out[std::to_string(slots)] = entry;
  }
  return out;
}

// The words of `count` 34-frame units as a 2 s stretch of speech has them: one generated
// sentence of the synthetic corpus (5–9 words) per unit, each word held for 4 frames, pads after.
std::vector<std::vector<std::string>> unit_words(int count) {
  SyntheticRandom random(17);
  std::vector<std::vector<std::string>> units;
  for (int u = 0; u < count; ++u) {
    std::vector<std::string> frames;
    for (const SyntheticWord& word : generate_sentence(random).words)
      for (int f = 0; f < 4 && int(frames.size()) < kSegmentFrames; ++f) frames.push_back(word.text);
    frames.resize(kSegmentFrames, "");
    units.push_back(frames);
  }
  return units;
}

// Text featurisation per 2 s unit, hashed and MiniLM, one unit at a time and 64 at once (a
// long clip's units are featurised together), beside the UNet generator's own time per unit.
nlohmann::json text_feature_speed(const BenchOptions& options, const nlohmann::json& report) {
  nlohmann::json out;
  const auto batch = unit_words(64);
  const std::vector<std::vector<std::string>> one = {batch.front()};
  auto measure = [&](const TextFeaturiser& featuriser) {
    nlohmann::json entry;
    entry["ms_per_unit"]["1"] = seconds_per_call([&] { (void)featuriser.featurise_all(one); }, options.min_seconds) * 1e3;
    entry["ms_per_unit"]["64"] =
        seconds_per_call([&] { (void)featuriser.featurise_all(batch); }, options.min_seconds) * 1e3 / double(batch.size());
    say(options, std::string("text features ") + featuriser.name() + ": " + entry["ms_per_unit"]["1"].dump() +
                     " ms per unit (one at a time), " + entry["ms_per_unit"]["64"].dump() + " (64 units at once)");
    return entry;
  };
  out["hashed"] = measure(HashedTextFeaturiser());
  if (const auto weights = find_minilm_weights()) {
    torch::NoGradGuard no_grad;
    out["minilm"] = measure(*text_featuriser_for(TextFeatures::MiniLM, "bench"));
    out["minilm"]["weights"] = weights->string();
  } else {
    out["minilm"] = nullptr;
    say(options, "text features minilm: no MiniLM weights (scripts/setup.sh fetches them); not measured");
  }
  const auto& unet = report["segments_per_s"]["unet"];
  out["unet_generator_ms_per_unit"] = {{"1", 1e3 / unet["1"].get<double>()}, {"64", 1e3 / unet["64"].get<double>()}};
  return out;
}

// 60 s of a speech-like test signal: a voiced buzz (110–180 Hz pitch, harmonics) switched on
// and off at syllable and phrase rates, so the model sees words and pauses.
MonoAudio speech_like_signal(double seconds) {
  MonoAudio audio;
  audio.samples.resize(size_t(seconds * kModelSampleRate));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  double phase = 0, envelope = 0, target = 0;
  for (size_t i = 0; i < audio.samples.size(); ++i) {
    const double t = double(i) / kModelSampleRate;
    if (i % 3200 == 0) target = (std::fmod(t, 4.0) < 3.2 && uniform(rng) < 0.8) ? 1.0 : 0.0;  // 0.2 s syllables, pauses
    envelope += (target - envelope) * 0.002;
    phase += 2 * M_PI * (140 + 40 * std::sin(2 * M_PI * 0.3 * t)) / kModelSampleRate;
    double buzz = 0;
    for (int h = 1; h <= 8; ++h) buzz += std::sin(h * phase) / h;
    audio.samples[i] = float(0.3 * envelope * buzz + 0.002 * (uniform(rng) - 0.5));
  }
  return audio;
}

nlohmann::json end_to_end(const BenchOptions& options) {
  constexpr double kSpeechSeconds = 60.0;
  const auto folder = std::filesystem::temp_directory_path() / ("gesturegen-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  const auto wav = folder / "speech.wav", clip = folder / "speech.clip.json";
  write_wav(wav, speech_like_signal(kSpeechSeconds));
  const std::string model = (options.model.empty() ? default_model_path() : options.model).string();
  std::vector<std::string> args = {options.executable.string(), "generate", "--model", model,
                                   "--audio", wav.string(), "--out", clip.string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const auto start = Clock::now();
  const pid_t child = fork();
  if (child == 0) {
    dup2(STDERR_FILENO, STDOUT_FILENO);  // the child's report must not mix into `bench --json` on stdout
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(child, &status, 0);
  const double wall = seconds_since(start);
  const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0 && std::filesystem::exists(clip);
  std::filesystem::remove_all(folder);
  if (!ok) throw std::runtime_error("bench: the end-to-end run `" + args[0] + " generate …` failed (status " +
                                    std::to_string(status) + ")");
  say(options, "end to end: 60 s of speech in " + std::to_string(wall) + " s (" + std::to_string(kSpeechSeconds / wall) +
                   "× real time)");
  return {{"speech_s", kSpeechSeconds}, {"wall_s", wall}, {"real_time_factor", kSpeechSeconds / wall}, {"model", model}};
}

}  // namespace

nlohmann::json run_benchmarks(const BenchOptions& options) {
  nlohmann::json report;
  report["machine"] = {{"hardware_threads", std::thread::hardware_concurrency()},
                       {"torch_threads", torch::get_num_threads()}};
  report["gemm"] = gemm(options);
  generator_speed(options, report);
  report["lookup"] = lookup_speed(options);
  report["text_features"] = text_feature_speed(options, report);
  report["end_to_end"] = end_to_end(options);
  return report;
}

}  // namespace gesturegen
