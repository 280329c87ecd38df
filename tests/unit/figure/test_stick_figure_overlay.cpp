// The study's stick-figure overlay: poses are sampled at video-frame times as documented
// (interpolated between clip frames, held outside the clip), every joint of an independently
// walked pose is drawn opaque where the documented projection puts it, and the rest of the
// image is the translucent white panel.
#include <cmath>

#include <gtest/gtest.h>

#include "core/figure/stick_figure_overlay.h"
#include "unit/figure/hand_walked_joints.h"

namespace gesturegen::figure {
namespace {

// The mean pose in the glTF frame ((x, y, z) of the dataset frame → (−x, −y, z)), then a second
// frame whose left forearm points straight up.
PoseSequence two_frames() {
  PoseSequence poses(2, ted10::kPoseDims);
  for (int f = 0; f < 2; ++f)
    for (int b = 0; b < ted10::kBoneCount; ++b) {
      const Eigen::Vector3f v = ted10::mean_dir_vec()[b];
      bone_vector(poses, f, b) = Eigen::Vector3f(-v.x(), -v.y(), v.z()).normalized();
    }
  bone_vector(poses, 1, 5) = Eigen::Vector3f(0, 1, 0);
  return poses;
}

TEST(StickFigureOverlay, PosesAreSampledAtVideoTimesAndHeldOutsideTheClip) {
  const PoseSequence poses = two_frames();  // 15 fps: frame 1 is at 1/15 s
  EXPECT_TRUE(pose_at_time(poses, 15.0, 0.0).isApprox(poses.row(0)));
  EXPECT_TRUE(pose_at_time(poses, 15.0, 1.0 / 15).isApprox(poses.row(1)));
  EXPECT_TRUE(pose_at_time(poses, 15.0, -0.5).isApprox(poses.row(0)));
  EXPECT_TRUE(pose_at_time(poses, 15.0, 3.0).isApprox(poses.row(1)));   // past the end: the last pose
  // Halfway (a 30 fps video's frame 1): each bone is the normalised mean of its two directions.
  const PoseSequence half = pose_at_time(poses, 15.0, 1.0 / 30);
  const Eigen::Vector3f expected =
      (bone_vector(poses, 0, 5) + bone_vector(poses, 1, 5)).normalized();
  EXPECT_TRUE(bone_vector(half, 0, 5).isApprox(expected, 1e-5f));
  EXPECT_NEAR(bone_vector(half, 0, 5).norm(), 1.0f, 1e-5f);
  EXPECT_TRUE(bone_vector(half, 0, 0).isApprox(bone_vector(poses, 0, 0), 1e-5f));  // unchanged bones stay
}

TEST(StickFigureOverlay, JointsAreOpaqueWhereTheProjectionPutsThemOnATranslucentPanel) {
  OverlayStyle style;
  style.width = 200;
  style.height = 160;  // u = min(200 / 2, 160 / 1.6) = 100
  style.background_alpha = 0.6f;
  const PoseSequence poses = two_frames();
  const image::RgbaImage overlay = draw_overlay_frame(pose_at_time(poses, 15.0, 0.0), style);
  ASSERT_EQ(overlay.width, 200);
  ASSERT_EQ(overlay.height, 160);
  EXPECT_FLOAT_EQ(overlay_pixels_per_unit(style), 100.0f);
  const auto joints = walk_bones(poses, 0);
  for (int j = 0; j < 10; ++j) {
    // Documented: (w/2 + x·u, h/2 + (0.2 − y)·u).
    const float px = 100.0f + joints[j].x() * 100.0f, py = 80.0f + (0.2f - joints[j].y()) * 100.0f;
    EXPECT_NEAR(overlay.at(int(px), int(py))[3], 1.0f, 1e-5f) << "joint " << j;
  }
  // Front view: the character's left wrist is right of its right wrist; the head above the spine.
  EXPECT_GT(joints[6].x(), joints[9].x());
  EXPECT_LT(overlay_project(style, joints[3].x(), joints[3].y()).y, overlay_project(style, 0, 0).y);
  // Corners: white at the panel's alpha (premultiplied: r = g = b = alpha).
  for (const auto& [x, y] : {std::pair{1, 1}, std::pair{198, 1}, std::pair{1, 158}, std::pair{198, 158}}) {
    EXPECT_NEAR(overlay.at(x, y)[3], 0.6f, 1e-5f);
    EXPECT_NEAR(overlay.at(x, y)[0], 0.6f, 1e-5f);
  }
}

TEST(StickFigureOverlay, AMovedArmChangesTheImageOnlyAroundThatArm) {
  OverlayStyle style;
  style.width = 100;
  style.height = 80;
  const PoseSequence poses = two_frames();
  const image::RgbaImage first = draw_overlay_frame(pose_at_time(poses, 15.0, 0.0), style);
  const image::RgbaImage second = draw_overlay_frame(pose_at_time(poses, 15.0, 1.0), style);
  double changed_left = 0, changed_right = 0;
  for (int y = 0; y < style.height; ++y)
    for (int x = 0; x < style.width; ++x) {
      const double d = std::abs(first.at(x, y)[0] - second.at(x, y)[0]) + std::abs(first.at(x, y)[2] - second.at(x, y)[2]);
      (x >= style.width / 2 ? changed_left : changed_right) += d;  // the character's left is the image's right
    }
  EXPECT_GT(changed_left, 20.0);
  EXPECT_EQ(changed_right, 0.0);
}

}  // namespace
}  // namespace gesturegen::figure
