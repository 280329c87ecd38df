#pragma once
// VRM avatars (VRoid Studio, VTuber tools) are glTF files that name their humanoid bones
// themselves: VRM 1.0 in extensions.VRMC_vrm.humanoid.humanBones ({"leftUpperArm": {"node": 12},
// …}), VRM 0.x in extensions.VRM.humanoid.humanBones ([{"bone": "leftUpperArm", "node": 12}, …]).
// That table is the bone map: no name guessing. ted10 ← VRM: spine ← spine (the lowest spine bone
// above the hips, as our bone maps mean it), neck ← neck, head ← head, l_shoulder ← leftUpperArm
// (the clavicle is leftShoulder), l_elbow ← leftLowerArm, l_wrist ← leftHand, and the same on the
// right. VRM's neck is optional: without one, the head bone takes ted10's neck and head stays
// unmapped.
#include <optional>

#include "core/skeleton/bone_map.h"
#include "core/skeleton/rig.h"
#include "retarget/gltf_document.h"

namespace gesturegen {

// The bone map a VRM asset declares, or nullopt when it carries neither extension. Throws
// InputError(source, "extensions.VRMC_vrm.humanoid.humanBones.<bone>", …) for a required bone
// missing, a node index that is not a joint of the rig, or a malformed entry.
std::optional<BoneMap> vrm_bone_map(const GltfDocument& document, const Rig& rig);

}  // namespace gesturegen
