#pragma once
// A rig: a tree of joints with their rest transforms, read from a glTF skin, a BVH hierarchy or
// a plain description (what the Blender add-on passes in). Units are the rig's own; rotations
// are unit quaternions. "Local" means relative to the parent joint, "world" (model space)
// relative to the rig's root frame — the frame the root joints' parents (a glTF armature node,
// a Blender armature object) define. Nothing here depends on which way that frame's axes point:
// retargeting reads the body's up and left from the rest pose itself.
//
// A joint's local transform is T · R · S (glTF order): translate by rest_translation, rotate by
// the rotation, scale by rest_scale; world(j) = world(parent) · local(j).
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace gesturegen {

struct RigJoint {
  std::string name;     // may be empty (unnamed glTF nodes are addressed as "#<node index>")
  int parent = -1;      // index into Rig::joints, −1 for a root; parents come before children
  Eigen::Vector3f rest_translation = Eigen::Vector3f::Zero();            // local
  Eigen::Quaternionf rest_rotation = Eigen::Quaternionf::Identity();     // local
  Eigen::Vector3f rest_scale = Eigen::Vector3f::Ones();                  // local
  int source_index = -1;  // glTF node index / BVH joint order, for writing back
};

struct Rig {
  std::vector<RigJoint> joints;
  // Index of the joint called `name` (or "#<source_index>"), or −1.
  int find(const std::string& name) const;
  // The name a bone map uses for joint j: its name, or "#<source_index>" when it has none.
  std::string address(int j) const;
  std::vector<std::string> addresses() const;  // address(j) for every joint
  // True when `ancestor` is `joint` or lies on its parent chain.
  bool is_ancestor(int ancestor, int joint) const;
};

// Forward kinematics, the one FK routine: world (model-space) transforms of every joint, with
// each joint's local rotation taken from `local_rotations` (one per joint) or, when it is null,
// the rest rotation. Translations and scales are always the rest ones.
std::vector<Eigen::Affine3f> world_transforms(
    const Rig& rig, const std::vector<Eigen::Quaternionf>* local_rotations = nullptr);

// Turns joint j about its own position by the world-space rotation `turn`, keeping its parent:
// local[j] ← R_parent⁻¹ · turn · R_parent · local[j] (R_parent: the parent's world rotation in
// `world`, the world transforms of the pose `local` describes).
void turn_joint_in_world(const Rig& rig, const std::vector<Eigen::Affine3f>& world,
                         std::vector<Eigen::Quaternionf>& local, int j, const Eigen::Quaternionf& turn);

// World positions of every joint (the translation part of world_transforms).
std::vector<Eigen::Vector3f> world_positions(
    const Rig& rig, const std::vector<Eigen::Quaternionf>* local_rotations = nullptr);

}  // namespace gesturegen
