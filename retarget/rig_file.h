#pragma once
// Reads a rig from a file by its extension: .glb/.gltf (the largest skin, retarget/gltf_rig.h) or
// .bvh (the hierarchy with its OFFSETs, core/data/bvh_reader.h; rest rotations identity).
#include <filesystem>

#include "core/skeleton/rig.h"

namespace gesturegen {

// Throws InputError naming the file for another extension or a bad file.
Rig read_rig_file(const std::filesystem::path& path);

}  // namespace gesturegen
