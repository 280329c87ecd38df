#include "retarget/hand_torso_contact.h"

#include <algorithm>
#include <cmath>

#include "retarget/rotation_math.h"
#include "retarget/torso_volume.h"

namespace gesturegen {

using Eigen::Vector3f;

namespace {

constexpr size_t kPointsPerPart = 64;

// Solid angle of triangle (a, b, c) seen from the origin (van Oosterom & Strackee 1983).
double solid_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double la = a.norm(), lb = b.norm(), lc = c.norm();
  const double numerator = a.dot(b.cross(c));
  const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
  return 2 * std::atan2(numerator, denominator);
}

std::vector<size_t> spread(const SkinnedMesh& mesh, const std::vector<size_t>& candidates, size_t count) {
  std::vector<size_t> chosen;
  if (candidates.empty()) return chosen;
  std::vector<float> nearest(candidates.size(), std::numeric_limits<float>::infinity());
  size_t pick = 0;
  while (chosen.size() < std::min(count, candidates.size())) {
    chosen.push_back(candidates[pick]);
    const Vector3f& p = mesh.rest_positions[candidates[pick]];
    for (size_t i = 0; i < candidates.size(); ++i)
      nearest[i] = std::min(nearest[i], (mesh.rest_positions[candidates[i]] - p).norm());
    pick = static_cast<size_t>(std::max_element(nearest.begin(), nearest.end()) - nearest.begin());
  }
  return chosen;
}

}  // namespace

HandTorsoContact measure_hand_torso_contact(const RetargetSolver& solver, const SkinnedMesh& mesh,
                                            const JointAnimation& animation) {
  const Rig& rig = solver.rig();
  HandTorsoContact result;
  std::vector<bool> torso(rig.joints.size(), false);
  for (int j : TorsoVolume::torso_joints(solver)) torso[j] = true;
  std::vector<std::array<int, 3>> triangles;
  for (const auto& t : mesh.triangles) {
    bool touches = false;
    for (int corner : t) {
      const int j = mesh.dominant_joint(static_cast<size_t>(corner));
      touches = touches || (j >= 0 && torso[j]);
    }
    if (touches) triangles.push_back(t);
  }
  std::vector<size_t> hand, forearm;
  for (int side = 0; side < 2; ++side) {
    const int elbow = solver.joint_of(side == 0 ? ted10::kLeftElbow : ted10::kRightElbow);
    const int wrist = solver.joint_of(side == 0 ? ted10::kLeftWrist : ted10::kRightWrist);
    std::vector<size_t> hand_candidates, forearm_candidates;
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
      const int j = mesh.dominant_joint(v);
      if (j < 0 || !rig.is_ancestor(elbow, j)) continue;
      (rig.is_ancestor(wrist, j) ? hand_candidates : forearm_candidates).push_back(v);
    }
    for (size_t v : spread(mesh, hand_candidates, kPointsPerPart)) hand.push_back(v);
    for (size_t v : spread(mesh, forearm_candidates, kPointsPerPart)) forearm.push_back(v);
  }
  if (triangles.empty() || (hand.empty() && forearm.empty())) return result;

  const auto rest_world = world_transforms(rig);
  for (Eigen::Index f = 0; f < animation.frame_count(); ++f) {
    const std::vector<Eigen::Quaternionf> pose = animation.full_pose(rig, f);
    const std::vector<Vector3f> skinned = skin_vertices(mesh, rest_world, world_transforms(rig, &pose));
    Eigen::AlignedBox3f torso_box;
    for (const auto& t : triangles)
      for (int corner : t) torso_box.extend(skinned[corner]);
    auto any_inside = [&](const std::vector<size_t>& points) {
      for (size_t v : points) {
        const Vector3f& p = skinned[v];
        if (!torso_box.contains(p)) continue;
        double total = 0;
        for (const auto& t : triangles)
          total += solid_angle((skinned[t[0]] - p).cast<double>(), (skinned[t[1]] - p).cast<double>(),
                               (skinned[t[2]] - p).cast<double>());
        if (std::abs(total / (4 * kPi)) > 0.5) return true;
      }
      return false;
    };
    ++result.frames;
    if (any_inside(hand)) ++result.frames_with_hand_inside;
    if (any_inside(forearm)) ++result.frames_with_forearm_inside;
  }
  return result;
}

double wrist_jitter(const RetargetSolver& solver, const JointAnimation& animation) {
  const Rig& rig = solver.rig();
  const int wrists[2] = {solver.joint_of(ted10::kLeftWrist), solver.joint_of(ted10::kRightWrist)};
  std::vector<std::array<Vector3f, 2>> track;
  for (Eigen::Index f = 0; f < animation.frame_count(); ++f) {
    const std::vector<Eigen::Quaternionf> pose = animation.full_pose(rig, f);
    const auto positions = world_positions(rig, &pose);
    track.push_back({positions[wrists[0]], positions[wrists[1]]});
  }
  double sum = 0;
  size_t count = 0;
  for (size_t f = 1; f + 1 < track.size(); ++f)
    for (int side = 0; side < 2; ++side) {
      sum += (track[f + 1][side] - 2 * track[f][side] + track[f - 1][side]).squaredNorm();
      ++count;
    }
  return count ? std::sqrt(sum / static_cast<double>(count)) : 0;
}

double largest_arm_direction_change_deg(const RetargetSolver& solver, const JointAnimation& a, const JointAnimation& b,
                                        const std::vector<bool>* only) {
  const Rig& rig = solver.rig();
  const std::pair<int, int> segments[] = {{ted10::kLeftShoulder, ted10::kLeftElbow}, {ted10::kLeftElbow, ted10::kLeftWrist},
                                          {ted10::kRightShoulder, ted10::kRightElbow}, {ted10::kRightElbow, ted10::kRightWrist}};
  double worst = 0;
  for (Eigen::Index f = 0; f < std::min(a.frame_count(), b.frame_count()); ++f) {
    if (only && !(*only)[static_cast<size_t>(f)]) continue;
    const auto pose_a = a.full_pose(rig, f), pose_b = b.full_pose(rig, f);
    const auto pa = world_positions(rig, &pose_a), pb = world_positions(rig, &pose_b);
    for (auto [from, to] : segments) {
      const Vector3f u = pa[solver.joint_of(to)] - pa[solver.joint_of(from)];
      const Vector3f v = pb[solver.joint_of(to)] - pb[solver.joint_of(from)];
      worst = std::max(worst, std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / kPi);
    }
  }
  return worst;
}

}  // namespace gesturegen
