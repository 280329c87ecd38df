#include "retarget/rig_description.h"

#include <cmath>
#include <set>

#include <Eigen/Geometry>

#include "core/common/input_error.h"

namespace gesturegen {

Eigen::Matrix3f blender_bone_rotation(const Eigen::Vector3f& head_to_tail, float roll) {
  const Eigen::Vector3f n = head_to_tail.normalized();
  const float x = n.x(), y = n.y(), z = n.z();
  // Blender's thresholds: below them the direction counts as exactly −Y.
  constexpr float kSafe = 6.1e-3f, kCritical = 2.5e-4f;
  float theta = 1.0f + y;
  const float theta_alt = x * x + z * z;
  Eigen::Matrix3f b;
  if (theta > kSafe || theta_alt > kCritical * kCritical) {
    if (theta <= kSafe) theta = theta_alt * 0.5f + theta_alt * theta_alt * 0.125f;  // precision near −Y
    // The minimal rotation taking +Y to n, columns = images of X, Y, Z.
    b.col(0) = Eigen::Vector3f(1 - x * x / theta, -x, -x * z / theta);
    b.col(1) = n;
    b.col(2) = Eigen::Vector3f(-x * z / theta, -z, 1 - z * z / theta);
  } else {
    b = Eigen::Vector3f(-1, -1, 1).asDiagonal();
  }
  return Eigen::AngleAxisf(roll, n).toRotationMatrix() * b;
}

Rig rig_from_description(const std::vector<BoneDescription>& bones, const std::string& source) {
  Rig rig;
  std::vector<Eigen::Quaternionf> world_rotation;
  std::set<std::string> names;
  for (size_t i = 0; i < bones.size(); ++i) {
    const BoneDescription& bone = bones[i];
    const std::string field = "bones[" + std::to_string(i) + "]";
    if (bone.parent >= static_cast<int>(i) || bone.parent < -1)
      throw InputError(source, field + ".parent", "must be −1 or the index of an earlier bone");
    if (!bone.head.allFinite() || !bone.tail.allFinite() || !std::isfinite(bone.roll))
      throw InputError(source, field, "has a value that is not a finite number");
    if ((bone.tail - bone.head).norm() <= 1e-9f * (1 + bone.head.norm()))
      throw InputError(source, field, "has its head and tail at the same place");
    if (!bone.name.empty() && !names.insert(bone.name).second)
      throw InputError(source, field + ".name", "\"" + bone.name + "\" names two bones");
    const Eigen::Quaternionf rotation(blender_bone_rotation(bone.tail - bone.head, bone.roll));
    RigJoint joint;
    joint.name = bone.name;
    joint.parent = bone.parent;
    joint.source_index = static_cast<int>(i);
    if (bone.parent < 0) {
      joint.rest_translation = bone.head;
      joint.rest_rotation = rotation;
    } else {
      const Eigen::Quaternionf& parent = world_rotation[bone.parent];
      joint.rest_translation = parent.conjugate() * (bone.head - bones[bone.parent].head);
      joint.rest_rotation = (parent.conjugate() * rotation).normalized();
    }
    world_rotation.push_back(rotation);
    rig.joints.push_back(joint);
  }
  return rig;
}

}  // namespace gesturegen
