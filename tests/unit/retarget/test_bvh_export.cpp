// BVH export read back with the project's BVH reader and its own FK (core/data/bvh_reader.h):
// the bone directions between mapped joints are the clip's, in the skeleton's body frame.
#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/data/bvh_reader.h"
#include "core/data/clip.h"
#include "core/skeleton/normalisation.h"
#include "retarget/bvh_export.h"
#include "retarget/default_rig.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

TEST(BvhExport, ReadBackGivesTheClipsBoneDirections) {
  const auto dir = test::scratch_dir("bvh_export");
  Clip clip;
  clip.fps = 15;
  const PoseSequence mean = mean_pose_frame();
  clip.dir_vecs.resize(30, ted10::kPoseDims);
  for (int f = 0; f < 30; ++f)
    for (int b = 0; b < 9; ++b) {
      Eigen::Vector3f v = Eigen::Vector3f(bone_vector(mean, 0, b)).normalized();
      if (b >= 4) v = Eigen::AngleAxisf(0.08f * f, Eigen::Vector3f(0.3f, 0.2f, 1).normalized()) * v;
      bone_vector(clip.dir_vecs, f, b) = v;
    }
  write_clip(dir / "c.clip.json", clip);
  RetargetRequest request{dir / "c.clip.json", "default", dir / "c.bvh"};
  request.options.keep_hands_out = false;  // the exporter's fidelity, not the collision rule
  const auto result = export_clip_bvh(request);
  EXPECT_EQ(result.frames, 30);

  const BvhMotion motion = read_bvh(dir / "c.bvh");
  ASSERT_EQ(motion.frame_count(), 30);
  EXPECT_NEAR(motion.fps(), 15.0, 1e-6);
  const BoneMap map = bone_map_preset("default");
  auto joint = [&](int ted) { return motion.joint_index(*map[ted]); };
  // The default skeleton's body frame (glTF: left +x, up from spine→neck, forward = left × up).
  const Rig skeleton = default_rig_skeleton();
  const auto rest_positions = world_positions(skeleton);
  const Eigen::Vector3f up = (rest_positions[skeleton.find("neck")] - rest_positions[skeleton.find("spine_01")]).normalized();
  Eigen::Vector3f left = rest_positions[skeleton.find("upper_arm.L")] - rest_positions[skeleton.find("upper_arm.R")];
  left = (left - up * up.dot(left)).normalized();
  Eigen::Matrix3f to_rig;
  to_rig << -left, -up, left.cross(up);
  const std::pair<int, int> vectors[] = {{0, 1}, {4, 5}, {5, 6}, {7, 8}, {8, 9}};
  const int bone[] = {0, 4, 5, 7, 8};
  float worst = 0;
  for (int f = 0; f < 30; ++f) {
    const auto world = forward_kinematics(motion, motion.local_poses(f)).joints;
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector3f got = (world[joint(vectors[i].second)] - world[joint(vectors[i].first)]).cast<float>();
      const Eigen::Vector3f want = to_rig * Eigen::Vector3f(bone_vector(clip.dir_vecs, f, bone[i]));
      worst = std::max(worst, std::atan2(got.cross(want).norm(), got.dot(want)) * 57.29578f);
    }
  }
  EXPECT_LT(worst, 0.01f);
}

TEST(BvhExport, OutputMustBeBvh) {
  EXPECT_THROW(export_clip_bvh({"x.clip.json", "default", "x.fbx"}), InputError);
}

}  // namespace
}  // namespace gesturegen
