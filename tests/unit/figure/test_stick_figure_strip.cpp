// Stick-figure strips: frame ranges parse as documented, the image has the documented size,
// joints are drawn where the documented projection of an independently computed pose puts them,
// the background stays transparent, and different clips give different rows.
#include <cmath>

#include <ImfRgbaFile.h>
#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/figure/stick_figure_strip.h"
#include "unit/figure/hand_walked_joints.h"
#include "core/image/exr_writer.h"
#include "test_support/test_paths.h"

namespace gesturegen::figure {
namespace {

// The mean pose, repeated, in the glTF frame: (x, y, z) of the dataset frame → (−x, −y, z).
PoseSequence mean_pose_gltf(int frames) {
  PoseSequence poses(frames, ted10::kPoseDims);
  for (int f = 0; f < frames; ++f)
    for (int b = 0; b < ted10::kBoneCount; ++b) {
      const Eigen::Vector3f v = ted10::mean_dir_vec()[b];
      bone_vector(poses, f, b) = Eigen::Vector3f(-v.x(), -v.y(), v.z()).normalized();
    }
  return poses;
}

TEST(FrameRange, ParsesSlicesAndRejectsNonsense) {
  const FrameRange range = parse_frame_range("10:40:10", "--frames");
  EXPECT_EQ(range.frames(), (std::vector<int>{10, 20, 30}));
  EXPECT_EQ(parse_frame_range("3:6", "--frames").frames(), (std::vector<int>{3, 4, 5}));
  for (const char* bad : {"", "5", "a:b", "4:2", "0:10:0", "0:10:-2", "1:2:3:4", "-1:5", "2:9x"}) {
    try {
      parse_frame_range(bad, "--frames");
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& error) {
      EXPECT_EQ(error.source(), "--frames") << bad;
    }
  }
  EXPECT_EQ(whole_clip_range(30).frames(), (std::vector<int>{0, 4, 8, 12, 16, 20, 24, 28}));
}

TEST(FrameRange, RangePastTheClipNamesTheClip) {
  try {
    check_range_fits(parse_frame_range("0:20:5", "--frames"), 12, "talk.clip.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(error.source(), "talk.clip.json");
    EXPECT_EQ(error.field(), "--frames");
  }
  EXPECT_NO_THROW(check_range_fits(parse_frame_range("0:20:5", "--frames"), 16, "talk.clip.json"));
}

TEST(StickFigureStrip, SizeFollowsTheDocumentedLayout) {
  StripStyle style;
  style.cell_height = 100;  // u = 50, font scale 1
  const std::vector<StripRow> rows = {{"A", mean_pose_gltf(10)}, {"B", mean_pose_gltf(10)}};
  const image::RgbaImage plain = draw_stick_figure_strips(rows, parse_frame_range("0:10:3", "f"), style);
  // 4 frames × 110 + 16 margin; 2 rows × (13 title + 100 + 13 label) + 16.
  EXPECT_EQ(plain.width, 4 * 110 + 16);
  EXPECT_EQ(plain.height, 2 * (13 + 100 + 13) + 16);
  style.stacked = true;
  const image::RgbaImage stacked = draw_stick_figure_strips(rows, parse_frame_range("0:10:3", "f"), style);
  EXPECT_EQ(stacked.width, 5 * 110 + 10 + 16);
  EXPECT_EQ(stacked.height, plain.height);
}

TEST(StickFigureStrip, JointsAreDrawnWhereTheFrontViewPutsThemAndTheBackgroundIsClear) {
  StripStyle style;
  style.cell_height = 200;
  const PoseSequence poses = mean_pose_gltf(4);
  const std::vector<StripRow> rows = {{"MEAN", poses}};
  const image::RgbaImage strip = draw_stick_figure_strips(rows, parse_frame_range("0:4:2", "f"), style);
  const StripLayout layout(style, 1, 2);
  const auto joints = walk_bones(poses, 0);
  for (int column = 0; column < 2; ++column) {
    const image::Point origin = layout.cell_origin(0, column);
    for (int j = 0; j < 10; ++j) {
      // Documented projection: (cx + 1.1u + x·u, cy + 1.25u − y·u), u = 100.
      const float px = origin.x + 110.0f + joints[j].x() * 100.0f;
      const float py = origin.y + 125.0f - joints[j].y() * 100.0f;
      EXPECT_GT(strip.at(static_cast<int>(px), static_cast<int>(py))[3], 0.9f) << "joint " << j << " column " << column;
    }
    // Cell corners are empty.
    EXPECT_EQ(strip.at(static_cast<int>(origin.x) + 2, static_cast<int>(origin.y) + 2)[3], 0.0f);
    EXPECT_EQ(strip.at(static_cast<int>(origin.x) + 2, static_cast<int>(origin.y) + 195)[3], 0.0f);
  }
  // Front view: the character's left wrist (joint 6) is on the image's right of its right wrist.
  EXPECT_GT(joints[6].x(), joints[9].x());
  // Mean pose: the head is above the spine on screen (y grows downwards).
  EXPECT_LT(layout.project(0, 0, joints[3].x(), joints[3].y()).y, layout.project(0, 0, 0, 0).y);
}

TEST(StickFigureStrip, DifferentClipsDrawDifferentRowsAndTheStackedCellShowsTheSpread) {
  PoseSequence moving = mean_pose_gltf(20);
  for (int f = 1; f < 20; ++f) {  // after frame 0, the left forearm sweeps upwards
    const float a = 0.15f * f;
    bone_vector(moving, f, 5) = Eigen::Vector3f(std::cos(a), std::sin(a), 0.3f).normalized();
  }
  StripStyle style;
  style.cell_height = 200;
  style.stacked = true;
  const std::vector<StripRow> rows = {{"STILL", mean_pose_gltf(20)}, {"MOVING", moving}};
  const image::RgbaImage strip = draw_stick_figure_strips(rows, parse_frame_range("0:20:5", "f"), style);
  const StripLayout layout(style, 2, 4);
  auto cell_alpha = [&](int row, int column) {
    const image::Point o = layout.cell_origin(row, column);
    double sum = 0;
    for (int y = 0; y < layout.cell_height(); ++y)
      for (int x = 0; x < layout.cell_width(); ++x) sum += strip.at(int(o.x) + x, int(o.y) + y)[3];
    return sum;
  };
  auto cell_difference = [&](int row_a, int row_b, int column) {
    const image::Point a = layout.cell_origin(row_a, column), b = layout.cell_origin(row_b, column);
    double sum = 0;
    for (int y = 0; y < layout.cell_height(); ++y)
      for (int x = 0; x < layout.cell_width(); ++x)
        sum += std::abs(strip.at(int(a.x) + x, int(a.y) + y)[3] - strip.at(int(b.x) + x, int(b.y) + y)[3]);
    return sum;
  };
  EXPECT_LT(cell_difference(0, 1, 0), 1.0);   // frame 0: the same pose
  EXPECT_GT(cell_difference(0, 1, 2), 50.0);  // frame 10: the arm has moved
  // The stacked cell of the still clip is one pose drawn 20 times: it covers exactly the pixels
  // one pose covers, fully covered ones at 1 − (1 − 0.15)^20 (alpha 3/20 each); the moving clip's
  // stacked cell spreads over more pixels.
  auto support = [&](int row, int column) {
    const image::Point o = layout.cell_origin(row, column);
    int count = 0;
    for (int y = 0; y < layout.cell_height(); ++y)
      for (int x = 0; x < layout.cell_width(); ++x) count += strip.at(int(o.x) + x, int(o.y) + y)[3] > 0;
    return count;
  };
  EXPECT_EQ(support(0, 4), support(0, 0));
  EXPECT_GT(support(1, 4), support(0, 4) + 100);
  const image::Point still = layout.cell_origin(0, 4), single = layout.cell_origin(0, 0);
  const auto spine = layout.project(0, 0, 0, 0);
  const int dx = int(spine.x - single.x), dy = int(spine.y - single.y);
  EXPECT_FLOAT_EQ(strip.at(int(single.x) + dx, int(single.y) + dy)[3], 1.0f);
  EXPECT_NEAR(strip.at(int(still.x) + dx, int(still.y) + dy)[3], 1 - std::pow(0.85, 20), 1e-3);
  EXPECT_GT(cell_alpha(1, 4), cell_alpha(0, 4));
}

TEST(StickFigureStrip, ExrKeepsTheTransparentBackgroundAndOpaqueStrokes) {
  StripStyle style;
  style.cell_height = 100;
  const std::vector<StripRow> rows = {{"MEAN", mean_pose_gltf(2)}};
  const image::RgbaImage strip = draw_stick_figure_strips(rows, parse_frame_range("0:1", "f"), style);
  const auto path = test::scratch_dir("strip_exr") / "strip.exr";
  image::write_exr(path, strip);
  Imf::RgbaInputFile file(path.c_str());
  ASSERT_TRUE(file.channels() & Imf::WRITE_A);
  const Imath::Box2i window = file.dataWindow();
  const int width = window.max.x - window.min.x + 1, height = window.max.y - window.min.y + 1;
  ASSERT_EQ(width, strip.width);
  ASSERT_EQ(height, strip.height);
  std::vector<Imf::Rgba> pixels(width * height);
  file.setFrameBuffer(pixels.data(), 1, width);
  file.readPixels(window.min.y, window.max.y);
  const StripLayout layout(style, 1, 1);
  const image::Point spine = layout.project(0, 0, 0, 0);
  EXPECT_NEAR(float(pixels[int(spine.y) * width + int(spine.x)].a), 1.0f, 1e-3f);
  EXPECT_EQ(float(pixels[2 * width + 2].a), 0.0f);
}

}  // namespace
}  // namespace gesturegen::figure
