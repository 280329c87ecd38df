#include "core/skeleton/rig.h"

namespace gesturegen {

int Rig::find(const std::string& name) const {
  if (name.size() > 1 && name[0] == '#' &&
      name.find_first_not_of("0123456789", 1) == std::string::npos && name.size() < 11) {
    const int source = std::stoi(name.substr(1));
    for (size_t i = 0; i < joints.size(); ++i)
      if (joints[i].source_index == source) return static_cast<int>(i);
    return -1;
  }
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string Rig::address(int j) const {
  const RigJoint& joint = joints[j];
  if (!joint.name.empty()) return joint.name;
  return "#" + std::to_string(joint.source_index >= 0 ? joint.source_index : j);
}

std::vector<std::string> Rig::addresses() const {
  std::vector<std::string> out;
  for (size_t j = 0; j < joints.size(); ++j) out.push_back(address(static_cast<int>(j)));
  return out;
}

bool Rig::is_ancestor(int ancestor, int joint) const {
  for (int j = joint; j >= 0; j = joints[j].parent)
    if (j == ancestor) return true;
  return false;
}

std::vector<Eigen::Affine3f> world_transforms(const Rig& rig,
                                              const std::vector<Eigen::Quaternionf>* local_rotations) {
  std::vector<Eigen::Affine3f> world(rig.joints.size());
  for (size_t j = 0; j < rig.joints.size(); ++j) {
    const RigJoint& joint = rig.joints[j];
    const Eigen::Quaternionf& rotation = local_rotations ? (*local_rotations)[j] : joint.rest_rotation;
    Eigen::Affine3f local = Eigen::Affine3f::Identity();
    local.translate(joint.rest_translation).rotate(rotation.normalized()).scale(joint.rest_scale);
    world[j] = joint.parent < 0 ? local : world[joint.parent] * local;
  }
  return world;
}

void turn_joint_in_world(const Rig& rig, const std::vector<Eigen::Affine3f>& world,
                         std::vector<Eigen::Quaternionf>& local, int j, const Eigen::Quaternionf& turn) {
  const int p = rig.joints[j].parent;
  const Eigen::Quaternionf parent =
      p < 0 ? Eigen::Quaternionf::Identity() : Eigen::Quaternionf(world[p].rotation()).normalized();
  local[j] = (parent.conjugate() * turn * parent * local[j]).normalized();
}

std::vector<Eigen::Vector3f> world_positions(const Rig& rig,
                                             const std::vector<Eigen::Quaternionf>* local_rotations) {
  std::vector<Eigen::Vector3f> out;
  for (const auto& transform : world_transforms(rig, local_rotations))
    out.push_back(transform.translation());
  return out;
}

}  // namespace gesturegen
