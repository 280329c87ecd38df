// gesturegen demo: the main job on the bundled defaults — a sentence spoken by the built-in
// voice → gestures from the demo model → the default character → glTF, BVH, WAV and a video.
#include <filesystem>
#include <fstream>

#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/dictionary_option.h"
#include "core/cli/exit_codes.h"
#include "core/cli/speech_options.h"
#include "core/cli/speech_step.h"
#include "core/common/atomic_file.h"
#include "core/common/child_process.h"
#include "core/generate/clip_generation.h"
#include "retarget/bvh_export.h"
#include "retarget/gltf_export.h"

namespace gesturegen::cli {

namespace fs = std::filesystem;

namespace {

fs::path source_path(const char* relative) { return fs::path(GESTUREGEN_SOURCE_DIR) / relative; }

std::string bundled_sentence() {
  std::string text = read_whole_file(source_path("assets/demo/sentence.txt"));
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  return text;
}

bool blender_available() { return find_program("blender").has_value(); }

// Renders DIR/demo.glb with its speech through scripts/render_clip.py in headless Blender. The
// paths travel as arguments, never through a shell, so any file name works; they are absolute
// so that none of them can read as an option.
void render_video(const fs::path& glb, const fs::path& wav, const fs::path& mp4) {
  const fs::path log = fs::absolute(mp4.parent_path() / "render.log");
  ChildProcessOptions options;
  // The script asks this executable (GESTUREGEN_CLI) for the character's bone map, for its camera.
  options.environment["GESTUREGEN_CLI"] = fs::canonical("/proc/self/exe").string();
  options.stdout_to = ChildOutput::to_file(log);
  options.stderr_to = ChildOutput::same_as_stdout();
  const ChildResult result = run_child_process(
      {"blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python",
       source_path("scripts/render_clip.py").string(), "--", "--glb", fs::absolute(glb).string(), "--animation",
       "demo", "--audio", fs::absolute(wav).string(), "--out", fs::absolute(mp4).string()},
      options);
  if (!result.succeeded())
    throw std::runtime_error("the Blender render " + result.describe() + "; see " + log.string());
}

}  // namespace

void add_demo_command(CLI::App& app) {
  struct Options {
    std::string out = "out/demo", model, rig, dictionary;
    SpeechOptions speech;
    bool no_video = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand(
      "demo",
      "Speech to gestures to a rigged character, on the bundled defaults: the voice speaks a sentence\n"
      "(assets/demo/sentence.txt or --text), the demo model gestures to it, the default character\n"
      "performs it. Writes DIR/demo.wav, demo.clip.json, demo.glb, demo.bvh and, when Blender is\n"
      "installed, demo.mp4 (a headless render with sound). With --audio your own speech is used instead\n"
      "of the voice; without a timed --transcript its words are aligned or recognised (demo.words.json).");
  sub->add_option("--out", options->out, "Folder for the results (default out/demo)");
  add_speech_options(sub, options->speech, "Sentence for the built-in voice to speak instead of the bundled one");
  sub->add_option("--model", options->model, "Model file (default: the bundled demo model)");
  sub->add_option("--rig", options->rig, "Character .glb/.gltf (default: assets/rigs/default.glb)");
  sub->add_flag("--no-video", options->no_video, "Skip the Blender render");
  add_dictionary_option(sub, options->dictionary);
  sub->callback([options] {
    GenerationSettings settings;
    settings.dictionary = read_dictionary_option(options->dictionary);
    const fs::path out = options->out;
    fs::create_directories(out);
    SpeechRequest request = speech_request(options->speech);
    if (!request.audio_file && !request.text) request.text = bundled_sentence();
    check_speech_request(request);
    // The model first: a bad model file is reported before any speech is decoded or spoken.
    const std::shared_ptr<GenerationModel> model = open_generation_model(options->model, "cpu");
    const fs::path clip_path = out / "demo.clip.json";
    if (request.text) fmt::print("demo: speaking \"{}\"\n", *request.text);
    const Speech speech = read_command_speech(request, clip_path, "demo");
    Clip clip = generate_clip(*model, speech, settings);
    fs::path wav = save_generated_clip(clip_path, clip, speech);
    print_dictionary_report(clip, "demo");
    if (speech.audio_file) wav = fs::absolute(*speech.audio_file);
    fmt::print("demo: {} frames of gestures ({:.1f} s) → {}\n", clip.frame_count(), clip.duration_s(),
               clip_path.string());

    RetargetRequest retarget;
    retarget.clip_path = clip_path;
    retarget.rig_path = options->rig.empty() ? source_path("assets/rigs/default.glb") : fs::path(options->rig);
    retarget.out_path = out / "demo.glb";
    retarget.name = "demo";
    const RetargetResult result = retarget_clip_to_gltf(retarget);
    fmt::print("demo: {} joints animated on {} → {}\n", result.animated_joints, retarget.rig_path.string(),
               retarget.out_path.string());

    const BvhExportResult bvh = export_clip_bvh({clip_path, "default", out / "demo.bvh"});
    fmt::print("demo: {} joints × {} frames → {}\n", bvh.joints, bvh.frames, (out / "demo.bvh").string());

    if (options->no_video) return;
    if (!blender_available()) {
      fmt::print("demo: Blender is not installed, so no video (scripts/setup.sh installs it)\n");
      return;
    }
    render_video(retarget.out_path, wav, out / "demo.mp4");
    fmt::print("demo: video with sound → {}\n", (out / "demo.mp4").string());
  });
}

}  // namespace gesturegen::cli
