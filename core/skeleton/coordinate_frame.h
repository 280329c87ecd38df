#pragma once
// The two frames a ted10 vector can be in. Every clip says which one it holds.
//   Dataset: the TED Gesture frame. Up is −y, the body faces +z, the character's left is −x.
//   Gltf:    glTF's frame. Up is +y, the body faces +z, the character's left is +x.
// The two differ by a 180° turn about z: (x, y, z) → (−x, −y, z), its own inverse.
#include <optional>
#include <string>
#include <string_view>

#include "core/skeleton/pose_sequence.h"

namespace gesturegen {

enum class CoordinateFrame { Dataset, Gltf };

std::string_view frame_name(CoordinateFrame frame);                 // "dataset" / "gltf"
std::optional<CoordinateFrame> parse_frame_name(std::string_view name);

// The unit vector pointing up in `frame`: (0, −1, 0) in the dataset frame, (0, 1, 0) in glTF.
Eigen::Vector3f up_direction(CoordinateFrame frame);

// The rotation taking vectors of frame `from` to frame `to` (identity when equal).
Eigen::Matrix3f frame_rotation(CoordinateFrame from, CoordinateFrame to);

// Re-expresses every vector of `poses` from frame `from` in frame `to`.
PoseSequence convert_frame(const PoseSequence& poses, CoordinateFrame from, CoordinateFrame to);

}  // namespace gesturegen
