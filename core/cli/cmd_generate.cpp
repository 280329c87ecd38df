// gesturegen generate: a gesture clip from speech audio (and a transcript) or from text.
#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/device_option.h"
#include "core/cli/dictionary_option.h"
#include "core/cli/exit_codes.h"
#include "core/cli/speech_options.h"
#include "core/cli/speech_step.h"
#include "core/data/clip.h"
#include "core/generate/clip_generation.h"

namespace gesturegen::cli {


void add_generate_command(CLI::App& app) {
  struct Options {
    std::string model, out, device = "cpu", dictionary;
    SpeechOptions speech;
    float memory_strength = 1.f;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "generate",
      "Generate co-speech gestures (a ted10 clip, dataset frame, 15 fps) for speech of any length.\n"
      "With --text the built-in voice speaks it and the WAV is written beside the clip (CLIP.wav).\n"
      "Audio whose transcript is plain text (no times) or missing is transcribed first (see gesturegen\n"
      "transcribe): the script is aligned to the speech, or the words are recognised; the timed words are\n"
      "written beside the clip (CLIP.words.json).");
  sub->add_option("--model", options->model, "Model file (model.safetensors from gesturegen train; default: the bundled demo model)");
  add_speech_options(sub, options->speech, "Text to speak with the built-in voice instead of --audio");
  sub->add_option("--out", options->out, "Clip to write (.clip.json)")->required();
  add_generation_device_option(sub, options->device);
  sub->add_option("--memory-strength", options->memory_strength,
                  "How strongly a gesture-memory model follows the gestures it retrieves for the words: 0 (audio only)\n"
                  "to 1 (as trained, the default); other models refuse it")
      ->check(CLI::Range(0.0, 1.0));
  add_dictionary_option(sub, options->dictionary);
  sub->callback([options] {
    // The model and the dictionary first: a bad file is reported before any speech is decoded or
    // transcribed, and before anything is written.
    const SpeechRequest request = speech_request(options->speech);
    check_speech_request(request);
    GenerationSettings settings;
    settings.memory_strength = options->memory_strength;
    settings.dictionary = read_dictionary_option(options->dictionary);
    const std::shared_ptr<GenerationModel> model = open_generation_model(options->model, options->device);
    const std::filesystem::path out = options->out;
    const Speech speech = read_command_speech(request, out, "generate");
    Clip clip = generate_clip(*model, speech, settings);
    save_generated_clip(out, clip, speech);
    print_dictionary_report(clip, "generate");
    fmt::print("{}: {} frames ({:.2f} s) from {}\n", out.string(), clip.frame_count(), clip.duration_s(),
               clip.provenance["model"].get<std::string>());
  });
}

}  // namespace gesturegen::cli
