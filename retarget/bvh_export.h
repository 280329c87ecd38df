#pragma once
// BVH export of a clip retargeted onto a rig (default: the bundled character's skeleton).
// The BVH rest pose has every joint's axes aligned with the rig's world axes (BVH has no rest
// rotations), so a joint's OFFSET is its rest offset from its parent in world axes and its
// rotation channels carry the world-space change from rest, made local to the parent:
//   G_j = W_j(t) · W_j(rest)⁻¹ (world), channel rotation = G_parent⁻¹ · G_j.
// FK of the BVH therefore puts every joint exactly where FK of the rig puts it. Axes and unit are
// the rig's (the default skeleton: +y up, facing +z, metres). Root: 6 channels
// (Xposition Yposition Zposition Zrotation Xrotation Yrotation), other joints 3 (Z X Y), degrees,
// R = Rz·Rx·Ry; Euler angles are unwrapped frame to frame so no channel jumps by 360°.
// Leaf joints get an End Site a quarter of their own bone's length on along it.
#include <filesystem>
#include <string>

#include "core/skeleton/rig.h"
#include "retarget/clip_retargeting.h"
#include "retarget/retarget_solver.h"

namespace gesturegen {

std::string bvh_text(const Rig& rig, const JointAnimation& animation);

// Retargets (retarget_clip_file: rig "default" = the default character's skeleton, or a rig
// file; --fps honoured) and writes BVH atomically. Throws InputError for bad input.
struct BvhExportResult {
  int joints = 0;
  Eigen::Index frames = 0;
};
BvhExportResult export_clip_bvh(const RetargetRequest& request);

}  // namespace gesturegen
