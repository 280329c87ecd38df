#pragma once
// The bundled default character (assets/rigs/default.glb), built entirely by this code:
// a full-body humanoid armature and one skinned mesh that reads as a person.
//   Frame: glTF's (+y up, facing +z, the character's left +x), metres, about 1.75 m tall.
//   Rest pose: A-pose (upper arms 40° below horizontal), joints with identity local rotations.
//   Joints: hips → spine_01 → spine_02 → spine_03 → neck → head; spine_03 → clavicle.L/R →
//   upper_arm → forearm → hand; hips → thigh.L/R → shin → foot → toe. Bone map: the "default"
//   preset (core/skeleton/bone_map.h).
//   Mesh: the zero set of a smooth union of capsules and ellipsoids (torso, limbs, head with a
//   nose so the facing reads), polygonised by marching tetrahedra; normals from the field's
//   gradient. Skin weights: each vertex belongs to its nearest bone and blends smoothly with the
//   neighbouring bone across each joint over a zone about the limb's radius, so elbows and
//   shoulders bend without collapsing.
#include <filesystem>

#include "core/skeleton/rig.h"
#include "retarget/gltf_document.h"

namespace gesturegen {

struct DefaultRigStats {
  int joints = 0, vertices = 0, triangles = 0;
};

GltfDocument make_default_rig_document(DefaultRigStats* stats = nullptr);

// The bundled character for retargeting onto "default": assets/rigs/default.glb of the source
// tree when it is there (reading it takes milliseconds; building it takes seconds), else
// make_default_rig_document(). Its `source` is "the default rig".
GltfDocument default_rig_document();

// The default character's skeleton alone (no mesh): the same joints, names and rest pose as the
// glTF's skin, node index = joint index.
Rig default_rig_skeleton();

// Writes the .glb (or .gltf) and, beside it, `<stem>.bonemap.json` (the "default" preset).
DefaultRigStats write_default_rig(const std::filesystem::path& glb_path,
                                  const std::filesystem::path& bone_map_path);

}  // namespace gesturegen
