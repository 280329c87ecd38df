// gesturegen study: prepare, render and analyse a pairwise user study (docs/user_study.md).
// The CLI parses and reports; the work is in core/study (spec, key, questionnaire, analysis,
// chart) and scripts/render_study.py (Blender, ffmpeg).
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/exit_codes.h"
#include "core/common/atomic_file.h"
#include "core/common/child_process.h"
#include "core/common/input_error.h"
#include "core/data/clip.h"
#include "core/figure/stick_figure_overlay.h"
#include "core/image/png_writer.h"
#include "core/study/preference_analysis.h"
#include "core/study/preference_chart.h"
#include "core/study/questionnaire_page.h"
#include "core/study/study_key.h"
#include "core/study/study_spec.h"
#include "core/generate/clip_generation.h"

namespace gesturegen::cli {

namespace fs = std::filesystem;

namespace {

// Writes DIR/study.json, DIR/key.json and DIR/questionnaire/index.html. A key already in the
// folder is kept when it is for the same conditions and seed, so a re-run never re-shuffles the
// pairs of videos already rendered; a different one is an error rather than overwritten.
void prepare_study(const fs::path& spec_path, const fs::path& out_dir) {
  const study::StudySpec spec = study::read_study_spec(spec_path);
  for (std::size_t i = 0; i < spec.conditions.size(); ++i) {
    const Clip clip = read_clip(spec.conditions[i].clip);  // InputError names the clip file
    (void)clip;
  }
  if (!fs::is_regular_file(spec.audio))
    throw InputError(spec_path.string(), "audio", "'" + spec.audio.string() + "' does not exist");
  fs::create_directories(out_dir);
  const study::StudyKey key = study::make_study_key(spec);
  const fs::path key_path = out_dir / "key.json";
  if (fs::exists(key_path)) {
    const study::StudyKey existing = study::read_study_key(key_path);
    if (study::study_key_to_json(existing) != study::study_key_to_json(key))
      throw InputError(key_path.string(), "",
                       "belongs to another study (other conditions or seed); use a fresh output folder");
  } else {
    write_text_atomically(key_path, study::study_key_to_json(key).dump(2) + "\n");
  }
  write_text_atomically(out_dir / "study.json", study::study_spec_to_json(spec).dump(2) + "\n");
  study::write_questionnaire(out_dir, key);
  fmt::print("study: {} conditions, {} pairs → {}\n", spec.conditions.size(), key.pairs.size(), out_dir.string());
}

void add_prepare(CLI::App& study_app) {
  struct Options { std::string spec, out; };
  auto options = std::make_shared<Options>();
  CLI::App* sub = study_app.add_subcommand(
      "prepare", "Check a study spec and write the study folder's study.json (paths absolute), key.json "
                 "(pairs, left/right from the seed) and questionnaire/index.html; no rendering");
  sub->add_option("--study", options->spec, "Study spec (.study.json)")->required();
  sub->add_option("--out", options->out, "Study folder")->required();
  sub->callback([options] { prepare_study(options->spec, options->out); });
}

void add_questionnaire(CLI::App& study_app) {
  struct Options { std::string dir, title = "Gesture study"; };
  auto options = std::make_shared<Options>();
  CLI::App* sub = study_app.add_subcommand(
      "questionnaire", "(Re)write DIR/questionnaire/index.html from DIR/key.json: a static page that plays "
                       "the pair videos in a random order per rater and exports the answers as JSON");
  sub->add_option("--study", options->dir, "Study folder (with key.json)")->required();
  sub->add_option("--title", options->title, "Page title");
  sub->callback([options] {
    const study::StudyKey key = study::read_study_key(fs::path(options->dir) / "key.json");
    study::write_questionnaire(options->dir, key, options->title);
    fmt::print("wrote {} ({} pairs)\n", (fs::path(options->dir) / "questionnaire" / "index.html").string(),
               key.pairs.size());
  });
}

void add_analyze(CLI::App& study_app) {
  struct Options { std::string dir, answers, out; };
  auto options = std::make_shared<Options>();
  CLI::App* sub = study_app.add_subcommand(
      "analyze", "Pairwise preference table (JSON + Markdown), the Fig. 8 chart (SVG + PNG) and agreement "
                 "with the e_div ordering from the raters' answer files");
  sub->alias("analyse");
  sub->add_option("--study", options->dir, "Study folder (key.json; study.json for labels and e_div)")->required();
  sub->add_option("--answers", options->answers, "Folder of answer files (*.json) exported by the questionnaire")
      ->required();
  sub->add_option("--out", options->out, "Report folder")->required();
  sub->callback([options] {
    const fs::path dir = options->dir;
    const study::StudyKey key = study::read_study_key(dir / "key.json");
    std::optional<study::StudySpec> spec;
    if (fs::exists(dir / "study.json")) spec = study::read_study_spec(dir / "study.json");
    const auto answers = study::read_rater_answers(options->answers, key);
    const study::PreferenceReport report = study::analyse_preferences(key, answers, spec ? &*spec : nullptr);
    const fs::path out = options->out;
    fs::create_directories(out);
    write_text_atomically(out / "preferences.json", study::preference_report_to_json(report).dump(2) + "\n");
    write_text_atomically(out / "preferences.md", study::preference_report_markdown(report));
    for (const auto& [question, tallies] : report.tallies) {
      const std::string stem = question == "diversity" ? "preference_chart" : "preference_chart_" + question;
      write_text_atomically(out / (stem + ".svg"), study::preference_chart_svg(report, question));
      image::write_png(out / (stem + ".png"), study::preference_chart_image(report, question));
    }
    fmt::print("{} raters, {} pairs → {}\n", report.raters, key.pairs.size(), out.string());
    if (report.e_div_agreement)
      fmt::print("agreement with the e_div ordering: {:.1f} % ({} of {})\n", report.e_div_agreement->percent(),
                 report.e_div_agreement->agree, report.e_div_agreement->total);
  });
}

// The Blender script: beside the source tree, or where GESTUREGEN_RENDER_SCRIPT says.
fs::path render_script() {
  if (const char* env = std::getenv("GESTUREGEN_RENDER_SCRIPT"); env && *env) return env;
  return fs::path(GESTUREGEN_SOURCE_DIR) / "scripts" / "render_study.py";
}

void add_render(CLI::App& study_app) {
  struct Options { std::string spec, out, blender = "blender"; bool stickman_figure = false; };
  auto options = std::make_shared<Options>();
  CLI::App* sub = study_app.add_subcommand(
      "render", "Render the study headlessly with Blender (scripts/render_study.py): one video per condition, "
                "one side-by-side video per pair, key.json and the questionnaire; re-runs skip finished videos");
  sub->add_option("--study", options->spec, "Study spec (.study.json)")->required();
  sub->add_option("--out", options->out, "Study folder")->required();
  sub->add_option("--blender", options->blender, "Blender executable");
  sub->callback([options] {
    const fs::path script = render_script();
    if (!fs::exists(script)) throw InputError(script.string(), "", "the render script is missing");
    study::read_study_spec(options->spec);  // fail here, with the spec's own message, before Blender starts
    // Blender gets an argument vector, never a shell line, so any path works; the script finds
    // this executable through GESTUREGEN_CLI.
    ChildProcessOptions child;
    child.environment["GESTUREGEN_CLI"] = fs::canonical("/proc/self/exe").string();
    const ChildResult result = run_child_process(
        {options->blender, "-b", "--factory-startup", "--python-exit-code", "1", "--python",
         fs::absolute(script).string(), "--", "--study", fs::absolute(options->spec).string(), "--out",
         fs::absolute(options->out).string()},
        child);
    if (!result.succeeded()) throw std::runtime_error("the Blender render " + result.describe());
  });
}


// The stick-figure overlay of one condition video: one RGBA PNG per video frame
// (DIR/frame_00000.png …), which render_study.py composites into the video's corner.
void add_stickman(CLI::App& study_app) {
  struct Options {
    std::string clip, out;
    std::vector<int> size;
    double fps = 0;
    int frames = 0;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = study_app.add_subcommand(
      "stickman", "Write the stick-figure overlay of a clip for a video: one RGBA PNG per video frame "
                  "(OUT/frame_00000.png …), the clip's pose at time frame/fps on a translucent panel");
  sub->add_option("--clip", options->clip, "Clip file (.clip.json)")->required();
  sub->add_option("--out", options->out, "Folder for the frames (created)")->required();
  sub->add_option("--size", options->size, "Width and height of a frame in pixels")->expected(2)->required();
  sub->add_option("--fps", options->fps, "The video's frame rate")->required();
  sub->add_option("--frames", options->frames, "How many video frames")->required();
  sub->callback([options] {
    if (options->size[0] < 8 || options->size[1] < 8 || options->size[0] > 8192 || options->size[1] > 8192)
      throw InputError("arguments", "--size", "width and height must be 8 to 8192 pixels");
    if (!(options->fps > 0) || !std::isfinite(options->fps))
      throw InputError("arguments", "--fps", "must be a positive number");
    if (options->frames < 1) throw InputError("arguments", "--frames", "must be at least 1");
    const Clip clip = read_clip(options->clip);
    const PoseSequence poses = convert_frame(clip.dir_vecs, clip.frame, CoordinateFrame::Gltf);
    figure::OverlayStyle style;
    style.width = options->size[0];
    style.height = options->size[1];
    const fs::path out = options->out;
    fs::create_directories(out);
    for (int k = 0; k < options->frames; ++k) {
      const PoseSequence pose = figure::pose_at_time(poses, clip.fps, k / options->fps);
      image::write_png(out / fmt::format("frame_{:05d}.png", k), figure::draw_overlay_frame(pose, style));
    }
    fmt::print("wrote {} overlay frames ({}×{} px) → {}\n", options->frames, style.width, style.height,
               out.string());
  });
}

// A condition's name from its model file: "runs/trimodal/model.safetensors" → "trimodal".
std::string condition_name(const fs::path& model) {
  std::string stem = model.stem().string();
  if ((stem == "model" || stem == "checkpoint") && model.has_parent_path() && !model.parent_path().filename().empty())
    stem = model.parent_path().filename().string();
  for (char& c : stem)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') c = '_';
  return stem;
}

void add_plan(CLI::App& study_app) {
  struct Options {
    std::string audio, transcript, out, engine = "BLENDER_WORKBENCH", character = "default", bonemap;
    std::vector<std::string> models, names;
    std::vector<int> resolution = {640, 480};
    std::uint64_t seed = 0;
    bool stickman = false;
  };
  auto options = std::make_shared<Options>();
  CLI::App* sub = study_app.add_subcommand(
      "plan", "Build a study spec: generate each condition's clip for the speech from the given models "
              "(clips beside the spec in OUT_STEM.clips/), then write the spec");
  sub->add_option("--audio", options->audio, "The speech (WAV)")->required();
  sub->add_option("--transcript", options->transcript, "Its word-timed transcript (JSON or TextGrid)");
  sub->add_option("--model", options->models, "Model files, one condition each")->required();
  sub->add_option("--name", options->names, "Condition names, one per --model (default: from the model paths)");
  sub->add_option("--out", options->out, "Study spec to write (.study.json)")->required();
  sub->add_option("--seed", options->seed, "Study seed (left/right placement)");
  sub->add_option("--resolution", options->resolution, "Width and height of a condition video")->expected(2);
  sub->add_option("--engine", options->engine, "BLENDER_WORKBENCH or BLENDER_EEVEE");
  sub->add_option("--character", options->character, "\"default\" or a .glb/.gltf path");
  sub->add_option("--bonemap", options->bonemap, "The character's bone map: auto, a preset name or a .json (default auto)");
  sub->add_flag("--stickman", options->stickman, "Overlay each video with the stick figure of its clip");
  sub->callback([options] {
    if (!options->names.empty() && options->names.size() != options->models.size())
      throw InputError("arguments", "--name", "give one --name per --model or none");
    const fs::path out = fs::absolute(options->out);
    std::string stem = out.filename().string();
    if (const auto at = stem.find(".study.json"); at != std::string::npos) stem.resize(at);
    const fs::path clips = out.parent_path() / (stem + ".clips");
    fs::create_directories(clips);
    nlohmann::json spec = {{"format", "gesturegen-study"}, {"version", study::kStudyFormatVersion},
                           {"audio", fs::absolute(options->audio).string()}, {"conditions", nlohmann::json::array()},
                           {"character", options->character}, {"stickman", options->stickman},
                           {"resolution", options->resolution}, {"engine", options->engine}, {"seed", options->seed}};
    if (!options->transcript.empty()) spec["transcript"] = fs::absolute(options->transcript).string();
    if (!options->bonemap.empty())  // a file is made absolute: the spec reads paths relative to itself
      spec["bonemap"] = fs::path(options->bonemap).extension() == ".json" ? fs::absolute(options->bonemap).string()
                                                                           : options->bonemap;
    // Every model first (a bad one is reported before the speech is read), then the speech once
    // for all of them: the study's words are its transcript's, never transcribed.
    std::vector<std::shared_ptr<GenerationModel>> models;
    for (const std::string& model : options->models) models.push_back(open_generation_model(model, "cpu"));
    SpeechRequest request;
    request.audio_file = fs::path(options->audio);
    if (!options->transcript.empty()) request.transcript = fs::path(options->transcript);
    request.transcribe = false;
    const Speech speech = read_speech(request);
    for (std::size_t i = 0; i < models.size(); ++i) {
      const std::string name = options->names.empty() ? condition_name(options->models[i]) : options->names[i];
      Clip clip = generate_clip(*models[i], speech, {});
      const fs::path clip_path = clips / (name + ".clip.json");
      save_generated_clip(clip_path, clip, speech);
      spec["conditions"].push_back({{"name", name}, {"clip", fs::relative(clip_path, out.parent_path()).string()}});
      fmt::print("[{}/{}] {}: {} frames → {}\n", i + 1, models.size(), name, clip.frame_count(), clip_path.string());
    }
    study::parse_study_spec(spec, out.string(), out.parent_path());  // the same checks as the reader
    write_text_atomically(out, spec.dump(2) + "\n");
    fmt::print("wrote {} ({} conditions)\n", out.string(), options->models.size());
  });
}

}  // namespace

void add_study_command(CLI::App& app) {
  CLI::App* sub = app.add_subcommand("study", "Prepare, render and analyse a pairwise user study (docs/user_study.md)");
  sub->require_subcommand(1);
  add_plan(*sub);
  add_prepare(*sub);
  add_render(*sub);
  add_stickman(*sub);
  add_questionnaire(*sub);
  add_analyze(*sub);
}

}  // namespace gesturegen::cli
