#include "retarget/rig_description.h"

#include <algorithm>
#include <set>

#include <Eigen/Geometry>

#include "core/common/input_error.h"

namespace gesturegen {

namespace {

std::string bone_field(const std::vector<BoneRest>& bones, size_t i, const char* what) {
  return "bones[" + std::to_string(i) + "] (" + bones[i].name + ")" + what;
}

// Depth of every bone below its root; a cycle never reaches one.
std::vector<int> bone_depths(const std::vector<BoneRest>& bones, const std::string& source) {
  const int n = static_cast<int>(bones.size());
  std::vector<int> depth(bones.size(), 0);
  for (int i = 0; i < n; ++i)
    for (int j = i; bones[size_t(j)].parent >= 0; j = bones[size_t(j)].parent)
      if (++depth[size_t(i)] > n) throw InputError(source, "parents", "form a cycle through \"" + bones[size_t(i)].name + "\"");
  return depth;
}

Eigen::Affine3f checked_rest(const std::vector<BoneRest>& bones, size_t i, const std::string& source) {
  const Eigen::Matrix4d& m = bones[i].rest_world;
  if (!m.allFinite()) throw InputError(source, bone_field(bones, i, ".rest"), "has a non-finite number");
  const Eigen::Matrix3d rotation = m.topLeftCorner<3, 3>();
  // Anything but a rotation (scale, shear) would not survive as a quaternion: say so instead of
  // retargeting onto a distorted rig.
  if ((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-3 ||
      rotation.determinant() < 0)
    throw InputError(source, bone_field(bones, i, ".rest"), "is not a rotation plus translation (bone rest matrices have no scale)");
  Eigen::Affine3f rest = Eigen::Affine3f::Identity();
  rest.linear() = rotation.cast<float>();
  rest.translation() = m.topRightCorner<3, 1>().cast<float>();
  return rest;
}

}  // namespace

Rig rig_from_rest_matrices(const std::vector<BoneRest>& bones, const std::string& source) {
  const size_t n = bones.size();
  if (n == 0) throw InputError(source, "bones", "has no bones");
  std::set<std::string> names;
  std::vector<Eigen::Affine3f> rest(n);
  for (size_t i = 0; i < n; ++i) {
    if (bones[i].name.empty()) throw InputError(source, "bones[" + std::to_string(i) + "].name", "is empty");
    if (!names.insert(bones[i].name).second)
      throw InputError(source, "bones[" + std::to_string(i) + "].name", "\"" + bones[i].name + "\" names two bones");
    if (bones[i].parent < -1 || bones[i].parent >= static_cast<int>(n) || bones[i].parent == static_cast<int>(i))
      throw InputError(source, bone_field(bones, i, ".parent"), "is not the index of another bone");
    rest[i] = checked_rest(bones, i, source);
  }
  const std::vector<int> depth = bone_depths(bones, source);
  std::vector<int> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return depth[size_t(a)] < depth[size_t(b)]; });
  std::vector<int> new_index(n);
  for (size_t k = 0; k < n; ++k) new_index[size_t(order[k])] = static_cast<int>(k);

  Rig rig;
  rig.joints.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const size_t i = size_t(order[k]);
    const int parent = bones[i].parent;
    RigJoint& joint = rig.joints[k];
    joint.name = bones[i].name;
    joint.source_index = static_cast<int>(i);
    joint.parent = parent < 0 ? -1 : new_index[size_t(parent)];
    const Eigen::Affine3f local = parent < 0 ? rest[i] : rest[size_t(parent)].inverse() * rest[i];
    joint.rest_translation = local.translation();
    joint.rest_rotation = Eigen::Quaternionf(local.rotation()).normalized();
  }
  return rig;
}

}  // namespace gesturegen
