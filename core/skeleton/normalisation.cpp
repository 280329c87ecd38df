#include "core/skeleton/normalisation.h"

#include "core/skeleton/direction_vectors.h"

namespace gesturegen {

PoseSequence mean_pose_frame() {
  PoseSequence mean(1, ted10::kPoseDims);
  for (int b = 0; b < ted10::kBoneCount; ++b) bone_vector(mean, 0, b) = ted10::mean_dir_vec()[b];
  return mean;
}

PoseSequence subtract_mean_pose(const PoseSequence& dir_vecs) {
  return dir_vecs.rowwise() - mean_pose_frame().row(0);
}

PoseSequence add_mean_pose(const PoseSequence& model_output) {
  PoseSequence poses = model_output.rowwise() + mean_pose_frame().row(0);
  normalise_bone_vectors(poses);
  return poses;
}

}  // namespace gesturegen
