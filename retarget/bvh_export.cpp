#include "retarget/bvh_export.h"

#include <cmath>
#include <functional>
#include <sstream>

#include <cstdio>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "retarget/rotation_math.h"

namespace gesturegen {

using Eigen::Quaternionf;
using Eigen::Vector3f;

namespace {


template <typename... Args>
std::string format(const char* pattern, Args... args) {
  char buffer[256];
  std::snprintf(buffer, sizeof buffer, pattern, args...);
  return buffer;
}

// Angles (z, x, y) in radians with R = Rz·Rx·Ry, the one of the two solutions nearest `previous`,
// each unwrapped by whole turns towards it.
Eigen::Vector3d zxy_angles(const Quaternionf& q, const Eigen::Vector3d& previous) {
  const Eigen::Matrix3d r = q.cast<double>().toRotationMatrix();
  const Eigen::Vector3d first = r.eulerAngles(2, 0, 1);
  const Eigen::Vector3d second(first[0] + kPi, kPi - first[1], first[2] + kPi);
  auto unwrap = [&](Eigen::Vector3d angles) {
    for (int i = 0; i < 3; ++i) angles[i] -= 2 * kPi * std::round((angles[i] - previous[i]) / (2 * kPi));
    return angles;
  };
  const Eigen::Vector3d a = unwrap(first), b = unwrap(second);
  return (a - previous).squaredNorm() <= (b - previous).squaredNorm() ? a : b;
}

}  // namespace

std::string bvh_text(const Rig& rig, const JointAnimation& animation) {
  const auto rest = world_transforms(rig);
  std::vector<Quaternionf> rest_rotation;
  for (const auto& transform : rest) rest_rotation.emplace_back(transform.rotation());
  std::vector<std::vector<int>> children(rig.joints.size());
  std::vector<int> roots;
  for (size_t j = 0; j < rig.joints.size(); ++j)
    (rig.joints[j].parent < 0 ? roots : children[rig.joints[j].parent]).push_back(static_cast<int>(j));

  std::ostringstream out;
  std::vector<int> order;  // joints in the order their channels appear
  auto name = [&](int j) {
    std::string n = rig.address(j);
    for (char& c : n)
      if (std::isspace(static_cast<unsigned char>(c))) c = '_';
    return n;
  };
  std::function<void(int, int)> write = [&](int j, int depth) {
    const std::string indent(2 * depth, ' ');
    const int parent = rig.joints[j].parent;
    const Vector3f offset = parent < 0 ? Vector3f(rest[j].translation())
                                       : Vector3f(rest[j].translation() - rest[parent].translation());
    out << indent << (parent < 0 ? "ROOT " : "JOINT ") << name(j) << "\n" << indent << "{\n";
    out << indent << format("  OFFSET %.6f %.6f %.6f\n", offset.x(), offset.y(), offset.z());
    out << indent << (parent < 0 ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                                 : "  CHANNELS 3 Zrotation Xrotation Yrotation\n");
    order.push_back(j);
    for (int child : children[j]) write(child, depth + 1);
    if (children[j].empty()) {
      const Vector3f tip = offset.norm() > 0 ? Vector3f(offset * 0.25f) : Vector3f(0, 0.05f, 0);
      out << indent << "  End Site\n" << indent << "  {\n"
          << indent << format("    OFFSET %.6f %.6f %.6f\n", tip.x(), tip.y(), tip.z())
          << indent << "  }\n";
    }
    out << indent << "}\n";
  };
  out << "HIERARCHY\n";
  for (int root : roots) write(root, 0);
  out << "MOTION\nFrames: " << animation.frame_count() << "\n"
      << format("Frame Time: %.8f\n", 1.0 / animation.fps);

  std::vector<Eigen::Vector3d> previous(rig.joints.size(), Eigen::Vector3d::Zero());
  for (Eigen::Index f = 0; f < animation.frame_count(); ++f) {
    const std::vector<Quaternionf> pose = animation.full_pose(rig, f);
    const auto world = world_transforms(rig, &pose);
    std::vector<Quaternionf> change(rig.joints.size());
    for (size_t j = 0; j < rig.joints.size(); ++j)
      change[j] = (Quaternionf(world[j].rotation()) * rest_rotation[j].conjugate()).normalized();
    std::string line;
    for (int j : order) {
      const int parent = rig.joints[j].parent;
      if (parent < 0) {
        const Vector3f p = world[j].translation();
        line += format("%.6f %.6f %.6f ", p.x(), p.y(), p.z());
      }
      const Quaternionf local = parent < 0 ? change[j] : (change[parent].conjugate() * change[j]).normalized();
      previous[j] = zxy_angles(local, previous[j]);
      line += format("%.6f %.6f %.6f ", previous[j][0] * 180 / kPi, previous[j][1] * 180 / kPi,
                          previous[j][2] * 180 / kPi);
    }
    line.back() = '\n';
    out << line;
  }
  return out.str();
}

BvhExportResult export_clip_bvh(const RetargetRequest& request) {
  if (request.out_path.extension() != ".bvh") throw InputError("--out", request.out_path.string(), "must end in .bvh");
  const ClipOnRig on_rig = retarget_clip_file(request);
  write_text_atomically(request.out_path, bvh_text(on_rig.rig.rig, on_rig.retargeted.animation));
  return {static_cast<int>(on_rig.rig.rig.joints.size()), on_rig.retargeted.animation.frame_count()};
}

}  // namespace gesturegen
