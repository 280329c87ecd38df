// bench end_to_end: `gesturegen generate` on 60 s of speech in a child process, process start to
// clip on disk, and the real-time factor (speech seconds per wall second), with the model a
// plain `generate` would use.
#include "core/bench/bench_harness.h"
#include "core/bench/benchmark_list.h"
#include "core/generate/clip_generation.h"

namespace gesturegen {

nlohmann::json bench_end_to_end(const BenchOptions& options) {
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
  return {{"end_to_end",
           {{"speech_s", kSpeechSeconds}, {"wall_s", wall}, {"real_time_factor", kSpeechSeconds / wall}, {"model", model}}}};
}

}  // namespace gesturegen
