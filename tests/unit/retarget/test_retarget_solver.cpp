// The retargeting rule of DESIGN §8, checked with the tests' own FK (synthetic_rigs.cpp) on rigs
// with twist bones, clavicles, extra spine bones, odd facing, scale and bone orientations.
#include <algorithm>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/skeleton/normalisation.h"
#include "retarget/retarget_solver.h"
#include "synthetic_rigs.h"

namespace gesturegen {
namespace {

using Eigen::Quaternionf;
using Eigen::Vector3f;
using test::SyntheticRigOptions;
using Orientation = SyntheticRigOptions::Orientation;

constexpr float kPi = 3.14159265358979f;

float angle_deg(const Vector3f& a, const Vector3f& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / kPi;
}

void set_bone(PoseSequence& poses, Eigen::Index f, int b, const Vector3f& v) {
  bone_vector(poses, f, b) = v.normalized();
}

// A test clip in the dataset frame: the mean pose wandering smoothly, plus hand-made extremes
// (arms straight up, straight forward, crossed in front, straight arms, a turned torso).
PoseSequence test_clip() {
  const PoseSequence mean = mean_pose_frame();
  std::mt19937 rng(7);
  std::normal_distribution<float> normal;
  const int wandering = 150;
  PoseSequence poses(wandering + 6, ted10::kPoseDims);
  std::array<Vector3f, 9> phase, amplitude;
  for (int b = 0; b < 9; ++b) {
    phase[b] = Vector3f(normal(rng), normal(rng), normal(rng)) * 3;
    amplitude[b] = Vector3f(normal(rng), normal(rng), normal(rng)) * (b == 0 ? 0.15f : 0.5f);
  }
  for (int f = 0; f < wandering; ++f)
    for (int b = 0; b < 9; ++b) {
      Vector3f v = Vector3f(bone_vector(mean, 0, b)).normalized();
      for (int k = 0; k < 3; ++k) v[k] += amplitude[b][k] * std::sin(0.07f * f + phase[b][k]);
      set_bone(poses, f, b, v);
    }
  // Dataset frame: up −y, left −x, forward +z.
  const Vector3f up(0, -1, 0), left(-1, 0, 0), forward(0, 0, 1);
  auto base = [&](int f) {
    for (int b = 0; b < 9; ++b) set_bone(poses, f, b, Vector3f(bone_vector(mean, 0, b)));
  };
  int f = wandering;
  base(f);  // arms straight up
  for (int b : {4, 5, 7, 8}) set_bone(poses, f, b, up);
  ++f;
  base(f);  // arms straight forward
  for (int b : {4, 5, 7, 8}) set_bone(poses, f, b, forward);
  ++f;
  base(f);  // forearms crossed in front of the chest
  set_bone(poses, f, 4, forward + 0.3f * left - 0.5f * up);
  set_bone(poses, f, 5, -left);
  set_bone(poses, f, 7, forward - 0.3f * left - 0.5f * up);
  set_bone(poses, f, 8, left);
  ++f;
  base(f);  // straight arms out to the side (elbow bend 0)
  set_bone(poses, f, 4, left);
  set_bone(poses, f, 5, left);
  set_bone(poses, f, 7, -left);
  set_bone(poses, f, 8, -left);
  ++f;
  base(f);  // the whole upper body turned 40° about up and leaning forward 15°
  {
    const Eigen::AngleAxisf turn(0.7f, up);
    const Eigen::AngleAxisf lean(-0.26f, left);
    for (int b = 0; b < 9; ++b) set_bone(poses, f, b, lean * (turn * Vector3f(bone_vector(poses, f, b))));
  }
  ++f;
  base(f);  // the mean pose itself
  return poses;
}

struct ErrorStats {
  float max_deg = 0, median_deg = 0;
};

// Retargets the test clip and measures, with the test's own FK and body frame, the angle between
// each solved world vector (spine→neck, shoulder→elbow, elbow→wrist) and the clip's.
ErrorStats retarget_error(const test::SyntheticRig& synthetic, const PoseSequence& clip,
                          JointAnimation* animation_out = nullptr) {
  const Rig& rig = synthetic.rig;
  RetargetSolver solver(rig, synthetic.map, "synthetic");
  const JointAnimation animation = solver.solve({clip, CoordinateFrame::Dataset, 15});
  // The body frame the test expects, from its own rest positions.
  std::vector<Quaternionf> rest;
  for (const auto& joint : rig.joints) rest.push_back(joint.rest_rotation);
  const auto rest_world = test::test_fk(rig, rest);
  auto at = [&](const std::vector<Eigen::Matrix4f>& world, int ted) -> Vector3f {
    return world[rig.find(*synthetic.map[ted])].topRightCorner<3, 1>();
  };
  const Vector3f up = (at(rest_world, ted10::kNeck) - at(rest_world, ted10::kSpine)).normalized();
  Vector3f left = at(rest_world, ted10::kLeftShoulder) - at(rest_world, ted10::kRightShoulder);
  left = (left - up * up.dot(left)).normalized();
  const Vector3f forward = left.cross(up);
  Eigen::Matrix3f to_rig;  // dataset (left −x, up −y, forward +z) → rig
  to_rig.col(0) = -left;
  to_rig.col(1) = -up;
  to_rig.col(2) = forward;

  std::vector<float> errors;
  const std::pair<int, int> solved[] = {{0, 1}, {4, 5}, {5, 6}, {7, 8}, {8, 9}};
  const int bone_of[] = {0, 4, 5, 7, 8};
  for (Eigen::Index f = 0; f < clip.rows(); ++f) {
    const auto world = test::test_fk(rig, animation.full_pose(rig, f));
    for (int i = 0; i < 5; ++i) {
      const Vector3f got = at(world, solved[i].second) - at(world, solved[i].first);
      const Vector3f want = to_rig * Vector3f(bone_vector(clip, f, bone_of[i]));
      errors.push_back(angle_deg(got, want));
    }
  }
  std::sort(errors.begin(), errors.end());
  if (animation_out) *animation_out = animation;
  return {errors.back(), errors[errors.size() / 2]};
}

struct NamedRig {
  const char* name;
  SyntheticRigOptions options;
};

std::vector<NamedRig> test_rigs() {
  std::vector<NamedRig> rigs;
  rigs.push_back({"T-pose facing +z", {}});
  SyntheticRigOptions a;
  a.a_pose = true;
  a.twist_bones = true;
  a.extra_spine = true;
  a.facing = Quaternionf(Eigen::AngleAxisf(kPi, Vector3f::UnitY()));
  a.scale = 0.01f;
  rigs.push_back({"A-pose, twist bones, extra spine, facing -z, scale 0.01", a});
  SyntheticRigOptions b;
  b.facing = Quaternionf(Eigen::AngleAxisf(kPi / 2, Vector3f::UnitY()));
  b.scale = 100;
  b.orientation = Orientation::AlongBone;
  b.twist_bones = true;
  rigs.push_back({"T-pose facing +x, scale 100, bones along +y (Blender)", b});
  SyntheticRigOptions c;
  c.clavicles = false;
  c.orientation = Orientation::Random;
  c.a_pose = true;
  // Blender armature space: up +z, facing -y
  c.facing = Quaternionf(Eigen::AngleAxisf(kPi / 2, Vector3f::UnitX())) *
             Quaternionf(Eigen::AngleAxisf(kPi, Vector3f::UnitY()));
  rigs.push_back({"A-pose, no clavicles, random bone axes, z-up facing -y", c});
  SyntheticRigOptions d;
  d.root_scale = 0.01f;
  d.scale = 1;
  d.rest_elbow_bend_deg = 20;
  d.extra_spine = true;
  d.orientation = Orientation::Random;
  d.seed = 3;
  rigs.push_back({"root scale 0.01, rest elbows bent 20 deg, random bone axes", d});
  return rigs;
}

TEST(RetargetSolver, SolvedVectorsMatchTheClipWithinOneDegreeOnEveryRig) {
  const PoseSequence clip = test_clip();
  for (const auto& [name, options] : test_rigs()) {
    const auto synthetic = test::make_synthetic_rig(options);
    const ErrorStats stats = retarget_error(synthetic, clip);
    std::printf("[ retarget ] %-62s max %.5f deg, median %.5f deg\n", name, stats.max_deg, stats.median_deg);
    EXPECT_LT(stats.max_deg, 1.0f) << name;
  }
}

TEST(RetargetSolver, UnmappedBonesKeepTheirRestAndOnlyDriversMove) {
  SyntheticRigOptions options;
  options.twist_bones = true;
  options.extra_spine = true;
  const auto synthetic = test::make_synthetic_rig(options);
  RetargetSolver solver(synthetic.rig, synthetic.map, "synthetic");
  const Rig& rig = synthetic.rig;
  std::vector<std::string> animated;
  for (int j : solver.animated_joints()) animated.push_back(rig.joints[j].name);
  std::sort(animated.begin(), animated.end());
  EXPECT_EQ(animated, (std::vector<std::string>{"clavicle.L", "clavicle.R", "forearm.L", "forearm.R",
                                                "neck", "spine", "upper_arm.L", "upper_arm.R"}));
  const PoseSequence clip = test_clip();
  const auto local = solver.solve_frame({clip, CoordinateFrame::Dataset, 15}, 10);
  for (size_t j = 0; j < rig.joints.size(); ++j) {
    if (std::count(solver.animated_joints().begin(), solver.animated_joints().end(), int(j))) continue;
    EXPECT_LT(local[j].angularDistance(rig.joints[j].rest_rotation), 1e-6f) << rig.joints[j].name;
  }
}

TEST(RetargetSolver, ElbowBendsForwardAboutItsHingeNotTheShortestArc) {
  const PoseSequence clip = test_clip();
  for (const auto& [name, options] : test_rigs()) {
    const auto synthetic = test::make_synthetic_rig(options);
    const Rig& rig = synthetic.rig;
    RetargetSolver solver(rig, synthetic.map, "synthetic");
    std::vector<Quaternionf> rest;
    for (const auto& joint : rig.joints) rest.push_back(joint.rest_rotation);
    const auto rest_world = test::test_fk(rig, rest);
    for (int side = 0; side < 2; ++side) {
      const int upper = rig.find(*synthetic.map[side ? ted10::kRightShoulder : ted10::kLeftShoulder]);
      const int fore = rig.find(*synthetic.map[side ? ted10::kRightElbow : ted10::kLeftElbow]);
      const int hand = rig.find(*synthetic.map[side ? ted10::kRightWrist : ted10::kLeftWrist]);
      // The test's hinge: upper-arm direction × the body's forward (straight rest arms) or the
      // rest bend; expressed in the upper arm's rest frame.
      auto pos = [](const std::vector<Eigen::Matrix4f>& w, int j) -> Vector3f { return w[j].topRightCorner<3, 1>(); };
      const Vector3f a0 = (pos(rest_world, fore) - pos(rest_world, upper)).normalized();
      const Vector3f b0 = (pos(rest_world, hand) - pos(rest_world, fore)).normalized();
      // The body's forward from the rest pose, as DESIGN §8 defines the body frame.
      auto mapped = [&](int ted) { return pos(rest_world, rig.find(*synthetic.map[ted])); };
      const Vector3f up = (mapped(ted10::kNeck) - mapped(ted10::kSpine)).normalized();
      const Vector3f forward =
          (mapped(ted10::kLeftShoulder) - mapped(ted10::kRightShoulder)).cross(up).normalized();
      Vector3f hinge = options.rest_elbow_bend_deg > 0 ? a0.cross(b0) : a0.cross(forward);
      hinge.normalize();
      auto rotation = [](const Eigen::Matrix4f& m) {
        Eigen::Matrix3f r = m.topLeftCorner<3, 3>();
        return Eigen::Matrix3f(r / r.col(0).norm());
      };
      const Vector3f hinge_in_upper = rotation(rest_world[upper]).transpose() * hinge;
      int checked = 0;
      for (Eigen::Index f = 0; f < clip.rows(); ++f) {
        const auto world = test::test_fk(rig, solver.solve({clip.middleRows(f, 1), CoordinateFrame::Dataset, 15}).full_pose(rig, 0));
        const Vector3f a = pos(world, fore) - pos(world, upper), b = pos(world, hand) - pos(world, fore);
        if (angle_deg(a, b) < 30) continue;  // nearly straight: the hinge is not defined
        const Vector3f h = rotation(world[upper]) * hinge_in_upper;
        EXPECT_NEAR(angle_deg(h, a.cross(b)), 0.0f, 1.0f) << name << " frame " << f << " side " << side;
        ++checked;
      }
      EXPECT_GT(checked, 20) << name;
    }
  }
}

TEST(RetargetSolver, HeadAndClaviclesFollowTheClipRelativeToTheMeanPose) {
  SyntheticRigOptions options;
  options.orientation = Orientation::Random;
  options.facing = Quaternionf(Eigen::AngleAxisf(kPi / 2, Vector3f::UnitY()));
  const auto synthetic = test::make_synthetic_rig(options);
  const Rig& rig = synthetic.rig;
  RetargetSolver solver(rig, synthetic.map, "synthetic");
  ASSERT_EQ(rig.joints[solver.head_carrier()].name, "neck");
  ASSERT_EQ(rig.joints[solver.clavicle(0)].name, "clavicle.L");

  PoseSequence clip(2, ted10::kPoseDims);
  const PoseSequence mean = mean_pose_frame();
  for (int b = 0; b < 9; ++b) {
    set_bone(clip, 0, b, Vector3f(bone_vector(mean, 0, b)));
    set_bone(clip, 1, b, Vector3f(bone_vector(mean, 0, b)));
  }
  // Frame 1: the head turned 30° to the character's left (about up, dataset −y), the left
  // shoulder shrugged up 20° (about forward, +z).
  const Eigen::AngleAxisf head_turn(0.5236f, Vector3f(0, -1, 0));
  set_bone(clip, 1, 1, head_turn * Vector3f(bone_vector(clip, 1, 1)));
  set_bone(clip, 1, 2, head_turn * Vector3f(bone_vector(clip, 1, 2)));
  const Vector3f clav_mean = Vector3f(bone_vector(clip, 1, 3));
  set_bone(clip, 1, 3, Eigen::AngleAxisf(0.349f, Vector3f(0, 0, 1)) * clav_mean);

  std::vector<Quaternionf> rest;
  for (const auto& joint : rig.joints) rest.push_back(joint.rest_rotation);
  const auto rest_world = test::test_fk(rig, rest);
  auto rotation = [](const Eigen::Matrix4f& m) { return Quaternionf(Eigen::Matrix3f(m.topLeftCorner<3, 3>())); };
  const int neck = rig.find("neck"), clavicle = rig.find("clavicle.L"), shoulder = rig.find("upper_arm.L");
  const JointAnimation animation = solver.solve({clip, CoordinateFrame::Dataset, 15});
  // The rig's body frame from its rest pose (DESIGN §8), not the canonical axes it was built in.
  auto pos = [](const std::vector<Eigen::Matrix4f>& w, int j) -> Vector3f { return w[j].topRightCorner<3, 1>(); };
  const Vector3f up = (pos(rest_world, rig.find("neck")) - pos(rest_world, rig.find("spine"))).normalized();
  const Vector3f forward =
      (pos(rest_world, shoulder) - pos(rest_world, rig.find("upper_arm.R"))).cross(up).normalized();

  // Mean pose: the head carrier keeps its rest orientation in the world.
  const auto world0 = test::test_fk(rig, animation.full_pose(rig, 0));
  EXPECT_LT(rotation(world0[neck]).angularDistance(rotation(rest_world[neck])) * 180 / kPi, 0.05f);
  // Turned head: the rest orientation turned 30° about the rig's up.
  const auto world1 = test::test_fk(rig, animation.full_pose(rig, 1));
  const Quaternionf expected_head = Quaternionf(Eigen::AngleAxisf(0.5236f, up)) * rotation(rest_world[neck]);
  EXPECT_LT(rotation(world1[neck]).angularDistance(expected_head) * 180 / kPi, 0.1f);
  // Shrug: the clavicle→shoulder vector is the rest one turned 20° about the body's forward.
  const Vector3f rest_vec = pos(rest_world, shoulder) - pos(rest_world, clavicle);
  const Vector3f got0 = pos(world0, shoulder) - pos(world0, clavicle);
  const Vector3f got1 = pos(world1, shoulder) - pos(world1, clavicle);
  EXPECT_LT(angle_deg(got0, rest_vec), 0.05f);
  EXPECT_LT(angle_deg(got1, Eigen::AngleAxisf(0.349f, forward) * rest_vec), 0.1f);
  EXPECT_GT((got1 - got0).dot(up), 0);
}

TEST(RetargetSolver, QuaternionsStayInOneHemisphereFrameToFrame) {
  const PoseSequence clip = test_clip();
  for (const auto& [name, options] : test_rigs()) {
    const auto synthetic = test::make_synthetic_rig(options);
    JointAnimation animation;
    retarget_error(synthetic, clip, &animation);
    for (Eigen::Index f = 1; f < animation.frame_count(); ++f)
      for (size_t k = 0; k < animation.joints.size(); ++k)
        EXPECT_GE(animation.rotations[f][k].dot(animation.rotations[f - 1][k]), 0.0f) << name << " " << f;
  }
}

TEST(RetargetSolver, SameMotionWhateverTheRigsFacingScaleAndAxes) {
  // In each rig's own body frame, the solved world vectors are the same numbers.
  const PoseSequence clip = test_clip();
  const auto rigs = test_rigs();
  std::vector<std::vector<Vector3f>> per_rig;
  for (const auto& [name, options] : rigs) {
    if (options.a_pose || options.rest_elbow_bend_deg > 0 || !options.clavicles) continue;
    const auto synthetic = test::make_synthetic_rig(options);
    RetargetSolver solver(synthetic.rig, synthetic.map, "synthetic");
    const auto animation = solver.solve({clip, CoordinateFrame::Dataset, 15});
    Eigen::Matrix3f body;
    body << synthetic.left, synthetic.up, synthetic.forward;
    std::vector<Vector3f> vectors;
    for (Eigen::Index f = 0; f < clip.rows(); f += 7) {
      const auto world = test::test_fk(synthetic.rig, animation.full_pose(synthetic.rig, f));
      const int hand = synthetic.rig.find("hand.L"), head_end = synthetic.rig.find("head_end");
      const int chest = synthetic.rig.find("chest");
      for (int j : {hand, head_end})
        vectors.push_back(body.transpose() *
                          (world[j].topRightCorner<3, 1>() - world[chest].topRightCorner<3, 1>()).normalized());
    }
    per_rig.push_back(vectors);
  }
  ASSERT_GE(per_rig.size(), 2u);
  for (size_t r = 1; r < per_rig.size(); ++r)
    for (size_t i = 0; i < per_rig[0].size(); ++i)
      EXPECT_LT(angle_deg(per_rig[r][i], per_rig[0][i]), 0.1f) << r << " " << i;
}

TEST(RetargetSolver, GltfFrameClipGivesTheSamePoseAsItsDatasetTwin) {
  const auto synthetic = test::make_synthetic_rig({});
  RetargetSolver solver(synthetic.rig, synthetic.map, "synthetic");
  const PoseSequence clip = test_clip();
  const PoseSequence gltf = convert_frame(clip, CoordinateFrame::Dataset, CoordinateFrame::Gltf);
  const auto a = solver.solve({clip, CoordinateFrame::Dataset, 15});
  const auto b = solver.solve({gltf, CoordinateFrame::Gltf, 15});
  for (Eigen::Index f = 0; f < clip.rows(); ++f)
    for (size_t k = 0; k < a.joints.size(); ++k)
      EXPECT_LT(a.rotations[f][k].angularDistance(b.rotations[f][k]), 1e-3f);
}

std::string error_of(const Rig& rig, const BoneMap& map) {
  try {
    RetargetSolver solver(rig, map, "rig.glb");
  } catch (const InputError& error) {
    return error.what();
  }
  return "(no InputError)";
}

TEST(RetargetSolver, RigWithoutArmsIsRefusedListingWhatIsMissing) {
  auto synthetic = test::make_synthetic_rig({});
  BoneMap map = synthetic.map;
  map.joints[ted10::kLeftElbow].reset();
  map.joints[ted10::kRightWrist] = "RightHand";
  const std::string message = error_of(synthetic.rig, map);
  EXPECT_NE(message.find("rig.glb: bone map: "), std::string::npos) << message;
  EXPECT_NE(message.find("l_elbow is not mapped"), std::string::npos) << message;
  EXPECT_NE(message.find("r_wrist → \"RightHand\" is not a joint"), std::string::npos) << message;

  map = synthetic.map;
  std::swap(map.joints[ted10::kLeftElbow], map.joints[ted10::kLeftWrist]);
  EXPECT_NE(error_of(synthetic.rig, map).find("l_wrist is not below l_elbow"), std::string::npos);

  // A rig with only a spine and legs cannot even be detected.
  Rig legs;
  for (const char* name : {"Hips", "Spine", "Neck", "LeftUpLeg", "RightUpLeg"}) {
    RigJoint joint;
    joint.name = name;
    joint.parent = legs.joints.empty() ? -1 : 0;
    legs.joints.push_back(joint);
  }
  EXPECT_THROW(detect_bone_map(legs.addresses(), "legs.glb"), InputError);
}

}  // namespace
}  // namespace gesturegen
