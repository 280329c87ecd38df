#pragma once
// The mesh of a glTF rig's skin (the skin rig_from_gltf reads), as a SkinnedMesh: every triangle
// primitive of every node that uses that skin, POSITION / JOINTS_0 / WEIGHTS_0 / indices. Rest
// positions are the bind pose in the rig's world frame, Σ w · world(joint) · inverseBind(joint) ·
// position — what glTF skinning gives at the rest pose, less the transform above the skeleton.
#include "core/skeleton/rig.h"
#include "retarget/gltf_document.h"
#include "retarget/skinned_mesh.h"

namespace gesturegen {

// Empty when no mesh uses the skin. Throws InputError naming the accessor or node for bad data.
SkinnedMesh read_gltf_skinned_mesh(const GltfDocument& document, const Rig& rig);

}  // namespace gesturegen
