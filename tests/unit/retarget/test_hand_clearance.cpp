// Hands out of the body: the torso volume fitted to the default character's mesh, and the
// collision rule checked against the skinned mesh itself (winding numbers of the torso's
// triangles, retarget/hand_torso_contact.h) on a clip that drives both hands into the belly.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "core/skeleton/normalisation.h"
#include "retarget/clip_retargeting.h"
#include "retarget/default_rig.h"
#include "retarget/gltf_rig.h"
#include "retarget/gltf_skinned_mesh.h"
#include "retarget/hand_clearance.h"
#include "retarget/hand_clearance_check.h"
#include "retarget/hand_torso_contact.h"
#include "retarget/torso_volume.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

using Eigen::Vector3f;

const RigAsset& default_character() {
  static const RigAsset asset = load_rig_asset("default");
  return asset;
}

// Dataset frame (up −y, forward +z, the character's left −x). Frames 0–59: the mean pose with
// the upper arms hanging and the forearms swinging smoothly from pointing forward (hands clear
// of the body) to pointing across the belly (hands deep inside a direction-exact retarget) and
// back.
FramedPoses hands_into_belly(int frames = 60) {
  FramedPoses poses;
  poses.fps = 15;
  const PoseSequence mean = mean_pose_frame();
  poses.dir_vecs.resize(frames, ted10::kPoseDims);
  for (int f = 0; f < frames; ++f) {
    const float s = 0.5f - 0.5f * std::cos(2 * 3.14159265f * static_cast<float>(f) / static_cast<float>(frames - 1));
    for (int b = 0; b < ted10::kBoneCount; ++b) bone_vector(poses.dir_vecs, f, b) = Vector3f(bone_vector(mean, 0, b)).normalized();
    for (int side = 0; side < 2; ++side) {
      const float medial = side == 0 ? 1.0f : -1.0f;  // towards the other side: +x for the left arm
      bone_vector(poses.dir_vecs, f, side == 0 ? 4 : 7) = Vector3f(-0.3f * medial, 1.0f, 0.15f).normalized();
      const Vector3f forward(0.0f, 0.25f, 1.0f), across(medial, 0.1f, 0.25f);
      bone_vector(poses.dir_vecs, f, side == 0 ? 5 : 8) = ((1 - s) * forward.normalized() + s * across.normalized()).normalized();
    }
  }
  return poses;
}

TEST(TorsoVolume, FittedToTheDefaultCharactersMeshItsSurfaceLiesOnTheEllipses) {
  const RigAsset& asset = default_character();
  const BoneMap map = choose_rig_bone_map(asset, "auto");
  const RetargetSolver solver(asset.rig, map, asset.source);
  const TorsoVolume volume = TorsoVolume::fit(solver, &asset.mesh);
  ASSERT_TRUE(volume.from_mesh());
  const auto rest = world_transforms(asset.rig);
  const TorsoVolume::Posed posed = volume.posed(rest);
  // The torso's own vertices sit on the slices' ellipses: within 2 cm for 90 % of them.
  std::vector<bool> torso(asset.rig.joints.size(), false);
  for (int j : TorsoVolume::torso_joints(solver)) torso[j] = true;
  std::vector<float> distance;
  for (size_t v = 0; v < asset.mesh.vertex_count(); ++v) {
    const int j = asset.mesh.dominant_joint(v);
    if (j < 0 || !torso[j]) continue;
    const float d = posed.clearance(asset.mesh.rest_positions[v]).distance;
    if (std::isfinite(d)) distance.push_back(std::abs(d));
  }
  ASSERT_GT(distance.size(), 1000u);
  std::sort(distance.begin(), distance.end());
  const float w = volume.shoulder_width();
  std::printf("[ torso ] %zu torso vertices: median |distance| %.4f m, 90th %.4f m; shoulder width %.3f m\n",
              distance.size(), distance[distance.size() / 2], distance[distance.size() * 9 / 10], w);
  for (const TorsoSlice& slice : volume.slices())
    std::printf("[ torso ] h %+.3f  centre (%+.3f, %+.3f)  half width %.3f  half depth %.3f  (× shoulder width: %.2f %.2f %.2f)\n",
                slice.height, slice.centre_left, slice.centre_forward, slice.half_width(), slice.half_depth(),
                slice.half_width() / w, slice.half_depth() / w, slice.centre_forward / w);
  EXPECT_LT(distance[distance.size() * 9 / 10], 0.02f);
  // The belly's centre is deep inside, a point a shoulder width in front of it far outside, and
  // the rest pose's hands (A-pose, at the sides) are outside.
  const Vector3f spine = rest[solver.joint_of(ted10::kSpine)].translation();
  const Vector3f forward = solver.body_axes().col(2);
  EXPECT_LT(posed.clearance(spine + 0.05f * forward).distance, -0.03f);
  EXPECT_GT(posed.clearance(spine + w * forward).distance, 0.5f * w);
  for (int ted : {ted10::kLeftWrist, ted10::kRightWrist})
    EXPECT_GT(posed.clearance(rest[solver.joint_of(ted)].translation()).distance, 0.05f);
}

TEST(TorsoVolume, TurnsWithTheSpine) {
  const RigAsset& asset = default_character();
  const RetargetSolver solver(asset.rig, choose_rig_bone_map(asset, "auto"), asset.source);
  const TorsoVolume volume = TorsoVolume::fit(solver, &asset.mesh);
  std::vector<Eigen::Quaternionf> local;
  for (const auto& joint : asset.rig.joints) local.push_back(joint.rest_rotation);
  const auto rest = world_transforms(asset.rig);
  const int spine = solver.joint_of(ted10::kSpine);
  const Eigen::Quaternionf bend(Eigen::AngleAxisf(0.5f, solver.body_axes().col(0)));  // 29° forward
  turn_joint_in_world(asset.rig, rest, local, spine, bend);
  const auto posed_world = world_transforms(asset.rig, &local);
  // A point carried by the chest keeps its clearance when the chest bends.
  const int chest = asset.rig.joints[solver.joint_of(ted10::kNeck)].parent;
  const Vector3f at_rest = rest[chest].translation() + 0.2f * solver.body_axes().col(2);
  const Vector3f carried = posed_world[chest] * (rest[chest].inverse() * at_rest);
  EXPECT_NEAR(volume.posed(posed_world).clearance(carried).distance, volume.posed(rest).clearance(at_rest).distance, 1e-4f);
}

TEST(HandClearance, HandsDrivenIntoTheBellyStayOutOfTheSkinnedTorso) {
  const RigAsset& asset = default_character();
  const FramedPoses poses = hands_into_belly();
  const HandClearanceCheck check = check_hand_clearance(poses, asset, {});
  std::printf("[ hands ] inside the torso mesh: %ld of %ld frames without the rule, %ld with it; adjusted %ld; "
              "largest change %.2f deg (elsewhere %.5f); jitter %.6f → %.6f shoulder widths/frame²\n",
              static_cast<long>(check.before.frames_with_hand_inside), static_cast<long>(check.before.frames),
              static_cast<long>(check.after.frames_with_hand_inside), static_cast<long>(check.frames_adjusted),
              check.largest_change_adjusted_deg, check.largest_change_elsewhere_deg,
              check.jitter_before / check.shoulder_width, check.jitter_after / check.shoulder_width);
  EXPECT_GT(check.before.frames_with_hand_inside, 10);  // the clip does drive the hands inside
  EXPECT_EQ(check.after.frames_with_hand_inside, 0);
  EXPECT_GT(check.frames_adjusted, 0);
  EXPECT_LT(check.frames_adjusted, check.frames);           // the clear frames are left alone …
  EXPECT_EQ(check.largest_change_elsewhere_deg, 0.0);       // … exactly
  EXPECT_LT(check.largest_change_adjusted_deg, 60.0);
  // The hand slides along the belly instead of going in: a bend in its path where it meets the
  // body, no oscillation (the wrist's RMS second difference stays within 2× on this clip, whose
  // only motion is the swing; on the demo clip it does not grow at all, docs/retargeting.md).
  EXPECT_LT(check.jitter_after, 2 * check.jitter_before);
}

TEST(HandClearance, ARigWithoutAMeshFallsBackToItsBoneLengths) {
  RigAsset bare;
  bare.rig = default_character().rig;
  bare.source = "bare skeleton";
  bare.declared_bone_map = bone_map_preset("default");
  const BoneMap map = choose_rig_bone_map(bare, "auto");
  const RetargetSolver solver(bare.rig, map, bare.source);
  const HandClearance clearance(solver, nullptr);
  EXPECT_FALSE(clearance.torso().from_mesh());
  RetargetOptions off;
  off.keep_hands_out = false;
  const FramedPoses poses = hands_into_belly();
  const JointAnimation free = retarget_onto(poses, bare, off).animation;
  const RetargetedClip kept = retarget_onto(poses, bare, {});
  EXPECT_GT(kept.hands.frames_adjusted, 10);
  // Every axis point of both forearms and hands ends outside the bone-length torso (within
  // 1 mm short of the radius: the solver's tolerance).
  float worst_before = 1e9f, worst_after = 1e9f;
  for (Eigen::Index f = 0; f < kept.animation.frame_count(); ++f)
    for (const JointAnimation* animation : {&free, &kept.animation}) {
      const auto pose = animation->full_pose(bare.rig, f);
      const auto world = world_transforms(bare.rig, &pose);
      const auto rest = world_transforms(bare.rig);
      const TorsoVolume::Posed torso = clearance.torso().posed(world);
      for (int side = 0; side < 2; ++side)
        for (const auto& point : clearance.arm_points(side)) {
          const Vector3f p = world[point.joint] * (rest[point.joint].inverse() * point.rest);
          const float c = torso.clearance(p).distance - point.radius;
          (animation == &free ? worst_before : worst_after) = std::min(animation == &free ? worst_before : worst_after, c);
        }
    }
  std::printf("[ hands ] bone-length torso: deepest point %.4f m without the rule, %.4f m with it\n", worst_before, worst_after);
  EXPECT_LT(worst_before, -0.03f);
  EXPECT_GT(worst_after, -0.001f);
}

TEST(HandClearance, CanBeTurnedOff) {
  const RigAsset& asset = default_character();
  RetargetOptions off;
  off.keep_hands_out = false;
  const RetargetedClip free = retarget_onto(hands_into_belly(), asset, off);
  const RetargetSolver solver(asset.rig, free.bone_map, asset.source);
  EXPECT_EQ(free.hands.frames_adjusted, 0);
  EXPECT_GT(measure_hand_torso_contact(solver, asset.mesh, free.animation).frames_with_hand_inside, 10);
}

TEST(HandClearance, CesiumMansForearmsAndHandsStayOutOfItsLowPolyTorso) {
  const auto shared = test::shared_data_dir();
  if (!shared || !std::filesystem::exists(*shared / "rigs/cesium_man.gltf")) GTEST_SKIP() << "no shared data";
  RigAsset asset = load_rig_asset((*shared / "rigs/cesium_man.gltf").string());
  BoneMap map;  // by node index (tests/integration/test_retarget_cli.py reads it off the hierarchy)
  const char* names[] = {"#11", "#19", nullptr, "#20", "#16", "#17", "#18", "#13", "#14", "#15"};
  for (int j = 0; j < ted10::kJointCount; ++j)
    if (names[j]) map.joints[j] = names[j];
  asset.declared_bone_map = map;
  const HandClearanceCheck check = check_hand_clearance(hands_into_belly(), asset, {});
  std::printf("[ hands ] CesiumMan: hand inside %ld → %ld, forearm inside %ld → %ld of %ld frames; largest change %.2f deg\n",
              static_cast<long>(check.before.frames_with_hand_inside), static_cast<long>(check.after.frames_with_hand_inside),
              static_cast<long>(check.before.frames_with_forearm_inside), static_cast<long>(check.after.frames_with_forearm_inside),
              static_cast<long>(check.frames), check.largest_change_adjusted_deg);
  EXPECT_TRUE(check.torso_from_mesh);
  EXPECT_GT(check.before.frames_with_hand_inside + check.before.frames_with_forearm_inside, 10);
  EXPECT_EQ(check.after.frames_with_hand_inside, 0);
  EXPECT_LE(check.after.frames_with_forearm_inside, 1);
  EXPECT_EQ(check.largest_change_elsewhere_deg, 0.0);
}

TEST(SkinnedMesh, DefaultCharactersBindPoseIsItsMeshAndWeightsAreNormalised) {
  const GltfDocument document = default_rig_document();
  const Rig rig = rig_from_gltf(document);
  const SkinnedMesh mesh = read_gltf_skinned_mesh(document, rig);
  const auto& primitive = document.json["meshes"][0]["primitives"][0];
  const auto& accessors = document.json["accessors"];
  EXPECT_EQ(mesh.vertex_count(), accessors[primitive["attributes"]["POSITION"].get<int>()]["count"].get<size_t>());
  EXPECT_EQ(3 * mesh.triangles.size(), accessors[primitive["indices"].get<int>()]["count"].get<size_t>());
  EXPECT_GT(mesh.vertex_count(), 20000u);
  for (size_t v = 0; v < mesh.vertex_count(); v += 97) {
    EXPECT_NEAR(mesh.weights[v].sum(), 1.0f, 1e-5f);
    EXPECT_GE(mesh.dominant_joint(v), 0);
  }
  // Skinning at the rest pose gives the rest positions back.
  const auto rest = world_transforms(rig);
  const auto skinned = skin_vertices(mesh, rest, rest);
  for (size_t v = 0; v < mesh.vertex_count(); v += 101) EXPECT_LT((skinned[v] - mesh.rest_positions[v]).norm(), 1e-5f);
}

}  // namespace
}  // namespace gesturegen

