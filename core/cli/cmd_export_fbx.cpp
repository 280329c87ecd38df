// gesturegen export-fbx: a clip as FBX, through Blender's own FBX exporter run headless. The
// clip takes the one export path (retarget/clip_retargeting.h) into a glTF in a private temporary
// folder; scripts/blender_export_fbx.py imports it into Blender and writes the FBX with the
// add-on's settings (blender_addon/gesturegen_blender/fbx_writer.py), so the CLI and the add-on's
// "Export FBX" button write the same file.
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "core/cli/commands.h"
#include "core/cli/retarget_request_options.h"
#include "core/common/atomic_file.h"
#include "core/common/child_process.h"
#include "core/common/input_error.h"
#include "retarget/gltf_export.h"

namespace gesturegen::cli {

namespace fs = std::filesystem;

namespace {

// The last lines of Blender's log, for the error message.
std::string log_tail(const fs::path& log, size_t lines) {
  std::ifstream in(log);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string tail;
  for (size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) tail += "\n  " + all[i];
  return tail;
}

// A private folder under the system's temporary folder, removed with the object.
struct TemporaryFolder {
  fs::path path;
  TemporaryFolder() {
    std::string pattern = (fs::temp_directory_path() / "gesturegen-export-fbx-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr)
      throw std::runtime_error(fmt::format("could not make a temporary folder: {}", std::strerror(errno)));
    path = pattern;
  }
  ~TemporaryFolder() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  TemporaryFolder(const TemporaryFolder&) = delete;
  TemporaryFolder& operator=(const TemporaryFolder&) = delete;
};

}  // namespace

void add_export_fbx_command(CLI::App& app) {
  auto request = std::make_shared<RetargetRequest>();
  auto blender = std::make_shared<std::string>("blender");
  CLI::App* sub = app.add_subcommand(
      "export-fbx",
      "Export a gesture clip as FBX (Unity, Unreal, Maya, MotionBuilder) through Blender's own FBX "
      "exporter, run headless: the rig with its skinned meshes and the clip baked on every frame at "
      "--fps, Y up, bones along +Y (docs/retargeting.md). Needs Blender");
  const auto finish = add_retarget_request_options(sub, request, "default, or a skinned rig (.glb, .gltf, .vrm)",
                                                   "Output .fbx", "default");
  sub->add_option("--name", request->name, "Animation name (default: the clip file's name)");
  sub->add_option("--blender", *blender, "Blender executable (default: blender on PATH)");
  sub->callback([request, blender, finish] {
    finish();
    const fs::path out = request->out_path;
    if (out.extension() != ".fbx") throw InputError("--out", "", out.string() + " must end in .fbx");
    const std::optional<fs::path> program = find_program(*blender);
    if (!program)
      throw InputError("--blender", "", "Blender was not found ('" + *blender +
                       "'): install it (scripts/setup.sh does) or give its path with --blender");
    TemporaryFolder work;
    RetargetRequest to_gltf = *request;
    to_gltf.out_path = work.path / "clip.glb";
    const RetargetResult result = retarget_clip_to_gltf(to_gltf);
    const fs::path script = fs::path(GESTUREGEN_SOURCE_DIR) / "scripts" / "blender_export_fbx.py";
    const fs::path written = work.path / "clip.fbx", log = work.path / "blender.log";
    // An argument vector, never a shell: any file name reaches Blender as it is.
    ChildProcessOptions logged;
    logged.stdout_to = ChildOutput::to_file(log);
    logged.stderr_to = ChildOutput::same_as_stdout();
    const ChildResult blender_run = run_child_process(
        {program->string(), "-b", "--factory-startup", "--python-exit-code", "1", "--python", script.string(), "--",
         "--glb", to_gltf.out_path.string(), "--out", written.string(), "--fps", fmt::format("{:.17g}", result.fps),
         "--animation", result.animation_name},
        logged);
    if (!blender_run.succeeded() || !fs::is_regular_file(written))
      throw std::runtime_error(fmt::format("Blender's FBX export {}; its last lines:{}", blender_run.describe(),
                                           log_tail(log, 15)));
    write_file_atomically(out, [&](const fs::path& temp) { fs::copy_file(written, temp); });
    fmt::print("{}: animation \"{}\", {} joints, {} frames at {} fps", out.string(), result.animation_name,
               result.animated_joints, result.keyframes, result.fps);
    if (request->options.keep_hands_out)
      fmt::print("; hands kept out of the torso on {} of {} frames", result.hands.frames_adjusted, result.hands.frames);
    fmt::print("\n");
  });
}

}  // namespace gesturegen::cli
