#pragma once
// A motion named on the command line as either form the project reads: a ted10 clip
// (*.clip.json, as it is) or BVH motion capture (*.bvh, imported by bvh_import.h into the dataset
// frame at 15 fps, joints found by name or by the bone map given).
#include <filesystem>
#include <optional>

#include "core/data/clip.h"
#include "core/skeleton/bone_map.h"

namespace gesturegen {

// Throws InputError naming the file: missing, not a clip, a BVH whose joints cannot be mapped,
// or a bone map given for a clip (it applies to BVH only).
Clip read_motion_file(const std::filesystem::path& path, const std::optional<BoneMap>& bvh_bone_map);

}  // namespace gesturegen
