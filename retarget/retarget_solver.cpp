#include "retarget/retarget_solver.h"

#include <algorithm>
#include <cmath>

#include "core/common/input_error.h"
#include "retarget/rotation_math.h"

namespace gesturegen {

using Eigen::Matrix3f;
using Eigen::Quaternionf;
using Eigen::Vector3f;

namespace {

// Below this elbow bend the arm's plane is too ill-defined to choose the upper-arm twist from;
// above kHingeFullDeg the hinge rule applies fully; in between the twist blends smoothly from the
// shortest arc to the hinge rule, so it never jumps as an arm straightens.
constexpr float kHingeNoneDeg = 8.0f;
constexpr float kHingeFullDeg = 25.0f;
// A rest elbow bent less than this is treated as straight (its bend axis is noise).
constexpr float kRestBendDeg = 10.0f;
float degrees(float radians) { return radians * 180.0f / static_cast<float>(kPi); }

Quaternionf rotation_of(const Eigen::Affine3f& transform) {
  return Quaternionf(transform.rotation()).normalized();
}

// Orthonormal frame with columns primary, secondary (made orthogonal to primary), primary ×
// secondary. Returns false when the two are (nearly) parallel.
bool make_frame(const Vector3f& primary, const Vector3f& secondary, Matrix3f& frame) {
  const Vector3f a = primary.normalized();
  const Vector3f s = secondary - a * a.dot(secondary);
  if (!(primary.norm() > 0) || s.norm() < 1e-4f * std::max(secondary.norm(), 1e-20f)) return false;
  frame.col(0) = a;
  frame.col(1) = s.normalized();
  frame.col(2) = a.cross(frame.col(1));
  return true;
}

float smoothstep(float edge0, float edge1, float x) {
  const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
  return t * t * (3 - 2 * t);
}

// The clip's axes (dataset frame): left −x, up −y, forward +z.
Matrix3f dataset_body_axes() {
  Matrix3f axes;
  axes.col(0) = Vector3f(-1, 0, 0);
  axes.col(1) = Vector3f(0, -1, 0);
  axes.col(2) = Vector3f(0, 0, 1);
  return axes;
}

}  // namespace

std::vector<Quaternionf> JointAnimation::full_pose(const Rig& rig, Eigen::Index frame) const {
  std::vector<Quaternionf> local;
  for (const auto& joint : rig.joints) local.push_back(joint.rest_rotation);
  for (size_t k = 0; k < joints.size(); ++k) local[joints[k]] = rotations[frame][k];
  return local;
}

RetargetSolver::RetargetSolver(const Rig& rig, const BoneMap& map, const std::string& rig_source)
    : rig_(rig) {
  std::vector<std::string> problems;
  for (int j = 0; j < ted10::kJointCount; ++j) {
    mapped_[j] = -1;
    const std::string joint_name(ted10::joint_names()[j]);
    if (!map.joints[j]) {
      if (bone_map_joint_required(j)) problems.push_back(joint_name + " is not mapped");
      continue;
    }
    mapped_[j] = rig.find(*map.joints[j]);
    if (mapped_[j] < 0 && bone_map_joint_required(j))
      problems.push_back(joint_name + " → \"" + *map.joints[j] + "\" is not a joint of the rig");
  }
  auto name = [](int ted) { return std::string(ted10::joint_names()[ted]); };
  auto below = [&](int child, int parent, const char* what) {
    if (mapped_[child] < 0 || mapped_[parent] < 0) return;
    if (mapped_[child] == mapped_[parent] || !rig.is_ancestor(mapped_[parent], mapped_[child]))
      problems.push_back(name(child) + " is not " + what + " " + name(parent) + " in the hierarchy");
  };
  if (problems.empty()) {
    below(ted10::kNeck, ted10::kSpine, "below");
    for (int side = 0; side < 2; ++side) {
      const int shoulder = side == 0 ? ted10::kLeftShoulder : ted10::kRightShoulder;
      below(shoulder, ted10::kSpine, "below");
      below(shoulder + 1, shoulder, "below");
      below(shoulder + 2, shoulder + 1, "below");
      if (rig.is_ancestor(mapped_[shoulder], mapped_[ted10::kNeck]))
        problems.push_back(name(ted10::kNeck) + " hangs from " + name(shoulder));
    }
    if (rig.is_ancestor(mapped_[ted10::kLeftShoulder], mapped_[ted10::kRightShoulder]) ||
        rig.is_ancestor(mapped_[ted10::kRightShoulder], mapped_[ted10::kLeftShoulder]))
      problems.push_back("one shoulder hangs from the other");
  }
  if (problems.empty()) {
    rest_world_position_ = world_positions(rig);
    const auto& p = rest_world_position_;
    float extent = 0;
    for (int j : mapped_)
      if (j >= 0) extent = std::max(extent, (p[j] - p[mapped_[ted10::kSpine]]).norm());
    const float tiny = 1e-4f * extent;
    const std::pair<int, int> solved_vectors[] = {
        {ted10::kSpine, ted10::kNeck}, {ted10::kLeftShoulder, ted10::kLeftElbow},
        {ted10::kLeftElbow, ted10::kLeftWrist}, {ted10::kRightShoulder, ted10::kRightElbow},
        {ted10::kRightElbow, ted10::kRightWrist}, {ted10::kRightShoulder, ted10::kLeftShoulder}};
    for (auto [from, to] : solved_vectors)
      if ((p[mapped_[to]] - p[mapped_[from]]).norm() <= tiny)
        problems.push_back(name(from) + " and " + name(to) + " sit at the same place in the rest pose");
    const Vector3f up = p[mapped_[ted10::kNeck]] - p[mapped_[ted10::kSpine]];
    const Vector3f left = p[mapped_[ted10::kLeftShoulder]] - p[mapped_[ted10::kRightShoulder]];
    Matrix3f frame;
    if (!make_frame(up, left, frame))
      problems.push_back("the shoulders' line is parallel to spine→neck in the rest pose");
    else {
      rig_body_axes_.col(0) = frame.col(1);               // left
      rig_body_axes_.col(1) = frame.col(0);               // up
      rig_body_axes_.col(2) = frame.col(1).cross(frame.col(0));  // forward = left × up
    }
  }
  if (!problems.empty()) {
    std::string joined;
    for (const auto& problem : problems) joined += (joined.empty() ? "" : "; ") + problem;
    throw InputError(rig_source, "bone map", "the rig cannot hold a ted10 humanoid: " + joined);
  }

  const auto rest_world = world_transforms(rig);
  for (const auto& transform : rest_world) rest_world_rotation_.push_back(rotation_of(transform));
  const auto& p = rest_world_position_;
  const int spine = mapped_[ted10::kSpine], neck = mapped_[ted10::kNeck];
  const int shoulders[2] = {mapped_[ted10::kLeftShoulder], mapped_[ted10::kRightShoulder]};

  // Head carrier: the neck bone turns the whole head about the base of the neck, as the clip's
  // neck→nose vector does — unless the shoulders hang from it (then the head bone does).
  auto carries_no_shoulder = [&](int j) {
    return j >= 0 && j != spine && !rig.is_ancestor(j, shoulders[0]) && !rig.is_ancestor(j, shoulders[1]);
  };
  for (int candidate : {neck, mapped_[ted10::kHead], mapped_[ted10::kNose]})
    if (carries_no_shoulder(candidate)) {
      head_carrier_ = candidate;
      break;
    }

  for (int side = 0; side < 2; ++side) {
    // Clavicle: the top of the chain above the upper arm that carries neither the neck nor the
    // other arm.
    for (int j = rig.joints[shoulders[side]].parent;
         j >= 0 && !rig.is_ancestor(j, neck) && !rig.is_ancestor(j, shoulders[1 - side]);
         j = rig.joints[j].parent)
      clavicle_[side] = j;

    // Elbow hinge in the rest pose: the rig's own bend when it has one that does not point
    // backwards, else the axis that bends a straight arm's forearm towards the front (or, for an
    // arm modelled pointing forward, upwards).
    const int elbow = mapped_[side == 0 ? ted10::kLeftElbow : ted10::kRightElbow];
    const int wrist = mapped_[side == 0 ? ted10::kLeftWrist : ted10::kRightWrist];
    const Vector3f upper = (p[elbow] - p[shoulders[side]]).normalized();
    const Vector3f fore = (p[wrist] - p[elbow]).normalized();
    const Vector3f forward = rig_body_axes_.col(2), up = rig_body_axes_.col(1);
    const Vector3f fore_across = fore - upper * upper.dot(fore);
    const float rest_bend = degrees(std::atan2(upper.cross(fore).norm(), upper.dot(fore)));
    Vector3f hinge;
    if (rest_bend > kRestBendDeg && fore_across.normalized().dot(forward) > -0.5f) {
      hinge = upper.cross(fore).normalized();
    } else {
      Vector3f toward = forward - upper * upper.dot(forward);
      if (toward.norm() < 0.2f) toward = up - upper * upper.dot(up);
      hinge = upper.cross(toward.normalized()).normalized();
    }
    hinge_local_[side] = rest_world_rotation_[shoulders[side]].conjugate() * hinge;
  }

  animated_ = {spine, shoulders[0], shoulders[1], mapped_[ted10::kLeftElbow], mapped_[ted10::kRightElbow]};
  for (int j : {head_carrier_, clavicle_[0], clavicle_[1]})
    if (j >= 0) animated_.push_back(j);
  std::sort(animated_.begin(), animated_.end());
}

Matrix3f RetargetSolver::clip_to_rig(CoordinateFrame clip_frame) const {
  return rig_body_axes_ * dataset_body_axes().transpose() *
         frame_rotation(clip_frame, CoordinateFrame::Dataset);
}

std::vector<Quaternionf> RetargetSolver::solve_frame(const FramedPoses& poses, Eigen::Index f) const {
  const PoseSequence& dir_vecs = poses.dir_vecs;
  const Matrix3f to_rig = clip_to_rig(poses.frame);
  const Matrix3f mean_to_rig = clip_to_rig(CoordinateFrame::Dataset);
  auto target = [&](int bone) -> Vector3f {
    return to_rig * Vector3f(bone_vector(dir_vecs, f, bone)).normalized();
  };
  auto mean = [&](int bone) -> Vector3f {
    return mean_to_rig * ted10::mean_dir_vec()[bone].normalized();
  };

  std::vector<Quaternionf> local;
  for (const auto& joint : rig_.joints) local.push_back(joint.rest_rotation);
  std::vector<Eigen::Affine3f> world = world_transforms(rig_, &local);
  auto position = [&](int j) -> Vector3f { return world[j].translation(); };
  auto turn = [&](int j, const Quaternionf& rotation) {
    turn_joint_in_world(rig_, world, local, j, rotation);
    world = world_transforms(rig_, &local);
  };

  const int spine = mapped_[ted10::kSpine], neck = mapped_[ted10::kNeck];
  const int shoulder[2] = {mapped_[ted10::kLeftShoulder], mapped_[ted10::kRightShoulder]};
  const int elbow[2] = {mapped_[ted10::kLeftElbow], mapped_[ted10::kRightElbow]};
  const int wrist[2] = {mapped_[ted10::kLeftWrist], mapped_[ted10::kRightWrist]};
  const int neck_to_shoulder_bone[2] = {3, 6}, upper_bone[2] = {4, 7}, fore_bone[2] = {5, 8};

  // Spine: spine→neck exactly along the clip's; the shoulder line turns about it as the clip's.
  {
    const Vector3f now_up = position(neck) - position(spine);
    const Vector3f now_left = position(shoulder[0]) - position(shoulder[1]);
    const Vector3f want_up = target(0), want_left = target(3) - target(6);
    Matrix3f now, want;
    if (make_frame(now_up, now_left, now) && make_frame(want_up, want_left, want))
      turn(spine, Quaternionf(Matrix3f(want * now.transpose())));
    else
      turn(spine, Quaternionf::FromTwoVectors(now_up, want_up));
  }

  // Head: the clip's head rotation relative to the mean pose, on top of the rest orientation.
  if (head_carrier_ >= 0) {
    Matrix3f now, rest;
    if (make_frame(target(1), target(2), now) && make_frame(mean(1), mean(2), rest)) {
      const Quaternionf head(Matrix3f(now * rest.transpose()));
      const Quaternionf wanted = head * rest_world_rotation_[head_carrier_];
      turn(head_carrier_, wanted * rotation_of(world[head_carrier_]).conjugate());
    }
  }

  for (int side = 0; side < 2; ++side) {
    // Clavicle: its vector to the shoulder joint swings as the clip's neck→shoulder does.
    if (const int clavicle = clavicle_[side]; clavicle >= 0) {
      const Quaternionf swing =
          Quaternionf::FromTwoVectors(mean(neck_to_shoulder_bone[side]), target(neck_to_shoulder_bone[side]));
      const Vector3f rest_vector = rest_world_position_[shoulder[side]] - rest_world_position_[clavicle];
      turn(clavicle, Quaternionf::FromTwoVectors(position(shoulder[side]) - position(clavicle),
                                                 swing * rest_vector));
    }

    // Upper arm: exactly along the clip's, twisted so the elbow hinge is normal to the arm plane.
    const Vector3f want_upper = target(upper_bone[side]);
    const Vector3f want_fore = target(fore_bone[side]);
    const Quaternionf aim =
        Quaternionf::FromTwoVectors(position(elbow[side]) - position(shoulder[side]), want_upper);
    Quaternionf upper_turn = aim;
    const Vector3f plane_normal = want_upper.cross(want_fore);
    const float bend = degrees(std::atan2(plane_normal.norm(), want_upper.dot(want_fore)));
    const float weight = smoothstep(kHingeNoneDeg, kHingeFullDeg, bend);
    if (weight > 0) {
      const Vector3f axis = want_upper.normalized();
      Vector3f hinge = aim * (rotation_of(world[shoulder[side]]) * hinge_local_[side]);
      hinge -= axis * axis.dot(hinge);
      const Vector3f wanted_hinge = plane_normal.normalized();
      const float twist = std::atan2(axis.dot(hinge.cross(wanted_hinge)), hinge.dot(wanted_hinge));
      upper_turn = Quaternionf(Eigen::AngleAxisf(weight * twist, axis)) * aim;
    }
    turn(shoulder[side], upper_turn);

    // Forearm: exactly along the clip's.
    turn(elbow[side], Quaternionf::FromTwoVectors(position(wrist[side]) - position(elbow[side]), want_fore));
  }
  return local;
}

JointAnimation RetargetSolver::solve(const FramedPoses& poses) const {
  JointAnimation animation;
  animation.joints = animated_;
  animation.fps = poses.fps;
  for (Eigen::Index f = 0; f < poses.frame_count(); ++f) {
    const std::vector<Quaternionf> local = solve_frame(poses, f);
    std::vector<Quaternionf> row;
    for (size_t k = 0; k < animated_.size(); ++k) {
      const Quaternionf& previous =
          animation.rotations.empty() ? rig_.joints[animated_[k]].rest_rotation : animation.rotations.back()[k];
      row.push_back(in_hemisphere_of(local[animated_[k]], previous));
    }
    animation.rotations.push_back(std::move(row));
  }
  return animation;
}

}  // namespace gesturegen
