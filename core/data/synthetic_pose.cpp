#include "core/data/synthetic_pose.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

namespace gesturegen {

namespace {

constexpr double kDegrees = M_PI / 180.0;
const Eigen::Vector3d kDown(0, 1, 0);
const Eigen::Vector3d kForward(0, 0, 1);

// The torso as a box around the spine→neck bone (spine at the origin, up −y), mean-length units.
constexpr double kTorsoHalfWidth = 0.16, kTorsoTop = -0.30, kTorsoBottom = 0.20;
constexpr double kTorsoFront = 0.10, kTorsoBack = -0.12;
constexpr double kWristBehindLimit = -0.05;

Eigen::Vector3d outward(Side side) { return side == Side::Left ? Eigen::Vector3d(-1, 0, 0) : Eigen::Vector3d(1, 0, 0); }

struct ArmGeometry {
  Eigen::Vector3d shoulder, elbow, wrist;
};

Eigen::Vector3d shoulder_direction(Side side, double shrug) {
  const Eigen::Vector3f& mean = ted10::mean_dir_vec()[side == Side::Left ? 3 : 6];
  Eigen::Vector3d d = mean.cast<double>();
  d.y() -= 0.25 * shrug;  // raised shoulders: the clavicle points less downward
  return d.normalized();
}

void arm_vectors(const ArmAngles& arm, Side side, Eigen::Vector3d& upper, Eigen::Vector3d& fore) {
  const double el = arm.elevation * kDegrees, az = arm.azimuth * kDegrees;
  const Eigen::Vector3d out = outward(side);
  const Eigen::Vector3d horizontal = std::cos(az) * kForward + std::sin(az) * out;
  upper = std::cos(el) * kDown + std::sin(el) * horizontal;
  const Eigen::Vector3d rise = -std::sin(el) * kDown + std::cos(el) * horizontal;  // ∂u/∂el, ⊥ u
  const Eigen::Vector3d medial_axis = upper.cross(rise);  // for the left arm this points to +x (the midline)
  const Eigen::Vector3d medial = side == Side::Left ? medial_axis : Eigen::Vector3d(-medial_axis);
  const double sw = arm.swivel * kDegrees;
  const Eigen::Vector3d fold = std::cos(sw) * rise + std::sin(sw) * medial;
  const double flex = arm.elbow * kDegrees;
  fore = (std::cos(flex) * upper + std::sin(flex) * fold).normalized();
  upper.normalize();
}

ArmGeometry arm_geometry(const ArmAngles& arm, Side side, double shrug) {
  const auto& bones = ted10::bones();
  ArmGeometry g;
  const Eigen::Vector3d neck(0, -bones[0].mean_length, 0);
  g.shoulder = neck + bones[3].mean_length * shoulder_direction(side, shrug);
  Eigen::Vector3d upper, fore;
  arm_vectors(arm, side, upper, fore);
  g.elbow = g.shoulder + bones[4].mean_length * upper;
  g.wrist = g.elbow + bones[5].mean_length * fore;
  return g;
}

bool inside_torso(const Eigen::Vector3d& p) {
  return std::abs(p.x()) < kTorsoHalfWidth && p.y() > kTorsoTop && p.y() < kTorsoBottom && p.z() > kTorsoBack &&
         p.z() < kTorsoFront;
}

ArmAngles blend(const ArmAngles& a, const ArmAngles& b, double w) {
  return {a.elevation + w * (b.elevation - a.elevation), a.azimuth + w * (b.azimuth - a.azimuth),
          a.elbow + w * (b.elbow - a.elbow), a.swivel + w * (b.swivel - a.swivel)};
}

Eigen::Matrix3d torso_rotation(const SyntheticPose& pose) {
  // Forward lean turns up (−y) towards +z: about +x by −lean. Side lean towards the left (−x):
  // about z.
  return (Eigen::AngleAxisd(pose.lean_side * kDegrees, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(-pose.lean_forward * kDegrees, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace

ArmAngles clamp_to_range(const ArmAngles& arm) {
  return {std::clamp(arm.elevation, 0.0, 120.0), std::clamp(arm.azimuth, -35.0, 100.0),
          std::clamp(arm.elbow, 0.0, 145.0), std::clamp(arm.swivel, -30.0, 60.0)};
}

bool arm_is_plausible(const ArmAngles& arm, Side side) {
  const ArmGeometry g = arm_geometry(arm, side, 0.0);
  if (g.wrist.z() < kWristBehindLimit) return false;
  for (int i = 1; i <= 8; ++i) {
    const double t = i / 8.0;
    if (inside_torso(g.shoulder + t * (g.elbow - g.shoulder))) return false;
    if (inside_torso(g.elbow + t * (g.wrist - g.elbow))) return false;
  }
  return true;
}

ArmAngles make_plausible(const ArmAngles& arm, Side side, const ArmAngles& fallback) {
  const ArmAngles clamped = clamp_to_range(arm);
  if (arm_is_plausible(clamped, side)) return clamped;
  for (int step = 1; step <= 10; ++step) {
    const ArmAngles candidate = blend(clamped, fallback, step / 10.0);
    if (arm_is_plausible(candidate, side)) return candidate;
  }
  return fallback;
}

JointPositions synthetic_joint_positions(const SyntheticPose& pose) {
  const auto& bones = ted10::bones();
  const Eigen::Matrix3d torso = torso_rotation(pose);
  JointPositions joints;
  const Eigen::Vector3d neck(0, -bones[0].mean_length, 0);
  joints[ted10::kSpine] = Eigen::Vector3f::Zero();
  joints[ted10::kNeck] = (torso * neck).cast<float>();

  const Eigen::Matrix3d head = torso *
                               Eigen::AngleAxisd(-pose.head_yaw * kDegrees, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                               Eigen::AngleAxisd(-pose.head_pitch * kDegrees, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const auto& mean = ted10::mean_dir_vec();
  const Eigen::Vector3d to_nose = Eigen::Vector3d(0, mean[1].y(), mean[1].z()).normalized();
  const Eigen::Vector3d to_head = Eigen::Vector3d(0, mean[2].y(), mean[2].z()).normalized();
  joints[ted10::kNose] = joints[ted10::kNeck] + (bones[1].mean_length * head * to_nose).cast<float>();
  joints[ted10::kHead] = joints[ted10::kNose] + (bones[2].mean_length * head * to_head).cast<float>();

  for (Side side : {Side::Left, Side::Right}) {
    const ArmGeometry g = arm_geometry(side == Side::Left ? pose.left : pose.right, side, pose.shrug);
    const int first = side == Side::Left ? ted10::kLeftShoulder : ted10::kRightShoulder;
    joints[first] = (torso * g.shoulder).cast<float>();
    joints[first + 1] = (torso * g.elbow).cast<float>();
    joints[first + 2] = (torso * g.wrist).cast<float>();
  }
  return joints;
}

Eigen::Matrix<float, 1, ted10::kPoseDims> synthetic_dir_vecs(const SyntheticPose& pose) {
  return direction_vectors(synthetic_joint_positions(pose), "synthetic pose");
}

}  // namespace gesturegen
