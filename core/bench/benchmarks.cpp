#include "core/bench/benchmarks.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <thread>

#include <unistd.h>

#include <torch/torch.h>

#include "core/audio/audio_io.h"
#include "core/bench/flop_counter.h"
#include "core/model/compute_device.h"
#include "core/bench/speech_words.h"
#include "core/data/dataset.h"
#include "core/common/atomic_file.h"
#include "core/common/child_process.h"
#include "core/data/clip.h"
#include "core/generate/clip_generation.h"
#include "core/generate/long_form_generation.h"
#include "core/skeleton/normalisation.h"
#include "core/model_files/checkpoint.h"
#include "core/model/gesture_network.h"
#include "core/data/synthetic_sentences.h"
#include "core/text/text_featuriser.h"
#include "core/model_inputs/text_featuriser_choice.h"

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

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  return values[values.size() / 2];
}

// Two ways of doing one job, timed in alternation (a, b, a, b, …) after one warm-up call of
// each, for at least 5 rounds and min_seconds: both see the same state of the machine, so a
// load that comes and goes (another process, the CPU's clock) moves both alike. Medians per
// call, and the median of the rounds' a/b ratios.
struct PairedSeconds {
  double a_s, b_s, ratio;
  int rounds;
};
PairedSeconds paired_seconds_per_call(const std::function<void()>& a, const std::function<void()>& b,
                                      double min_seconds) {
  a();
  b();
  std::vector<double> a_s, b_s, ratios;
  const auto start = Clock::now();
  do {
    auto t = Clock::now();
    a();
    a_s.push_back(seconds_since(t));
    t = Clock::now();
    b();
    b_s.push_back(seconds_since(t));
    ratios.push_back(a_s.back() / b_s.back());
  } while (a_s.size() < 5 || seconds_since(start) < min_seconds);
  return {median(a_s), median(b_s), median(ratios), int(a_s.size())};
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
  const torch::Device device = compute_device(options.device);
  report["generator_device"] = options.device;
  for (const char* preset : {"unet-dynamic", "ast-dynamic", "mixed-dynamic"}) {
    const ModelConfig config = read_model_config(std::filesystem::path(GESTUREGEN_SOURCE_DIR) / "assets" / "configs" /
                                                 (std::string(preset) + ".json"));
    GestureNetwork network(config);
    network->eval();
    network->to(device);
    torch::NoGradGuard no_grad;
    const std::string backbone = to_string(config.generator.backbone);
    report["generator_parameters"][backbone] = network->parameter_counts()["generator_total"];
    for (int64_t batch : {int64_t(1), int64_t(64)}) {
      const SegmentInputs in = with_each_tensor(random_inputs(batch, config.generator.seed_frames),
                                                [&](const torch::Tensor& t) { return t.to(device); });
      double flops = 0;
      {
        FlopCounter counter;
        network->generate(in);
        flops = counter.flops();
      }
      const double s = seconds_per_call([&] {
        network->generate(in);
        if (device.is_cuda()) torch::cuda::synchronize();  // CUDA calls return before the work is done
      }, options.min_seconds);
      const std::string key = std::to_string(batch);
      report["segments_per_s"][backbone][key] = double(batch) / s;
      report["generator_gflop_per_s"][backbone][key] = flops / s / 1e9;
      report["generator_gflop_per_segment"][backbone] = flops / double(batch) / 1e9;
      say(options, std::string(preset) + " batch " + key + ": " + std::to_string(double(batch) / s) + " segments/s, " +
                       std::to_string(flops / s / 1e9) + " GFLOP/s");
    }
  }
}

// Recall@k and first-neighbour agreement of the index against exact search. The first
// neighbour agrees when the index names the exact search's slot, or a slot whose key is as similar
// to the query within float rounding (kTieCosine): speech repeats itself, so a memory holds keys
// equal to the last bit or to a few ulps (the same words through other batches), and which of
// them exact search returns first depends on its block and summation order, no better a choice.
// first_slot_agreement counts the slot alone.
constexpr double kTieCosine = 1e-6;
struct IndexQuality {
  double recall_at_k = 0, first_neighbour_agreement = 0, first_slot_agreement = 0;
};
IndexQuality index_quality(DictionaryNetworkImpl& dictionary, const torch::Tensor& unit_queries, int64_t k) {
  const auto [exact, exact_cosines] = dictionary.exact_nearest(unit_queries, k);
  const auto indexed = dictionary.index().search(unit_queries, k).first;
  // A slot of the exact top k counts as found when it is anywhere in the index's top k.
  const auto found = exact.unsqueeze(2).eq(indexed.unsqueeze(1)).any(2);
  const auto same_slot = exact.select(1, 0).eq(indexed.select(1, 0));
  const auto index_first_cosine = (unit_queries * dictionary.keys().index_select(0, indexed.select(1, 0))).sum(1);
  const auto tie = (exact_cosines.select(1, 0) - index_first_cosine).le(kTieCosine);
  IndexQuality quality;
  quality.recall_at_k = found.to(torch::kFloat64).mean().item<double>();
  quality.first_slot_agreement = same_slot.to(torch::kFloat64).mean().item<double>();
  quality.first_neighbour_agreement = same_slot.logical_or(tie).to(torch::kFloat64).mean().item<double>();
  return quality;
}

// lookup[slots]: the dictionary read (query encoder, k-NN, value gather) per query, exact and
// through the ANN index, at batch 1 and 64; the index's build time, memory and quality.
nlohmann::json lookup_speed(const BenchOptions& options) {
  nlohmann::json out;
  std::vector<int64_t> sizes = {10'000, 199'384, 1'000'000};
  if (options.skip_million_lookup) sizes.pop_back();
  if (options.quick) sizes = {10'000};
  const DictionaryConfig defaults;
  for (int64_t slots : sizes) {
    DictionaryConfig config = defaults;
    config.memory_size = slots;
    DictionaryNetwork dictionary(config, kTextFeatureDims, 32);
    dictionary->eval();
    torch::NoGradGuard no_grad;
    fill_with_speech_keys(*dictionary, 1);
    // Queries: the text of new speech's units (another stream, the generation stride).
    const int64_t query_count = options.quick ? 200 : 2000;
    const torch::Tensor text = speech_text_features(query_count, 30, 1'000'003);
    auto text_batch = [&](int64_t batch, int64_t call) { return text.narrow(0, (call * batch) % (query_count - batch + 1), batch); };
    nlohmann::json entry;
    DictionaryIndex& index = dictionary->index();
    index.set_mode(DictionaryIndexMode::Exact);
    for (int64_t batch : {int64_t(1), int64_t(64)}) {
      int64_t call = 0;
      const double s = seconds_per_call([&] { (void)dictionary->lookup(text_batch(batch, call++)); }, options.min_seconds);
      entry["exact_ms_per_query"][std::to_string(batch)] = s / double(batch) * 1e3;
    }
    entry["ms_per_query"] = entry["exact_ms_per_query"];  // the key of earlier reports: exact search
    index.set_mode(DictionaryIndexMode::Indexed);
    index.build(dictionary->keys());
    entry["index_build_s"] = index.last_build_seconds();
    entry["index_bytes"] = index.memory_bytes();
    for (int64_t batch : {int64_t(1), int64_t(64)}) {
      int64_t call = 0;
      const double s = seconds_per_call([&] { (void)dictionary->lookup(text_batch(batch, call++)); }, options.min_seconds);
      entry["indexed_ms_per_query"][std::to_string(batch)] = s / double(batch) * 1e3;
    }
    const auto queries = dictionary->lookup(text).query;
    const IndexQuality quality = index_quality(*dictionary, queries, config.top_k);
    entry["recall_at_k"] = quality.recall_at_k;
    entry["first_neighbour_agreement"] = quality.first_neighbour_agreement;
    entry["first_slot_agreement"] = quality.first_slot_agreement;
    entry["quality_queries"] = queries.size(0);
    entry["first_neighbour_tie_cosine"] = kTieCosine;
    // The search breadth trades speed for agreement with exact search: each ef on the same graph.
    const int64_t chosen_candidates = index.settings().search_candidates;
    for (int64_t candidates : {int64_t(64), int64_t(128), int64_t(256), int64_t(512), int64_t(1024)}) {
      index.set_search_candidates(candidates);
      int64_t call = 0;
      const double s = seconds_per_call([&] { (void)dictionary->lookup(text_batch(1, call++)); }, options.min_seconds);
      const IndexQuality at = index_quality(*dictionary, queries, config.top_k);
      entry["search_candidates_sweep"][std::to_string(candidates)] = {
          {"indexed_ms_per_query", s * 1e3}, {"recall_at_k", at.recall_at_k},
          {"first_neighbour_agreement", at.first_neighbour_agreement}, {"first_slot_agreement", at.first_slot_agreement}};
      say(options, "  ef " + std::to_string(candidates) + ": " + std::to_string(s * 1e3) + " ms per query at batch 1, recall " +
                       std::to_string(at.recall_at_k) + ", first neighbour " + std::to_string(at.first_neighbour_agreement));
    }
    index.set_search_candidates(chosen_candidates);
    say(options, "lookup " + std::to_string(slots) + " slots, ms per query at batch 1 / 64: exact " +
                     entry["exact_ms_per_query"]["1"].dump() + " / " + entry["exact_ms_per_query"]["64"].dump() +
                     ", indexed " + entry["indexed_ms_per_query"]["1"].dump() + " / " +
                     entry["indexed_ms_per_query"]["64"].dump() + "; recall@" + std::to_string(config.top_k) + " " +
                     std::to_string(quality.recall_at_k) + ", first neighbour " +
                     std::to_string(quality.first_neighbour_agreement) + ", build " +
                     std::to_string(index.last_build_seconds()) + " s");
    entry["slots"] = slots;
    entry["top_k"] = config.top_k;
    entry["key_dims"] = config.key_dims;
    const DictionaryIndexSettings& settings = index.settings();
    entry["memory"] = "speech-like text: query-encoder keys of 34-frame word windows (core/bench/speech_words.h)";
    entry["index"] = {{"library", "hnswlib"}, {"graph_degree", settings.graph_degree},
                      {"build_candidates", settings.build_candidates}, {"search_candidates", settings.search_candidates}};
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

// Runs `args` as a child process (core/common/child_process.h), its stdout into `stdout_path`
// (empty: discarded, so it never mixes into `bench --json`; its stderr stays ours); returns the
// wall seconds from start to exit. Throws when the child fails.
double run_child(const std::vector<std::string>& args, const std::filesystem::path& stdout_path = {}) {
  ChildProcessOptions process;
  process.stdout_to = stdout_path.empty() ? ChildOutput::discard() : ChildOutput::to_file(stdout_path);
  const auto start = Clock::now();
  const ChildResult result = run_child_process(args, process);
  const double wall = seconds_since(start);
  if (!result.succeeded())
    throw std::runtime_error("bench: the child process `" + args[0] + " " + (args.size() > 1 ? args[1] : "") +
                             " …` " + result.describe());
  return wall;
}

std::filesystem::path scratch_folder() {
  const auto folder = std::filesystem::temp_directory_path() / ("gesturegen-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(folder);
  return folder;
}

nlohmann::json end_to_end(const BenchOptions& options) {
  constexpr double kSpeechSeconds = 60.0;
  const auto folder = scratch_folder();
  const auto wav = folder / "speech.wav", clip = folder / "speech.clip.json";
  write_wav(wav, speech_like_signal(kSpeechSeconds));
  const std::string model = (options.model.empty() ? default_model_path() : options.model).string();
  double wall = 0;
  try {
    // --no-transcribe: the signal only sounds like speech, and recognising its "words" (which
    // `generate` does for a WAV without a transcript, docs/transcription.md) is not generation.
    wall = run_child({options.executable.string(), "generate", "--model", model, "--audio", wav.string(), "--out",
                      clip.string(), "--no-transcribe"});
  } catch (...) {
    std::filesystem::remove_all(folder);
    throw;
  }
  std::filesystem::remove_all(folder);
  say(options, "end to end: 60 s of speech in " + std::to_string(wall) + " s (" + std::to_string(kSpeechSeconds / wall) +
                   "× real time)");
  return {{"speech_s", kSpeechSeconds}, {"wall_s", wall}, {"real_time_factor", kSpeechSeconds / wall}, {"model", model}};
}

// startup: what a subcommand that needs no network costs from process start to exit (`metrics`
// on two short clips, and `--help`), beside what opening the networks library — libtorch's load
// and initialisation — costs inside a fresh process (`bench --load-networks-only` times its own
// networks() call). Medians of 5 runs each.
nlohmann::json startup(const BenchOptions& options) {
  constexpr int kRuns = 5;
  const auto folder = scratch_folder();
  const auto clip = folder / "still.clip.json", probe = folder / "probe.txt";
  Clip still;
  still.fps = 15.0;
  still.frame = CoordinateFrame::Dataset;
  still.dir_vecs = add_mean_pose(PoseSequence::Zero(45, ted10::kPoseDims));
  write_clip(clip, still);
  const std::string exe = options.executable.string();
  std::vector<double> metrics, help, load, load_process;
  try {
    for (int run = 0; run < kRuns; ++run) {
      metrics.push_back(run_child({exe, "metrics", "--generated", clip.string(), "--reference", clip.string(), "--json"},
                                  folder / "metrics.json"));
      help.push_back(run_child({exe, "--help"}, folder / "help.txt"));
      load_process.push_back(run_child({exe, "bench", "--load-networks-only"}, probe));
      load.push_back(std::stod(read_whole_file(probe)));
    }
  } catch (...) {
    std::filesystem::remove_all(folder);
    throw;
  }
  std::filesystem::remove_all(folder);
  nlohmann::json out = {{"torch_free_subcommand_s", median(metrics)}, {"help_s", median(help)},
                        {"libtorch_load_s", median(load)}, {"networks_process_s", median(load_process)},
                        {"runs", kRuns}};
  say(options, "startup: `gesturegen metrics` " + std::to_string(median(metrics)) + " s, `--help` " +
                   std::to_string(median(help)) + " s; opening the networks library (libtorch) " +
                   std::to_string(median(load)) + " s");
  return out;
}

// long_form: in-process generation of 60 s of speech with the end-to-end model, warm, through
// the sequential schedule (every unit through the whole network and its text featuriser, one
// after another) and the batched one (long_form_generation.h); identical = the two clips agree to
// kScheduleTolerance (float32 rounding of batched kernels), bitwise = bit for bit. The top-level
// numbers are for speech with a timed transcript (speech_transcript: the words a user's
// transcript gives the dictionary); `without_transcript` repeats them for audio alone. The two
// schedules are timed in alternation (paired_seconds_per_call): sequential_s and batched_s are
// medians per call, speedup the median of the rounds' ratios.
nlohmann::json long_form(const BenchOptions& options) {
  constexpr double kSpeechSeconds = 60.0;
  const std::filesystem::path model = options.model.empty() ? default_model_path() : options.model;
  LoadedCheckpoint loaded = load_checkpoint(model);
  const TextFeaturiser& featuriser = text_featuriser_for(loaded.network);
  // Both schedules on one input; with a transcript (what a user gives the dictionary) and without.
  auto compare = [&](const GenerationInput& input, const std::string& what) {
    PoseSequence sequential, batched;
    const PairedSeconds timing = paired_seconds_per_call(
        [&] { sequential = generate_gestures(loaded.network, input, featuriser, UnitSchedule::Sequential); },
        [&] { batched = generate_gestures(loaded.network, input, featuriser, UnitSchedule::Batched); },
        options.min_seconds);
    const bool same_length = sequential.rows() == batched.rows();
    const bool bitwise = same_length && std::memcmp(sequential.data(), batched.data(), sizeof(float) * sequential.size()) == 0;
    const double max_difference = same_length ? double((sequential - batched).cwiseAbs().maxCoeff()) : -1.0;
    const bool identical = same_length && max_difference <= kScheduleTolerance;
    say(options, "long form, 60 s of speech " + what + " in process: sequential " + std::to_string(timing.a_s) +
                     " s, batched " + std::to_string(timing.b_s) + " s (" + std::to_string(timing.ratio) + "× over " +
                     std::to_string(timing.rounds) + " rounds), " +
                     (identical ? "identical" : "NOT identical") + " (max difference " + std::to_string(max_difference) + ")");
    return nlohmann::json{{"sequential_s", timing.a_s}, {"batched_s", timing.b_s}, {"speedup", timing.ratio},
                          {"rounds", timing.rounds}, {"identical", identical},
                          {"bitwise", bitwise}, {"max_abs_difference", max_difference}, {"frames", batched.rows()}};
  };
  GenerationInput input;
  input.samples = speech_like_signal(kSpeechSeconds).samples;
  nlohmann::json without_words = compare(input, "without a transcript");
  input.words = speech_transcript(kSpeechSeconds, 17);
  nlohmann::json report = compare(input, "with a transcript");
  report["speech_s"] = kSpeechSeconds;
  report["words"] = input.words.size();
  report["tolerance"] = kScheduleTolerance;
  report["model"] = model.string();
  report["without_transcript"] = std::move(without_words);
  return report;
}

}  // namespace

nlohmann::json run_benchmarks(const BenchOptions& options) {
  auto runs = [&](const std::string& section) {
    const auto& only = options.only;
    return only.empty() || std::find(only.begin(), only.end(), section) != only.end() ||
           (section == "generator" && std::find(only.begin(), only.end(), "text_features") != only.end());
  };
  nlohmann::json report;
  report["machine"] = {{"hardware_threads", std::thread::hardware_concurrency()},
                       {"torch_threads", torch::get_num_threads()}};
  if (runs("gemm")) report["gemm"] = gemm(options);
  if (runs("generator")) generator_speed(options, report);
  if (runs("startup")) report["startup"] = startup(options);
  if (runs("lookup")) {
    report["lookup"] = lookup_speed(options);
    if (options.skip_million_lookup && !options.quick) report["lookup_skipped"] = {"1000000"};
  }
  if (runs("long_form")) report["long_form"] = long_form(options);
  if (runs("text_features")) report["text_features"] = text_feature_speed(options, report);
  if (runs("end_to_end")) report["end_to_end"] = end_to_end(options);
  return report;
}

}  // namespace gesturegen
