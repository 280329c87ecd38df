#pragma once
// Reading BVH motion capture (Biovision Hierarchy), the form studio mocap, BEAT and GENEA ship.
//   HIERARCHY  ROOT/JOINT name { OFFSET x y z  CHANNELS n c1 … cn  JOINT … | End Site { OFFSET } }
//   MOTION     Frames: N   Frame Time: dt   then N lines of numbers, one per channel in order.
// Accepted: several ROOTs, any channel order, any subset of the six channels on any joint
// (3 rotations, 6 with positions, 0, …), End Sites, zero-length offsets. A position channel
// replaces the corresponding component of the joint's OFFSET. Rotations are in degrees and
// compose in the order listed: "Zrotation Xrotation Yrotation" means R = Rz · Rx · Ry acting on
// column vectors of the joint's own space (child → parent). Lengths stay in the file's unit
// (cm or m); axes stay the file's own (Y-up or Z-up): no conversion happens here.
// Bad input (truncated file, a frame line with the wrong number of values, an unknown channel
// name, a non-number) throws InputError naming the file and the line.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/skeleton/rig.h"

namespace gesturegen {

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

// A joint's pose relative to its parent (the file's axes and unit).
struct BvhLocalPose {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

struct BvhMotion {
  // Joints in file order (parents first). rest_translation = OFFSET, rest_rotation = identity,
  // source_index = the joint's position in the file. End Sites are not joints; see end_sites.
  Rig rig;
  std::vector<std::vector<BvhChannel>> channels;          // per joint, in file order
  std::vector<int> first_column;                          // per joint: its first value on a frame line
  std::vector<std::optional<Eigen::Vector3d>> end_sites;  // per joint: OFFSET of its End Site, if any
  double frame_time_s = 0;                                // seconds between frames (> 0)
  // frames × channel_count, the raw numbers of the MOTION section (degrees / file units).
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> values;

  int joint_count() const { return static_cast<int>(rig.joints.size()); }
  int frame_count() const { return static_cast<int>(values.rows()); }
  int channel_count() const { return static_cast<int>(values.cols()); }
  double fps() const { return 1.0 / frame_time_s; }
  // Index of the joint with this name (exact), or of "#<source_index>", or −1.
  int joint_index(const std::string& name) const;
  std::vector<std::string> joint_names() const;  // in file order

  // The local pose of every joint at one frame: channels applied over the rest offset.
  std::vector<BvhLocalPose> local_poses(int frame) const;
};

BvhMotion read_bvh(const std::filesystem::path& path);
// `source` names the text in error messages (usually its path).
BvhMotion parse_bvh(const std::string& text, const std::string& source);

// Forward kinematics: world (file-space) position of every joint, and of every End Site
// (nullopt for joints without one), from local poses of all joints.
struct BvhWorldPositions {
  std::vector<Eigen::Vector3d> joints;
  std::vector<std::optional<Eigen::Vector3d>> end_sites;
};
BvhWorldPositions forward_kinematics(const BvhMotion& motion, const std::vector<BvhLocalPose>& local);

// Local poses at time t seconds (0 = first frame), between stored frames by slerp of every
// joint's local rotation and lerp of its translation; clamped to the first and last frame.
std::vector<BvhLocalPose> sample_local_poses(const BvhMotion& motion, double time_s);

}  // namespace gesturegen
