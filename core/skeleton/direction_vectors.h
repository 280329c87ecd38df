#pragma once
// Direction vectors ↔ joint positions for ted10. Positions are in the same frame as the vectors
// (dataset or glTF); the spine joint is the origin unless a root is given.
#include <array>

#include <Eigen/Core>

#include "core/skeleton/pose_sequence.h"

namespace gesturegen {

using JointPositions = std::array<Eigen::Vector3f, ted10::kJointCount>;

// Places the joints by walking the bones from the spine with the mean bone lengths of ted10
// (scaled by `scale`). Vectors need not be unit: each is normalised first, so a model's raw
// output draws a skeleton of the right proportions. A zero vector leaves the child on its parent.
JointPositions joint_positions(const PoseSequence& poses, Eigen::Index frame, float scale = 1.0f,
                               const Eigen::Vector3f& root = Eigen::Vector3f::Zero());

// Unit direction vectors from joint positions (one frame). Throws InputError(source, "joint …",
// "…") when a bone has zero length, since no direction can be given for it.
Eigen::Matrix<float, 1, ted10::kPoseDims> direction_vectors(const JointPositions& joints,
                                                            const char* source = "joint positions");

// Rescales every bone vector of every frame to unit length (zero vectors stay zero).
void normalise_bone_vectors(PoseSequence& poses);

}  // namespace gesturegen
