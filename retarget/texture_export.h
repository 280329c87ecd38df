#pragma once
// Baked animation textures (OpenEXR) for GPU-skinned crowds and bone-animation-texture
// pipelines: row r = frame r (row 0 at the top, frame 0), column c = the c-th animated joint,
// RGBA = that joint's LOCAL rotation quaternion (x, y, z, w), the same numbers the glTF export
// writes as its rotation keys. FLOAT or HALF channels, ZIP (lossless) compression.
// Header attributes: "gesturegen/fps" (float, frames per second), "gesturegen/frames" (int),
// "gesturegen/bones" (string vector: the joints' names, or "#<node>", in column order),
// "gesturegen/layout" (string: "rows=frames cols=bones rgba=quaternion_xyzw local").
#include <filesystem>
#include <string>
#include <vector>

#include "core/skeleton/rig.h"
#include "retarget/clip_retargeting.h"
#include "retarget/retarget_solver.h"

namespace gesturegen {

void write_rotation_texture(const std::filesystem::path& path, const Rig& rig, const JointAnimation& animation,
                            bool half);

struct RotationTexture {
  double fps = 0;
  std::vector<std::string> bones;
  std::vector<std::vector<Eigen::Quaternionf>> rotations;  // [frame][bone]
};
// Throws InputError naming the file for a file that is not such a texture.
RotationTexture read_rotation_texture(const std::filesystem::path& path);

// Retargets (retarget_clip_file; rig "default" or a rig file; --fps honoured) and writes the
// texture atomically, HALF channels when `half`. Returns the animation written.
JointAnimation export_clip_texture(const RetargetRequest& request, bool half);

}  // namespace gesturegen
