#pragma once
// A sequence of ted10 poses: one row per frame, 27 floats = 9 bones × (x, y, z), row-major and
// contiguous so numpy can view it without a copy. Which coordinate frame the vectors are in is
// carried beside it (see coordinate_frame.h), never guessed.
#include <Eigen/Core>

#include "core/skeleton/ted10.h"

namespace gesturegen {

using PoseSequence = Eigen::Matrix<float, Eigen::Dynamic, ted10::kPoseDims, Eigen::RowMajor>;

// The direction vector of one bone in one frame, as a writable 3-vector view.
inline Eigen::Map<Eigen::Vector3f> bone_vector(PoseSequence& poses, Eigen::Index frame, int bone) {
  return Eigen::Map<Eigen::Vector3f>(poses.row(frame).data() + 3 * bone);
}
inline Eigen::Vector3f bone_vector(const PoseSequence& poses, Eigen::Index frame, int bone) {
  return Eigen::Map<const Eigen::Vector3f>(poses.row(frame).data() + 3 * bone);
}

}  // namespace gesturegen
