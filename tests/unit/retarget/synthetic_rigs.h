#pragma once
// Synthetic humanoid rigs for retargeting tests, built from joint positions in a canonical body
// frame (metres, +y up, +x the character's left, +z forward) and then turned, scaled and given
// arbitrary local bone orientations, as real rigs are. Also an FK written here, independent of
// the library's, so tests check the solver against their own arithmetic.
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/skeleton/bone_map.h"
#include "core/skeleton/rig.h"

namespace gesturegen::test {

struct SyntheticRigOptions {
  bool a_pose = false;            // arms 45° down instead of horizontal
  bool twist_bones = false;       // upper-arm and forearm twist bones between mapped joints
  bool clavicles = true;          // clavicle bones between chest and upper arms
  bool extra_spine = false;       // two more spine bones between spine and neck
  float rest_elbow_bend_deg = 0;  // rest forearm bent forward by this much
  Eigen::Quaternionf facing = Eigen::Quaternionf::Identity();  // whole-body turn of the rest pose
  float scale = 1;                // positions × scale
  float root_scale = 1;           // rest_scale of the root joint (positions divided by it)
  enum class Orientation { Identity, AlongBone, Random } orientation = Orientation::Identity;
  unsigned seed = 1;
};

struct SyntheticRig {
  Rig rig;
  BoneMap map;
  // Canonical body axes (left, up, forward) as the rig's world sees them.
  Eigen::Vector3f left, up, forward;
};

SyntheticRig make_synthetic_rig(const SyntheticRigOptions& options);

// Independent forward kinematics: world 4×4 matrices of every joint (T·R·S per joint).
std::vector<Eigen::Matrix4f> test_fk(const Rig& rig, const std::vector<Eigen::Quaternionf>& local);

}  // namespace gesturegen::test
