#pragma once
// A rig from a plain description: what Blender's add-on can read off an armature without any
// file — bone names, parents and the rest head/tail/roll in ARMATURE space (Bone.head_local,
// Bone.tail_local, and the roll of EditBone.roll / the one implied by Bone.matrix_local).
//
// Blender's bone convention, followed exactly: a bone's local +Y axis runs from head to tail; its
// X and Z axes are the minimal rotation taking +Y onto that direction (a bone pointing straight
// down −Y gets the 180° turn about Z), then turned by `roll` radians about the bone's own Y axis.
// A bone's rest matrix in armature space is [that rotation | head]. So the Rig's joint j sits at
// head_j with world rotation = that matrix, and its local rest transform is relative to its
// parent's head and axes — Bone.matrix_local of parent⁻¹ · Bone.matrix_local of child.
//
// To drive Blender from a JointAnimation: a pose bone's rotation_quaternion (its matrix_basis)
// is rest_local⁻¹ · animated_local, where rest_local = RigJoint::rest_rotation.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/skeleton/rig.h"

namespace gesturegen {

struct BoneDescription {
  std::string name;
  int parent = -1;         // index into the description, −1 for a root; parents come first
  Eigen::Vector3f head;    // armature space
  Eigen::Vector3f tail;    // armature space
  float roll = 0;          // radians, about the bone's own +Y
};

// Blender's bone rotation for a head→tail direction and roll (armature space).
Eigen::Matrix3f blender_bone_rotation(const Eigen::Vector3f& head_to_tail, float roll);

// Throws InputError(source, "bones[i]…", …) for a parent index that is not earlier, a bone whose
// head and tail coincide, a non-finite number, or two bones with one name.
Rig rig_from_description(const std::vector<BoneDescription>& bones, const std::string& source);

}  // namespace gesturegen
