#pragma once
// A rig from a plain description: what Blender's add-on reads off an armature without any file
// — bone names, parents and each bone's rest matrix in ARMATURE space (Bone.matrix_local:
// columns = the bone's X, Y (head → tail), Z axes, last column = the head). The Python binding
// (blender_addon/module/bind_retarget.cpp) turns the add-on's dict into this; the builder itself
// lives here so every caller checks and orders bones the same way.
//
// The Rig's joint j sits at its bone's head with the bone's rest rotation; its local rest
// transform is relative to its parent: matrix_local(parent)⁻¹ · matrix_local(child). Bones may
// come in any order (Blender's bone collection is usually, but not promisedly, parents-first):
// the Rig lists them parents-first, stable otherwise, and RigJoint::source_index keeps the
// description's index.
//
// To drive Blender from a JointAnimation: a pose bone's rotation_quaternion (its matrix_basis)
// is rest_local⁻¹ · animated_local, where rest_local = RigJoint::rest_rotation.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/skeleton/rig.h"

namespace gesturegen {

struct BoneRest {
  std::string name;
  int parent = -1;                 // index into the description, −1 for a root; any order
  Eigen::Matrix4d rest_world;      // armature space, rotation + translation
};

// Throws InputError(source, field, …) naming the bone for: no bones, an empty or repeated name,
// a parent index out of range, parents that form a cycle, a non-finite number, or a rest matrix
// that is not a rotation plus translation (bone rest matrices have no scale or shear).
Rig rig_from_rest_matrices(const std::vector<BoneRest>& bones, const std::string& source);

}  // namespace gesturegen
