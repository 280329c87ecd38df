#include "core/figure/stick_pose.h"

namespace gesturegen::figure {

namespace {

enum Group { kTorso = 0, kLeftArm = 1, kRightArm = 2 };

Group bone_group(int bone) {
  const int child = ted10::bones()[bone].child;
  if (child >= ted10::kLeftShoulder && child <= ted10::kLeftWrist) return kLeftArm;
  if (child >= ted10::kRightShoulder && child <= ted10::kRightWrist) return kRightArm;
  return kTorso;
}

const image::LinearColor& group_color(int group) {
  static const image::LinearColor colors[3] = {image::srgb8(0x33, 0x33, 0x33), image::srgb8(0x1f, 0x5f, 0xc4),
                                               image::srgb8(0xd0, 0x3a, 0x2a)};
  return colors[group];
}

}  // namespace

std::vector<image::CoverageMask> pose_masks(int width, int height) {
  return std::vector<image::CoverageMask>(3, image::CoverageMask(width, height));
}

void draw_pose(std::vector<image::CoverageMask>& masks, const JointPositions& joints,
               const PoseProjection& project, float line_width) {
  auto at = [&](int joint) { return project(joints[joint].x(), joints[joint].y()); };
  for (int b = 0; b < ted10::kBoneCount; ++b) {
    const auto& bone = ted10::bones()[b];
    image::CoverageMask& mask = masks[bone_group(b)];
    image::stroke_segment(mask, at(bone.parent), at(bone.child), line_width);
    image::fill_disc(mask, at(bone.child), 0.9f * line_width);
  }
  image::fill_disc(masks[kTorso], at(ted10::kSpine), 0.9f * line_width);
}

void composite_pose(image::RgbaImage& image, std::vector<image::CoverageMask>& masks, float alpha) {
  for (int group = 0; group < 3; ++group) {
    image::LinearColor color = group_color(group);
    color.a = alpha;
    image::composite(image, masks[group], color);
    masks[group].clear();
  }
}

}  // namespace gesturegen::figure
