#pragma once
// The options every clip exporter shares (retarget, export-bvh, export-texture, export-fbx), so
// they read the same and mean the same: --clip, --rig, --out, --bonemap, --fps, --no-body-collision.
#include <functional>
#include <memory>

#include <CLI/CLI.hpp>

#include "retarget/clip_retargeting.h"

namespace gesturegen::cli {

// Adds the options to `sub`, filling `*request`. `rig_default` empty: --rig is required. The
// returned function completes the request (the optional --fps) and must be called first in the
// subcommand's callback.
std::function<void()> add_retarget_request_options(CLI::App* sub, const std::shared_ptr<RetargetRequest>& request,
                                                   const std::string& rig_help, const std::string& out_help,
                                                   const std::string& rig_default = "");

}  // namespace gesturegen::cli
