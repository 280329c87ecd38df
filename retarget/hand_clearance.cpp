#include "retarget/hand_clearance.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "retarget/rotation_math.h"

namespace gesturegen {

using Eigen::Quaternionf;
using Eigen::Vector3f;

namespace {

constexpr size_t kMeshPointsPerArm = 192;
constexpr size_t kMinArmVertices = 20;
constexpr float kMarginShoulderWidths = 0.05f;
// Kept between a point and the torso's outline: the outline runs through the mesh's vertices, the
// surface between them (and between slices) can lie a few millimetres further out.
constexpr float kSkinShoulderWidths = 0.02f;
constexpr float kAxisRadiusShoulderWidths = 0.09f;
constexpr float kHandLengthForearms = 0.45f;  // a hand without finger joints: this × the forearm
constexpr int kIterations = 60;
constexpr float kSteadinessShoulderWidths = 0.03f;  // √μ: a turn away from the last frame's correction
constexpr float kRegularisationShoulderWidths = 0.03f;  // √λ: 1 rad of turn weighs as 0.01 W of shortfall
constexpr float kLargestStepRad = 0.05f;

// c + ramp(c): unchanged beyond the margin, 0 deep inside, smooth in between (C¹ at ±margin).
float target_clearance(float c, float margin) {
  if (c >= margin) return c;
  if (c <= -margin) return 0;
  return c + (margin - c) * (margin - c) / (4 * margin);
}

// Two unit vectors perpendicular to `axis` and to each other.
std::pair<Vector3f, Vector3f> perpendicular_basis(const Vector3f& axis) {
  const Vector3f helper = std::abs(axis.x()) < 0.9f ? Vector3f::UnitX() : Vector3f::UnitY();
  const Vector3f a = axis.cross(helper).normalized();
  return {a, axis.cross(a).normalized()};
}

Quaternionf rotation_vector(const Vector3f& omega) {
  const float angle = omega.norm();
  return angle > 0 ? Quaternionf(Eigen::AngleAxisf(angle, omega / angle)) : Quaternionf::Identity();
}

}  // namespace

HandClearance::HandClearance(const RetargetSolver& solver, const SkinnedMesh* mesh)
    : solver_(solver), torso_(TorsoVolume::fit(solver, mesh)), rest_world_(world_transforms(solver.rig())) {
  const Rig& rig = solver.rig();
  const float width = torso_.shoulder_width();
  margin_ = kMarginShoulderWidths * width;
  skin_ = kSkinShoulderWidths * width;
  for (int side = 0; side < 2; ++side) {
    const int elbow = solver.joint_of(side == 0 ? ted10::kLeftElbow : ted10::kRightElbow);
    const int wrist = solver.joint_of(side == 0 ? ted10::kLeftWrist : ted10::kRightWrist);
    std::vector<size_t> candidates;
    if (mesh)
      for (size_t v = 0; v < mesh->vertex_count(); ++v) {
        const int j = mesh->dominant_joint(v);
        if (j >= 0 && rig.is_ancestor(elbow, j)) candidates.push_back(v);
      }
    std::vector<ArmPoint>& points = points_[side];
    if (candidates.size() >= kMinArmVertices) {
      // Farthest-point sampling from the vertex farthest from the elbow: spread over the limb.
      const Vector3f elbow_at = rest_world_[elbow].translation();
      std::vector<float> nearest(candidates.size(), std::numeric_limits<float>::infinity());
      size_t pick = 0;
      for (size_t i = 0; i < candidates.size(); ++i)
        if ((mesh->rest_positions[candidates[i]] - elbow_at).norm() >
            (mesh->rest_positions[candidates[pick]] - elbow_at).norm())
          pick = i;
      while (points.size() < std::min(kMeshPointsPerArm, candidates.size())) {
        const size_t v = candidates[pick];
        points.push_back({mesh->rest_positions[v], mesh->dominant_joint(v), 0.0f});
        for (size_t i = 0; i < candidates.size(); ++i)
          nearest[i] = std::min(nearest[i], (mesh->rest_positions[candidates[i]] - mesh->rest_positions[v]).norm());
        pick = static_cast<size_t>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
      }
    } else {
      const Vector3f e = rest_world_[elbow].translation(), w = rest_world_[wrist].translation();
      Vector3f hand_end = w + kHandLengthForearms * (w - e);
      float reach = 0;
      for (int j = 0; j < static_cast<int>(rig.joints.size()); ++j)
        if (j != wrist && rig.is_ancestor(wrist, j) && (rest_world_[j].translation() - w).norm() > reach) {
          reach = (rest_world_[j].translation() - w).norm();
          hand_end = rest_world_[j].translation();
        }
      if (reach < 0.2f * (w - e).norm()) hand_end = w + kHandLengthForearms * (w - e);
      const float radius = kAxisRadiusShoulderWidths * width;
      for (int i = 1; i <= 6; ++i) points.push_back({e + (w - e) * (static_cast<float>(i) / 6), elbow, radius});
      for (int i = 1; i <= 4; ++i) points.push_back({w + (hand_end - w) * (static_cast<float>(i) / 4), wrist, radius});
    }
  }
}

float HandClearance::clear_arm(int side, const TorsoVolume::Posed& torso, std::vector<Quaternionf>& local,
                               ArmCorrection& previous) const {
  const Rig& rig = solver_.rig();
  const int shoulder = solver_.joint_of(side == 0 ? ted10::kLeftShoulder : ted10::kRightShoulder);
  const int elbow = solver_.joint_of(side == 0 ? ted10::kLeftElbow : ted10::kRightElbow);
  const int wrist = solver_.joint_of(side == 0 ? ted10::kLeftWrist : ted10::kRightWrist);
  const std::vector<ArmPoint>& points = points_[side];

  const std::vector<Quaternionf> solved = local;  // the pose as the clip wants it
  std::vector<Eigen::Affine3f> world = world_transforms(rig, &local);
  auto place = [&](const ArmPoint& point) -> Vector3f {
    return world[point.joint] * (rest_world_[point.joint].inverse() * point.rest);
  };
  std::vector<float> target(points.size());
  bool touching = false;
  for (size_t i = 0; i < points.size(); ++i) {
    const float c = torso.clearance(place(points[i])).distance - points[i].radius - skin_;
    target[i] = std::isfinite(c) ? target_clearance(c, margin_) : c;
    touching = touching || c < margin_;
  }
  if (!touching) {
    previous = {};
    return 0;
  }

  // The correction x: turns of the upper arm about the shoulder (U·x[0..1], perpendicular to the
  // solved upper arm) and of the forearm about the elbow (F·x[2..3], perpendicular to the solved
  // forearm, carried by the upper arm's turn), world frame. It minimises
  //   λ |x|² + Σ max(0, target_i − clearance_i(x))²
  // by Gauss–Newton from the last frame's correction, so consecutive frames take the same branch.
  const Vector3f s0 = world[shoulder].translation(), e0 = world[elbow].translation(), w0 = world[wrist].translation();
  const Vector3f upper0 = (e0 - s0).normalized(), fore0 = (w0 - e0).normalized();
  // Named variables, not structured bindings: the lambdas below capture them, which C++17 allows
  // only for variables (g++ accepts bindings anyway; clang, which builds the fuzzers, does not).
  const std::pair<Vector3f, Vector3f> upper_axes = perpendicular_basis(upper0), fore_axes = perpendicular_basis(fore0);
  const Vector3f u0 = upper_axes.first, u1 = upper_axes.second, f0 = fore_axes.first, f1 = fore_axes.second;
  const Eigen::Vector4f last(previous.upper.dot(u0), previous.upper.dot(u1), previous.fore.dot(f0), previous.fore.dot(f1));
  Eigen::Vector4f x = last;
  const float width = torso_.shoulder_width();
  const float lambda = (kRegularisationShoulderWidths * width) * (kRegularisationShoulderWidths * width);
  const float mu = previous.active ? (kSteadinessShoulderWidths * width) * (kSteadinessShoulderWidths * width) : 0.0f;
  Quaternionf upper_turn;
  auto pose = [&](const Eigen::Vector4f& at) {
    local = solved;
    world = world_transforms(rig, &local);
    upper_turn = rotation_vector(at[0] * u0 + at[1] * u1);
    turn_joint_in_world(rig, world, local, shoulder, upper_turn);
    world = world_transforms(rig, &local);
    turn_joint_in_world(rig, world, local, elbow, upper_turn * rotation_vector(at[2] * f0 + at[3] * f1) * upper_turn.conjugate());
    world = world_transforms(rig, &local);
  };
  // The objective at the pose `pose` last set, and its Gauss–Newton system.
  auto evaluate = [&](const Eigen::Vector4f& at, Eigen::Matrix4f* normal, Eigen::Vector4f* gradient) {
    pose(at);
    const Vector3f s = world[shoulder].translation(), e = world[elbow].translation();
    const Vector3f g0 = upper_turn * f0, g1 = upper_turn * f1;
    float objective = lambda * at.squaredNorm() + mu * (at - last).squaredNorm();
    if (normal) *normal = (lambda + mu) * Eigen::Matrix4f::Identity();
    if (gradient) *gradient = -lambda * at - mu * (at - last);
    for (size_t i = 0; i < points.size(); ++i) {
      if (!std::isfinite(target[i])) continue;
      const Vector3f p = place(points[i]);
      const TorsoClearance here = torso.clearance(p);
      if (!std::isfinite(here.distance)) continue;
      const float shortfall = target[i] - (here.distance - points[i].radius - skin_);
      if (!(shortfall > 0)) continue;
      objective += shortfall * shortfall;
      if (!normal) continue;
      // d(clearance) = n · (ω × r) = ω · (r × n) for a turn ω about the shoulder or the elbow.
      const Vector3f about_shoulder = (p - s).cross(here.outward), about_elbow = (p - e).cross(here.outward);
      const Eigen::Vector4f row(about_shoulder.dot(u0), about_shoulder.dot(u1), about_elbow.dot(g0), about_elbow.dot(g1));
      *normal += row * row.transpose();
      *gradient += row * shortfall;
    }
    return objective;
  };
  for (int iteration = 0; iteration < kIterations; ++iteration) {
    Eigen::Matrix4f normal;
    Eigen::Vector4f gradient;
    const float objective = evaluate(x, &normal, &gradient);
    Eigen::Vector4f step = normal.ldlt().solve(gradient);
    if (!step.allFinite()) break;
    if (step.norm() > kLargestStepRad) step *= kLargestStepRad / step.norm();
    // Backtracking: the hinge makes the linear model optimistic where points leave the torso.
    bool improved = false;
    for (int halving = 0; halving < 10 && !improved; ++halving, step *= 0.5f)
      if (evaluate(x + step, nullptr, nullptr) < objective) {
        x += step;
        improved = true;
      }
    if (!improved || step.norm() < 1e-5f) break;
  }
  pose(x);
  previous.upper = x[0] * u0 + x[1] * u1;
  previous.fore = x[2] * f0 + x[3] * f1;
  previous.active = true;
  const Vector3f upper_after = (world[elbow].translation() - world[shoulder].translation()).normalized();
  const Vector3f fore_after = (world[wrist].translation() - world[elbow].translation()).normalized();
  auto angle = [](const Vector3f& a, const Vector3f& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); };
  return std::max(angle(upper0, upper_after), angle(fore0, fore_after));
}

HandClearanceReport HandClearance::apply(JointAnimation& animation) const {
  const Rig& rig = solver_.rig();
  HandClearanceReport report;
  report.frames = animation.frame_count();
  std::array<ArmCorrection, 2> previous;  // each arm's correction on the last frame
  for (Eigen::Index f = 0; f < animation.frame_count(); ++f) {
    std::vector<Quaternionf> local = animation.full_pose(rig, f);
    const TorsoVolume::Posed torso = torso_.posed(world_transforms(rig, &local));
    float turned = 0;
    for (int side = 0; side < 2; ++side) turned = std::max(turned, clear_arm(side, torso, local, previous[side]));
    if (turned <= 0) continue;
    ++report.frames_adjusted;
    report.largest_turn_deg = std::max(report.largest_turn_deg, turned * 180.0f / static_cast<float>(kPi));
    for (size_t k = 0; k < animation.joints.size(); ++k)
      animation.rotations[f][k] = in_hemisphere_of(local[animation.joints[k]], animation.rotations[f][k]);
  }
  return report;
}

}  // namespace gesturegen
