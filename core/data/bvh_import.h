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
// 3. Body frame, one rotation for the whole clip (turns of the body stay in the motion):
//    up = spine→neck averaged over all frames, snapped to the nearest file axis when within 35°
//    of it (the file's own Y-up or Z-up; a leaning speaker keeps the lean); facing = (shoulder
//    line r→l) × up, averaged and made perpendicular to up. Right-handed files are assumed.
//    Lengths never matter: direction vectors are scale-free, so cm and m give the same clip.
// 4. Head: when both nose and head are mapped, their positions are used. Otherwise (the usual
//    case: a "Head" joint only) the head's up direction is neck → the head joint's End Site
//    (or the head joint when it has none) and the two head vectors are built from it and the
//    body's facing with the ted10 mean pose's proportions: nods move them, head yaw does not.
#include <filesystem>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/data/bvh_reader.h"
#include "core/data/clip.h"
#include "core/skeleton/bone_map.h"

namespace gesturegen {

struct BvhImportOptions {
  double fps = 15.0;               // output frames per second (> 0)
  std::optional<BoneMap> bone_map; // nullopt: detect_bone_map on the joint names
};

// The rotation from the BVH file's axes to the dataset frame that step 3 chose, and the
// file-space up and facing it came from (unit vectors).
struct BodyFrame {
  Eigen::Matrix3d file_to_dataset;
  Eigen::Vector3d up_in_file;
  Eigen::Vector3d facing_in_file;
};

struct BvhImport {
  Clip clip;              // fps as asked, frame Dataset, provenance naming the file and mapping
  BodyFrame body_frame;
  BoneMap bone_map;       // the mapping used
};

// `source` names the motion in error messages. Throws InputError for a mapping naming joints the
// file does not have, a motion with no frames, or a pose from which no facing can be told.
BvhImport import_bvh(const BvhMotion& motion, const BvhImportOptions& options, const std::string& source);
BvhImport import_bvh_file(const std::filesystem::path& path, const BvhImportOptions& options);

}  // namespace gesturegen
