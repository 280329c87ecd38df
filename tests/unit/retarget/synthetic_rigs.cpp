#include "synthetic_rigs.h"

#include <map>

namespace gesturegen::test {

using Eigen::Quaternionf;
using Eigen::Vector3f;

namespace {

struct Spec {
  std::string name, parent;
  Vector3f position;  // canonical body frame, metres
};

Vector3f rotate_arm(const Vector3f& shoulder, const Vector3f& point, bool a_pose, float side) {
  if (!a_pose) return point;
  // 45° down about the forward axis, about the shoulder joint.
  const Eigen::AngleAxisf down(side * -0.785398f, Vector3f::UnitZ());
  return shoulder + down * (point - shoulder);
}

}  // namespace

SyntheticRig make_synthetic_rig(const SyntheticRigOptions& o) {
  std::vector<Spec> specs = {
      {"hips", "", {0, 1.00f, 0}},
      {"spine", "hips", {0, 1.10f, -0.01f}},
  };
  std::string chest_parent = "spine";
  if (o.extra_spine) {
    specs.push_back({"spine.001", "spine", {0, 1.22f, 0.00f}});
    specs.push_back({"spine.002", "spine.001", {0, 1.32f, -0.01f}});
    chest_parent = "spine.002";
  }
  specs.push_back({"chest", chest_parent, {0, 1.40f, 0.0f}});
  specs.push_back({"neck", "chest", {0, 1.55f, 0.01f}});
  specs.push_back({"head", "neck", {0, 1.65f, 0.03f}});
  specs.push_back({"head_end", "head", {0, 1.85f, 0.03f}});
  for (float side : {1.0f, -1.0f}) {
    const std::string s = side > 0 ? ".L" : ".R";
    const Vector3f shoulder(side * 0.18f, 1.50f, 0);
    std::string parent = "chest";
    if (o.clavicles) {
      specs.push_back({"clavicle" + s, "chest", {side * 0.03f, 1.49f, 0.03f}});
      parent = "clavicle" + s;
    }
    specs.push_back({"upper_arm" + s, parent, shoulder});
    const float bend = o.rest_elbow_bend_deg * 3.14159265f / 180;
    const Vector3f elbow(side * 0.46f, 1.50f, 0);
    const Vector3f wrist = elbow + Vector3f(side * 0.26f * std::cos(bend), 0, 0.26f * std::sin(bend));
    std::string forearm_parent = "upper_arm" + s;
    if (o.twist_bones) {
      specs.push_back({"upper_arm_twist" + s, "upper_arm" + s, rotate_arm(shoulder, {side * 0.32f, 1.5f, 0}, o.a_pose, side)});
      forearm_parent = "upper_arm_twist" + s;
    }
    specs.push_back({"forearm" + s, forearm_parent, rotate_arm(shoulder, elbow, o.a_pose, side)});
    std::string hand_parent = "forearm" + s;
    if (o.twist_bones) {
      specs.push_back({"forearm_twist" + s, "forearm" + s, rotate_arm(shoulder, (elbow + wrist) / 2, o.a_pose, side)});
      hand_parent = "forearm_twist" + s;
    }
    specs.push_back({"hand" + s, hand_parent, rotate_arm(shoulder, wrist, o.a_pose, side)});
    specs.push_back({"finger" + s, "hand" + s, rotate_arm(shoulder, wrist + Vector3f(side * 0.08f, 0, 0), o.a_pose, side)});
    specs.push_back({"thigh" + s, "hips", {side * 0.1f, 0.95f, 0}});
    specs.push_back({"shin" + s, "thigh" + s, {side * 0.1f, 0.5f, 0}});
  }

  std::mt19937 rng(o.seed);
  std::normal_distribution<float> normal;
  std::map<std::string, int> index;
  std::vector<Vector3f> world_position;
  std::vector<Quaternionf> world_rotation;
  SyntheticRig out;
  for (const Spec& spec : specs) {
    const Vector3f p = o.facing * (spec.position * o.scale);
    // Each joint's own axes: the rig's choice, which the solver must not depend on.
    Quaternionf q = Quaternionf::Identity();
    const int parent = spec.parent.empty() ? -1 : index.at(spec.parent);
    if (o.orientation == SyntheticRigOptions::Orientation::Random) {
      q = Quaternionf(normal(rng), normal(rng), normal(rng), normal(rng)).normalized();
    } else if (o.orientation == SyntheticRigOptions::Orientation::AlongBone && parent >= 0) {
      // Blender's convention: a bone's local +y runs from its head to its tail; here the tail
      // is taken as the direction from the parent towards this joint.
      const Vector3f along = (p - world_position[parent]).normalized();
      q = Quaternionf::FromTwoVectors(Vector3f::UnitY(), along);
    }
    RigJoint joint;
    joint.name = spec.name;
    joint.parent = parent;
    joint.source_index = static_cast<int>(out.rig.joints.size());
    if (parent < 0) {
      joint.rest_scale = Vector3f::Constant(o.root_scale);
      joint.rest_translation = p;
      joint.rest_rotation = q;
    } else {
      const float parent_scale = parent == 0 ? o.root_scale : 1.0f;
      const Quaternionf& pq = world_rotation[parent];
      joint.rest_rotation = pq.conjugate() * q;
      // world = parent_world · (T · R · S): the parent's scale applies to this translation
      joint.rest_translation = pq.conjugate() * (p - world_position[parent]) / parent_scale;
      if (parent != 0) joint.rest_translation /= o.root_scale;  // root scale carries down the tree
    }
    index[spec.name] = static_cast<int>(out.rig.joints.size());
    world_position.push_back(p);
    world_rotation.push_back(q);
    out.rig.joints.push_back(joint);
  }
  out.map = detect_bone_map(out.rig.addresses(), "synthetic");
  out.left = o.facing * Vector3f::UnitX();
  out.up = o.facing * Vector3f::UnitY();
  out.forward = o.facing * Vector3f::UnitZ();
  return out;
}

std::vector<Eigen::Matrix4f> test_fk(const Rig& rig, const std::vector<Quaternionf>& local) {
  std::vector<Eigen::Matrix4f> world(rig.joints.size());
  for (size_t j = 0; j < rig.joints.size(); ++j) {
    const RigJoint& joint = rig.joints[j];
    Eigen::Matrix4f m = Eigen::Matrix4f::Identity();
    m.topLeftCorner<3, 3>() = local[j].normalized().toRotationMatrix() * joint.rest_scale.asDiagonal();
    m.topRightCorner<3, 1>() = joint.rest_translation;
    world[j] = joint.parent < 0 ? m : Eigen::Matrix4f(world[joint.parent] * m);
  }
  return world;
}

}  // namespace gesturegen::test
