#include <cstring>

#include <torch/torch.h>

#include "core/bench/bench_harness.h"
#include "core/bench/benchmark_list.h"
#include "core/bench/speech_words.h"
#include "core/generate/clip_generation.h"
#include "core/generate/long_form_generation.h"
#include "core/model_files/checkpoint.h"
#include "core/runtime/runtime_long_form.h"

namespace gesturegen {

// bench long_form: in-process generation of 60 s of speech with the end-to-end model, warm, through
// the sequential schedule (every unit through the whole network and its text featuriser, one
// after another) and the batched one (long_form_generation.h); identical = the two clips agree to
// kScheduleTolerance (float32 rounding of batched kernels), bitwise = bit for bit. The top-level
// numbers are for speech with a timed transcript (speech_transcript: the words a user's
// transcript gives the dictionary); `without_transcript` repeats them for audio alone. The two
// schedules are timed in alternation (paired_seconds_per_call): sequential_s and batched_s are
// medians per call, speedup the median of the rounds' ratios. `runtime` times the torch-free
// runtime's batched schedule in alternation with libtorch's (libtorch_over_runtime: the median
// ratio, above 1 when the runtime is faster) and gives its largest difference from libtorch's clip.
nlohmann::json bench_long_form(const BenchOptions& options) {
  constexpr double kSpeechSeconds = 60.0;
  const std::filesystem::path model = options.model.empty() ? default_model_path() : options.model;
  LoadedCheckpoint loaded = load_checkpoint(model);
  const TextFeaturiser& featuriser = text_featuriser_for(loaded.network);
  const auto runtime_model = runtime::RuntimeModel::read(model);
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
    // The torch-free runtime's batched schedule on the same model file and input, timed in
    // alternation with libtorch's.
    PoseSequence on_runtime;
    const PairedSeconds runtime_timing = paired_seconds_per_call(
        [&] { batched = generate_gestures(loaded.network, input, featuriser, UnitSchedule::Batched); },
        [&] { on_runtime = runtime::generate_gestures(*runtime_model, input.samples, input.words, featuriser); },
        options.min_seconds);
    const double runtime_difference =
        on_runtime.rows() == batched.rows() ? double((on_runtime - batched).cwiseAbs().maxCoeff()) : -1.0;
    say(options, "long form, 60 s of speech " + what + " on the runtime: " + std::to_string(runtime_timing.b_s) +
                     " s beside libtorch's " + std::to_string(runtime_timing.a_s) + " s (max difference " +
                     std::to_string(runtime_difference) + ")");
    return nlohmann::json{{"sequential_s", timing.a_s}, {"batched_s", timing.b_s}, {"speedup", timing.ratio},
                          {"rounds", timing.rounds}, {"identical", identical},
                          {"bitwise", bitwise}, {"max_abs_difference", max_difference}, {"frames", batched.rows()},
                          {"runtime", {{"runtime_s", runtime_timing.b_s}, {"libtorch_batched_s", runtime_timing.a_s},
                                       {"libtorch_over_runtime", runtime_timing.ratio}, {"rounds", runtime_timing.rounds},
                                       {"max_abs_difference", runtime_difference}}}};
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
  return {{"long_form", report}};
}

}  // namespace gesturegen
