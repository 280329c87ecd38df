#pragma once
// BVH files written by the tests, with joint positions the tests compute themselves (their own
// forward kinematics with Eigen::AngleAxis, not the reader's), so the reader and importer are
// checked against an independent answer.
#include <cmath>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace gesturegen::test {

struct FixtureJoint {
  std::string name;
  int parent;                       // −1 for the root
  Eigen::Vector3d offset;
  std::vector<std::string> channels;  // BVH channel names in file order
  std::optional<Eigen::Vector3d> end_site;
};

inline std::string bvh_text(const std::vector<FixtureJoint>& joints, const std::vector<std::vector<double>>& frames,
                            double frame_time) {
  std::ostringstream out;
  out.precision(17);
  std::function<void(int, int)> write = [&](int j, int depth) {
    const std::string pad(2 * depth, ' ');
    const FixtureJoint& joint = joints[j];
    out << pad << (joint.parent < 0 ? "ROOT " : "JOINT ") << joint.name << "\n" << pad << "{\n";
    out << pad << "  OFFSET " << joint.offset.x() << " " << joint.offset.y() << " " << joint.offset.z() << "\n";
    out << pad << "  CHANNELS " << joint.channels.size();
    for (const std::string& c : joint.channels) out << " " << c;
    out << "\n";
    for (int k = 0; k < static_cast<int>(joints.size()); ++k)
      if (joints[k].parent == j) write(k, depth + 1);
    if (joint.end_site)
      out << pad << "  End Site\n" << pad << "  {\n" << pad << "    OFFSET " << joint.end_site->x() << " "
          << joint.end_site->y() << " " << joint.end_site->z() << "\n" << pad << "  }\n";
    out << pad << "}\n";
  };
  out << "HIERARCHY\n";
  for (int j = 0; j < static_cast<int>(joints.size()); ++j)
    if (joints[j].parent < 0) write(j, 0);
  out << "MOTION\nFrames: " << frames.size() << "\nFrame Time: " << frame_time << "\n";
  for (const auto& frame : frames) {
    for (size_t i = 0; i < frame.size(); ++i) out << (i ? " " : "") << frame[i];
    out << "\n";
  }
  return out.str();
}

// Rotation of one BVH channel name by `degrees` (identity for position channels).
inline Eigen::Matrix3d channel_rotation(const std::string& channel, double degrees) {
  const double r = degrees * M_PI / 180.0;
  if (channel == "Xrotation") return Eigen::AngleAxisd(r, Eigen::Vector3d::UnitX()).toRotationMatrix();
  if (channel == "Yrotation") return Eigen::AngleAxisd(r, Eigen::Vector3d::UnitY()).toRotationMatrix();
  if (channel == "Zrotation") return Eigen::AngleAxisd(r, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return Eigen::Matrix3d::Identity();
}

// World positions of the joints for one frame of values (same layout as the file), computed
// with matrices: parent-first order is required of `joints`.
inline std::vector<Eigen::Vector3d> fixture_positions(const std::vector<FixtureJoint>& joints,
                                                      const std::vector<double>& values) {
  std::vector<Eigen::Vector3d> position(joints.size());
  std::vector<Eigen::Matrix3d> rotation(joints.size());
  size_t column = 0;
  for (size_t j = 0; j < joints.size(); ++j) {
    Eigen::Vector3d translation = joints[j].offset;
    Eigen::Matrix3d local = Eigen::Matrix3d::Identity();
    for (const std::string& c : joints[j].channels) {
      const double v = values[column++];
      if (c == "Xposition") translation.x() = v;
      else if (c == "Yposition") translation.y() = v;
      else if (c == "Zposition") translation.z() = v;
      else local = local * channel_rotation(c, v);
    }
    const int p = joints[j].parent;
    if (p < 0) {
      rotation[j] = local;
      position[j] = translation;
    } else {
      rotation[j] = rotation[p] * local;
      position[j] = position[p] + rotation[p] * translation;
    }
  }
  return position;
}

// An upper body standing Y-up, facing +z, its left at +x, in centimetres, arms in a T:
// 0 Hips (6 ch, root), 1 Spine, 2 Neck, 3 Head (End Site above), 4 LeftArm, 5 LeftForeArm,
// 6 LeftHand, 7 RightArm, 8 RightForeArm, 9 RightHand — all but the root with 3 rotations ZXY.
inline std::vector<FixtureJoint> upper_body() {
  const std::vector<std::string> rot = {"Zrotation", "Xrotation", "Yrotation"};
  return {
      {"Hips", -1, {0, 100, 0}, {"Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"}, {}},
      {"Spine", 0, {0, 10, 0}, rot, {}},
      {"Neck", 1, {0, 40, 0}, rot, {}},
      {"Head", 2, {0, 10, 1}, rot, Eigen::Vector3d(0, 15, 0)},
      {"LeftArm", 2, {18, -5, 0}, rot, {}},
      {"LeftForeArm", 4, {30, 0, 0}, rot, {}},
      {"LeftHand", 5, {28, 0, 0}, rot, Eigen::Vector3d(8, 0, 0)},
      {"RightArm", 2, {-18, -5, 0}, rot, {}},
      {"RightForeArm", 7, {-30, 0, 0}, rot, {}},
      {"RightHand", 8, {-28, 0, 0}, rot, Eigen::Vector3d(-8, 0, 0)},
  };
}

}  // namespace gesturegen::test
