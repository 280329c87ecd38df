// BVH → ted10 clip: direction vectors against those the test computes from known joint
// positions, for Y-up and Z-up files, any facing, cm or m; resampling to 15 fps against
// analytically known motion; mapping errors; the optional tier on real Bandai mocap.
#include <gtest/gtest.h>

#include <fstream>

#include "core/common/input_error.h"
#include "core/data/bvh_import.h"
#include "test_support/bvh_fixture.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

using test::FixtureJoint;

// upper_body() joint indices → ted10 joints (nose none; head = Head, whose End Site is the top).
BoneMap fixture_map() {
  BoneMap map;
  map.joints[ted10::kSpine] = "Spine";
  map.joints[ted10::kNeck] = "Neck";
  map.joints[ted10::kHead] = "Head";
  map.joints[ted10::kLeftShoulder] = "LeftArm";
  map.joints[ted10::kLeftElbow] = "LeftForeArm";
  map.joints[ted10::kLeftWrist] = "LeftHand";
  map.joints[ted10::kRightShoulder] = "RightArm";
  map.joints[ted10::kRightElbow] = "RightForeArm";
  map.joints[ted10::kRightWrist] = "RightHand";
  return map;
}
constexpr int kFixtureJointOf[ted10::kJointCount] = {1, 2, -1, 3, 4, 5, 6, 7, 8, 9};

// 12 values of the root (position, Z X Y rotation) followed by 9 joints × (Z X Y).
using Frame = std::vector<double>;
Frame rest_frame() { return Frame(6 + 9 * 3, 0.0); }
void set(Frame& f, int joint, int zxy, double degrees) { f[6 + 3 * (joint - 1) + zxy] = degrees; }
enum { Z = 0, X = 1, Y = 2 };

std::vector<Frame> arm_poses() {
  std::vector<Frame> frames;
  for (int i = 0; i < 5; ++i) {
    Frame f = rest_frame();
    f[1] = 100 + i;  // hips height varies; never matters to directions
    set(f, 4, Z, -70 + 13 * i);  // left arm down towards the side, rising
    set(f, 4, Y, -20 - 9 * i);   // swinging forward
    set(f, 5, Y, -30 - 15 * i);  // left elbow flexing forward
    set(f, 7, Z, 65 - 7 * i);    // right arm down
    set(f, 7, X, 11 * i);
    set(f, 8, Y, 25 + 12 * i);   // right elbow flexing forward
    set(f, 6, Z, 20 * i);        // hands move: their End Sites are not ted10 joints
    frames.push_back(f);
  }
  return frames;
}

// Expected dataset-frame vectors of the body bones (all but the two head bones) for a Y-up,
// +z-facing body, from the fixture's own positions: dataset = (−x, −y, z).
Eigen::Vector3d expected_body_vector(const std::vector<FixtureJoint>& joints, const Frame& values, int bone) {
  const auto positions = test::fixture_positions(joints, values);
  const auto& b = ted10::bones()[bone];
  const Eigen::Vector3d d = positions[kFixtureJointOf[b.child]] - positions[kFixtureJointOf[b.parent]];
  return Eigen::Vector3d(-d.x(), -d.y(), d.z()).normalized();
}

BvhImport import_text(const std::string& text, double fps = 15.0) {
  BvhImportOptions options;
  options.fps = fps;
  options.bone_map = fixture_map();
  return import_bvh(parse_bvh(text, "fixture.bvh"), options, "fixture.bvh");
}

// The fixture's poses, with the root turned by (z, x, y) degrees and lengths scaled.
std::string transformed_fixture(double rz, double rx, double ry, double scale, std::vector<Frame>& frames) {
  std::vector<FixtureJoint> joints = test::upper_body();
  for (FixtureJoint& j : joints) {
    j.offset *= scale;
    if (j.end_site) *j.end_site *= scale;
  }
  frames = arm_poses();
  for (Frame& f : frames) {
    f[0] *= scale, f[1] *= scale, f[2] *= scale;
    f[3] = rz, f[4] = rx, f[5] = ry;
  }
  return test::bvh_text(joints, frames, 1.0 / 15);
}

constexpr int kBodyBones[] = {0, 3, 4, 5, 6, 7, 8};

void expect_matches_upright_fixture(const Clip& clip, const std::string& label) {
  const std::vector<FixtureJoint> joints = test::upper_body();
  const std::vector<Frame> frames = arm_poses();
  ASSERT_EQ(clip.frame_count(), static_cast<Eigen::Index>(frames.size())) << label;
  for (size_t f = 0; f < frames.size(); ++f)
    for (int bone : kBodyBones) {
      const Eigen::Vector3d got = bone_vector(clip.dir_vecs, f, bone).cast<double>();
      EXPECT_LT((got - expected_body_vector(joints, frames[f], bone)).norm(), 1e-5)
          << label << " frame " << f << " bone " << bone << " got " << got.transpose();
    }
}

TEST(BvhImport, YUpFacingZMatchesDirectionVectorsOfKnownPositions) {
  std::vector<Frame> frames;
  const BvhImport result = import_text(transformed_fixture(0, 0, 0, 1, frames));
  EXPECT_EQ(result.clip.frame, CoordinateFrame::Dataset);
  EXPECT_DOUBLE_EQ(result.clip.fps, 15.0);
  expect_matches_upright_fixture(result.clip, "Y-up");
  EXPECT_LT((result.body_frame.up_in_file - Eigen::Vector3d::UnitY()).norm(), 1e-9);
  EXPECT_LT((result.body_frame.facing_in_file - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
}

TEST(BvhImport, ZUpFileGivesTheSameClip) {
  std::vector<Frame> frames;
  // Xrotation 90 on the root takes the body's +y (up) to +z and its facing +z to −y.
  const BvhImport result = import_text(transformed_fixture(0, 90, 0, 1, frames));
  expect_matches_upright_fixture(result.clip, "Z-up");
  EXPECT_LT((result.body_frame.up_in_file - Eigen::Vector3d::UnitZ()).norm(), 1e-9);
  EXPECT_LT((result.body_frame.facing_in_file + Eigen::Vector3d::UnitY()).norm(), 1e-9);
}

TEST(BvhImport, AnyFacingAndUnitGiveTheSameClip) {
  std::vector<Frame> frames;
  expect_matches_upright_fixture(import_text(transformed_fixture(0, 0, 130, 1, frames)).clip, "Y-up turned 130°");
  expect_matches_upright_fixture(import_text(transformed_fixture(-75, 90, 0, 1, frames)).clip, "Z-up turned −75°");
  expect_matches_upright_fixture(import_text(transformed_fixture(0, 0, -20, 0.01, frames)).clip, "metres");
  // A Z-up file facing +x: dataset +z must be file +x.
  const BvhImport turned = import_text(transformed_fixture(90, 90, 0, 1, frames));
  EXPECT_LT((turned.body_frame.facing_in_file - Eigen::Vector3d::UnitX()).norm(), 1e-9);
}

TEST(BvhImport, HeadVectorsFollowTheMeanPoseAndTheNod) {
  std::vector<FixtureJoint> joints = test::upper_body();
  joints[3].offset = {0, 10, 0};  // head straight above the neck
  Frame upright = rest_frame();
  Frame nod = rest_frame();
  set(nod, 3, X, 30);  // Xrotation turns +y towards +z: the head nods forward
  const Clip clip = import_text(test::bvh_text(joints, {upright, nod}, 1.0 / 15)).clip;
  const auto& mean = ted10::mean_dir_vec();
  // The head's up is neck → the Head End Site: the 10 cm below the Head joint stays upright, the
  // 15 cm above it nods by 30°.
  const double r = 30 * M_PI / 180;
  const double nod_degrees = std::atan2(15 * std::sin(r), 10 + 15 * std::cos(r)) * 180 / M_PI;
  // Upright: the mean pose's head vectors without their small sideways part.
  for (int bone : {1, 2}) {
    const Eigen::Vector3f expected = Eigen::Vector3f(0, mean[bone].y(), mean[bone].z()).normalized();
    EXPECT_LT((bone_vector(clip.dir_vecs, 0, bone) - expected).norm(), 1e-5) << bone;
    const float cosine = bone_vector(clip.dir_vecs, 0, bone).dot(bone_vector(clip.dir_vecs, 1, bone));
    EXPECT_NEAR(std::acos(std::min(1.0f, cosine)) * 180 / M_PI, nod_degrees, 1e-3) << bone;
    EXPECT_GT(bone_vector(clip.dir_vecs, 1, bone).z(), bone_vector(clip.dir_vecs, 0, bone).z()) << bone;
  }
}

// Resampling: the left arm and elbow and right arm turn at constant rates about fixed axes, so
// slerp between stored frames reproduces the angles at every 15 fps time exactly.
Frame analytic_frame(double t) {
  Frame f = rest_frame();
  f[0] = 3 * t;  // the root walks along x
  set(f, 4, Z, -70 + 100 * t);
  set(f, 5, Y, 10 - 150 * t);
  set(f, 7, X, 20 - 80 * t);
  return f;
}

void expect_resampled(double source_fps) {
  const int source_frames = static_cast<int>(std::lround(2.0 * source_fps)) + 1;  // 2 s
  std::vector<Frame> frames;
  for (int i = 0; i < source_frames; ++i) frames.push_back(analytic_frame(i / source_fps));
  const Clip clip = import_text(test::bvh_text(test::upper_body(), frames, 1.0 / source_fps)).clip;
  EXPECT_EQ(clip.frame_count(), 31) << source_fps << " fps";  // 0 … 2 s at 15 fps
  const std::vector<FixtureJoint> joints = test::upper_body();
  for (Eigen::Index k = 0; k < clip.frame_count(); ++k)
    for (int bone : kBodyBones) {
      const Eigen::Vector3d expected = expected_body_vector(joints, analytic_frame(k / 15.0), bone);
      EXPECT_LT((bone_vector(clip.dir_vecs, k, bone).cast<double>() - expected).norm(), 1e-5)
          << source_fps << " fps, frame " << k << ", bone " << bone;
    }
}

TEST(BvhImport, ResamplesThirtyToFifteenFps) { expect_resampled(30); }
TEST(BvhImport, ResamplesSixtyToFifteenFps) { expect_resampled(60); }
TEST(BvhImport, ResamplesTwentyFourToFifteenFpsByInterpolatingRotations) { expect_resampled(24); }

TEST(BvhImport, FrameCountCoversTheRecording) {
  std::vector<Frame> frames(7, rest_frame());  // 6 intervals of 1/30 s = 0.2 s → 0, 1/15, 2/15, 3/15
  EXPECT_EQ(import_text(test::bvh_text(test::upper_body(), frames, 1.0 / 30)).clip.frame_count(), 4);
  EXPECT_EQ(import_text(test::bvh_text(test::upper_body(), frames, 0.0333333)).clip.frame_count(), 4);
}

TEST(BvhImport, MappingErrorsNameTheJoint) {
  BvhImportOptions options;
  options.bone_map = fixture_map();
  options.bone_map->joints[ted10::kLeftElbow] = "LeftElbowThatIsNotThere";
  const BvhMotion motion = parse_bvh(test::bvh_text(test::upper_body(), {rest_frame()}, 0.1), "m.bvh");
  try {
    import_bvh(motion, options, "m.bvh");
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("l_elbow"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("LeftElbowThatIsNotThere"), std::string::npos) << error.what();
  }
  options.bone_map->joints[ted10::kLeftElbow].reset();
  EXPECT_THROW(import_bvh(motion, options, "m.bvh"), InputError);
}

TEST(BvhImport, TruncatedFileIsAnInputErrorNamingTheFile) {
  const auto dir = test::scratch_dir("bvh-import-truncated");
  std::string text = test::bvh_text(test::upper_body(), arm_poses(), 1.0 / 30);
  text.resize(text.size() - 40);
  std::ofstream(dir / "cut.bvh") << text;
  BvhImportOptions options;
  options.bone_map = fixture_map();
  try {
    import_bvh_file(dir / "cut.bvh", options);
    ADD_FAILURE() << "no error";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("cut.bvh"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("line"), std::string::npos) << error.what();
  }
}

// Optional tier: real conversational mocap (Bandai-Namco, 30 fps, joints named "UpperArm_L").
TEST(BvhImportSharedData, BandaiFilesImportWithTheHeadAboveTheSpine) {
  const auto shared = test::shared_data_dir();
  if (!shared || !std::filesystem::is_directory(*shared / "bvh")) GTEST_SKIP() << "no shared data";
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(*shared / "bvh")) {
    if (entry.path().extension() != ".bvh") continue;
    ++files;
    const BvhMotion motion = read_bvh(entry.path());
    const BvhImport result = import_bvh(motion, {}, entry.path().string());
    const Clip& clip = result.clip;
    const double duration = (motion.frame_count() - 1) * motion.frame_time_s;
    EXPECT_EQ(clip.frame_count(), static_cast<Eigen::Index>(std::floor(duration * 15 + 1e-3)) + 1);
    EXPECT_EQ(clip.frame_count(), (motion.frame_count() - 1) / 2 + 1) << "30 → 15 fps";
    for (Eigen::Index f = 0; f < clip.frame_count(); ++f) {
      for (int b = 0; b < ted10::kBoneCount; ++b)
        EXPECT_NEAR(bone_vector(clip.dir_vecs, f, b).norm(), 1.0f, 1e-4f);
      EXPECT_LT(bone_vector(clip.dir_vecs, f, 0).y(), -0.5f) << entry.path() << " frame " << f;  // spine→neck up
      EXPECT_LT(bone_vector(clip.dir_vecs, f, 3).x(), 0.0f) << "neck→left shoulder at −x";
      EXPECT_GT(bone_vector(clip.dir_vecs, f, 6).x(), 0.0f) << "neck→right shoulder at +x";
    }
  }
  EXPECT_EQ(files, 3);
}

}  // namespace
}  // namespace gesturegen
