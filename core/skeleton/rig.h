#pragma once
// A rig: a tree of joints with their rest transforms, read from a glTF skin, a BVH hierarchy or
// a plain description (what the Blender add-on passes in). Units are the rig's own; rotations
// are unit quaternions. "Local" means relative to the parent joint, "world" (model space)
// relative to the rig's root frame.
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
};

}  // namespace gesturegen
