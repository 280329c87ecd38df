// A new entry's motion (core/gesture_dictionary/entry_motion.h): a BVH's frame range and stroke,
// counted at the BVH's own rate, land on the right frames at 15 fps; a clip's at its 15 fps; each
// bad range, stroke or file is refused naming the option.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/data/bvh_import.h"
#include "core/data/clip.h"
#include "core/gesture_dictionary/entry_motion.h"
#include "core/gesture_dictionary/gesture_dictionary.h"
#include "core/metrics/semantic_error.h"
#include "test_support/bvh_fixture.h"
#include "test_support/input_error_of.h"
#include "test_support/wobbling_poses.h"

namespace gesturegen {
namespace {

namespace fs = std::filesystem;

class EntryMotion : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gesturegen_entry_motion_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    // 60 frames at 30 fps: the left arm rises and the right elbow bends, frame by frame.
    std::vector<std::vector<double>> frames;
    for (int i = 0; i < 60; ++i) {
      std::vector<double> f(6 + 9 * 3, 0.0);
      f[1] = 100;
      f[6 + 3 * 3 + 0] = -70 + 2 * i;   // LeftArm Z
      f[6 + 3 * 7 + 2] = 20 + 1.5 * i;  // RightForeArm Y
      frames.push_back(f);
    }
    std::ofstream(dir_ / "take.bvh") << test::bvh_text(test::upper_body(), frames, 1.0 / 30);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(EntryMotion, ABvhRangeAndStrokeCountTheBvhsFramesAndLandOnThe15FpsFrames) {
  BvhImportOptions options;
  const PoseSequence whole = import_bvh_file(dir_ / "take.bvh", options).clip.dir_vecs;
  EntryMotionRequest request;
  request.frames = FrameRange{10, 40};  // 1/3 s to 4/3 s: 15-fps frames 5 to 19
  request.stroke = 25;                  // 5/6 s: 15-fps frame 12.5, taken as 13
  const auto motion = entry_motion_from_file(dir_ / "take.bvh", request);
  ASSERT_EQ(motion.dir_vecs.rows(), 15);
  EXPECT_EQ(motion.stroke, 8);
  EXPECT_LT((motion.dir_vecs - whole.middleRows(5, 15)).cwiseAbs().maxCoeff(), 1e-6f);
  EXPECT_EQ(motion.source["kind"], "bvh");
  EXPECT_EQ(motion.source["frames"], nlohmann::json({10, 40}));
  EXPECT_EQ(motion.source["stroke"], 25);
}

TEST_F(EntryMotion, WithoutAStrokeTheApexIsTaken) {
  const auto motion = entry_motion_from_file(dir_ / "take.bvh", {});
  EXPECT_EQ(motion.dir_vecs.rows(), 30);  // 59/30 s at 15 fps: frames 0 to 29
  // The arms only ever move away from the first frame: the last frame is farthest.
  EXPECT_EQ(motion.stroke, 29);
  EXPECT_EQ(default_stroke(motion.dir_vecs), 29);
}

TEST_F(EntryMotion, BadRangesStrokesAndFilesAreRefusedNamingTheOption) {
  EntryMotionRequest request;
  request.frames = FrameRange{50, 70};
  EXPECT_NE(test::input_error_of([&] { entry_motion_from_file(dir_ / "take.bvh", request); }).find("--frames: 50:70 lies outside the motion's 60 frames"),
            std::string::npos);
  request.frames = FrameRange{10, 14};  // 15-fps frames 5 and 6: too short
  EXPECT_NE(test::input_error_of([&] { entry_motion_from_file(dir_ / "take.bvh", request); }).find("--frames: covers 2 frames"),
            std::string::npos);
  request.frames = FrameRange{10, 40};
  request.stroke = 40;
  EXPECT_NE(test::input_error_of([&] { entry_motion_from_file(dir_ / "take.bvh", request); }).find("--stroke"),
            std::string::npos);
  request.stroke.reset();
  BoneMap wrong;
  wrong.joints[ted10::kSpine] = "NoSuchJoint";
  request.bone_map = wrong;
  request.bone_map_source = "wrong.json";
  EXPECT_NE(test::input_error_of([&] { entry_motion_from_file(dir_ / "take.bvh", request); }).find("--bonemap wrong.json"),
            std::string::npos);
  EXPECT_THROW(parse_frame_range("40:10"), InputError);
  EXPECT_THROW(parse_frame_range("10-40"), InputError);
  EXPECT_THROW(parse_frame_range("a:4"), InputError);
  EXPECT_EQ(parse_frame_range("120:165").end, 165);
}

TEST_F(EntryMotion, AClipIsCutAtIts15FpsFramesInTheDatasetFrameAndOtherRatesAreRefused) {
  Clip clip;
  clip.dir_vecs = test::wobbling_poses(20, 0.3);
  clip.frame = CoordinateFrame::Gltf;
  write_clip(dir_ / "a.clip.json", clip);
  EntryMotionRequest request;
  request.frames = FrameRange{2, 8};
  request.stroke = 5;
  const auto motion = entry_motion_from_file(dir_ / "a.clip.json", request);
  ASSERT_EQ(motion.dir_vecs.rows(), 6);
  EXPECT_EQ(motion.stroke, 3);
  const PoseSequence dataset = convert_frame(clip.dir_vecs, CoordinateFrame::Gltf, CoordinateFrame::Dataset);
  EXPECT_LT((motion.dir_vecs - dataset.middleRows(2, 6)).cwiseAbs().maxCoeff(), 1e-5f);
  clip.fps = 30;
  write_clip(dir_ / "b.clip.json", clip);
  EXPECT_NE(test::input_error_of([&] { entry_motion_from_file(dir_ / "b.clip.json", request); }).find("fps: is 30"),
            std::string::npos);
}

}  // namespace
}  // namespace gesturegen
