// bench end_to_end: `gesturegen generate` in a child process, process start to clip on disk, with
// the model a plain `generate` would use: 60 s of speech without words (and its real-time factor,
// speech seconds per wall second), and 60 s and 2 s with a timed transcript, as a user with a
// script or a recognised transcript runs it (medians of kTranscriptRuns runs each).
#include "core/bench/bench_harness.h"
#include "core/bench/benchmark_list.h"
#include "core/bench/speech_words.h"
#include "core/generate/clip_generation.h"
#include "core/text/transcript_io.h"

namespace gesturegen {

namespace {

constexpr int kTranscriptRuns = 3;

// `seconds` of the speech-like signal, written once into `folder`.
std::filesystem::path speech_wav(const std::filesystem::path& folder, double seconds) {
  const auto wav = folder / ("speech-" + std::to_string(int(seconds)) + ".wav");
  write_wav(wav, speech_like_signal(seconds));
  return wav;
}

// `generate` on `wav` (`seconds` long) with the speech_transcript of those seconds (seed 17, as
// bench long_form's) as its timed transcript: the median wall time.
double with_transcript(const BenchOptions& options, const std::string& model, const std::filesystem::path& wav,
                       double seconds) {
  auto words = wav, clip = wav;
  words.replace_extension(".words.json");
  clip.replace_extension(".clip.json");
  write_transcript_json(words, speech_transcript(seconds, 17));
  std::vector<double> walls;
  for (int run = 0; run < kTranscriptRuns; ++run)
    walls.push_back(run_child({options.executable.string(), "generate", "--model", model, "--audio", wav.string(),
                               "--transcript", words.string(), "--out", clip.string()}));
  return median(walls);
}

}  // namespace

nlohmann::json bench_end_to_end(const BenchOptions& options) {
  constexpr double kSpeechSeconds = 60.0, kShortSpeechSeconds = 2.0;
  const auto folder = scratch_folder();
  const auto wav = speech_wav(folder, kSpeechSeconds), clip = folder / "speech.clip.json";
  const std::string model = (options.model.empty() ? default_model_path() : options.model).string();
  double wall = 0, long_words = 0, short_words = 0;
  try {
    // --no-transcribe: the signal only sounds like speech, and recognising its "words" (which
    // `generate` does for a WAV without a transcript, docs/transcription.md) is not generation.
    wall = run_child({options.executable.string(), "generate", "--model", model, "--audio", wav.string(), "--out",
                      clip.string(), "--no-transcribe"});
    long_words = with_transcript(options, model, wav, kSpeechSeconds);
    short_words = with_transcript(options, model, speech_wav(folder, kShortSpeechSeconds), kShortSpeechSeconds);
  } catch (...) {
    std::filesystem::remove_all(folder);
    throw;
  }
  std::filesystem::remove_all(folder);
  say(options, "end to end: 60 s of speech in " + std::to_string(wall) + " s (" + std::to_string(kSpeechSeconds / wall) +
                   "× real time); with a timed transcript 60 s in " + std::to_string(long_words) + " s, 2 s in " +
                   std::to_string(short_words) + " s");
  return {{"end_to_end",
           {{"speech_s", kSpeechSeconds},
            {"wall_s", wall},
            {"real_time_factor", kSpeechSeconds / wall},
            {"with_transcript_wall_s", long_words},
            {"short_speech_s", kShortSpeechSeconds},
            {"short_with_transcript_wall_s", short_words},
            {"model", model}}}};
}

}  // namespace gesturegen
