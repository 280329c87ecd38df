#pragma once
// BVH motion → a ted10 clip in the dataset frame (up −y, facing +z, the character's left −x),
// at a chosen frame rate (15 fps by default).
//
// 1. Joints: an explicit bone map, or detect_bone_map on the BVH joint names. "#<index>" names
//    address joints by their order in the file.
// 2. Resampling: output frame k is at time k / fps seconds; the local rotation of every joint is
//    slerped and its translation lerped between the two stored frames around that time, then
//    forward kinematics runs (never frames dropped or repeated). Output frames cover
//    [0, (frames − 1) · frame_time]: ⌊(frames − 1) · frame_time · fps + 0.001⌋ + 1 of them.
// 3. The joints' positions become direction vectors by posed_joints_to_dir_vecs
//    (core/data/posed_joints.h): the body frame from the motion's own up and facing (Y-up or
//    Z-up, any unit), and, when only a "Head" joint is mapped (the usual case), the head's up
//    direction from the neck to the head joint's End Site (or the head joint when it has none).
#include <filesystem>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/data/bvh_reader.h"
#include "core/data/clip.h"
#include "core/data/posed_joints.h"
#include "core/skeleton/bone_map.h"

namespace gesturegen {

struct BvhImportOptions {
  double fps = 15.0;               // output frames per second (> 0)
  std::optional<BoneMap> bone_map; // nullopt: detect_bone_map on the joint names
};

struct BvhImport {
  Clip clip;              // fps as asked, frame Dataset, provenance naming the file and mapping
  BodyFrame body_frame;   // step 3's rotation from the file's axes (posed_joints.h)
  BoneMap bone_map;       // the mapping used
};

// `source` names the motion in error messages. Throws InputError for a mapping naming joints the
// file does not have, a motion with no frames, or a pose from which no facing can be told.
BvhImport import_bvh(const BvhMotion& motion, const BvhImportOptions& options, const std::string& source);
BvhImport import_bvh_file(const std::filesystem::path& path, const BvhImportOptions& options);

}  // namespace gesturegen
