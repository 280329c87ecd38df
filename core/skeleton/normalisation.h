#pragma once
// The model's normalisation (DESIGN §4): it sees dir_vec − mean_dir_vec and its output gets
// mean_dir_vec added back. Both work in the dataset frame only.
#include "core/skeleton/pose_sequence.h"

namespace gesturegen {

// dir_vecs (dataset frame) → model input: subtracts ted10::mean_dir_vec() from every frame.
PoseSequence subtract_mean_pose(const PoseSequence& dir_vecs);

// Model output → dir_vecs (dataset frame): adds the mean back and rescales each bone to unit
// length, so the result is a valid pose whatever the network produced.
PoseSequence add_mean_pose(const PoseSequence& model_output);

// The mean pose itself as one frame, raw: each vector is a mean of unit vectors, so its length
// is below 1 (0.86 for the forearms to 0.97 for the spine). Normalise it to draw it.
PoseSequence mean_pose_frame();

}  // namespace gesturegen
