#include "core/skeleton/coordinate_frame.h"

namespace gesturegen {

std::string_view frame_name(CoordinateFrame frame) {
  return frame == CoordinateFrame::Dataset ? "dataset" : "gltf";
}

std::optional<CoordinateFrame> parse_frame_name(std::string_view name) {
  if (name == "dataset") return CoordinateFrame::Dataset;
  if (name == "gltf") return CoordinateFrame::Gltf;
  return std::nullopt;
}

Eigen::Vector3f up_direction(CoordinateFrame frame) {
  return frame == CoordinateFrame::Dataset ? Eigen::Vector3f(0.0f, -1.0f, 0.0f) : Eigen::Vector3f(0.0f, 1.0f, 0.0f);
}

Eigen::Matrix3f frame_rotation(CoordinateFrame from, CoordinateFrame to) {
  if (from == to) return Eigen::Matrix3f::Identity();
  // 180° about z, in either direction.
  return Eigen::Vector3f(-1.0f, -1.0f, 1.0f).asDiagonal();
}

PoseSequence convert_frame(const PoseSequence& poses, CoordinateFrame from, CoordinateFrame to) {
  const Eigen::Matrix3f rotation = frame_rotation(from, to);
  PoseSequence converted(poses.rows(), ted10::kPoseDims);
  for (Eigen::Index f = 0; f < poses.rows(); ++f)
    for (int b = 0; b < ted10::kBoneCount; ++b)
      bone_vector(converted, f, b) = rotation * bone_vector(poses, f, b);
  return converted;
}

}  // namespace gesturegen
