#pragma once
// ted10 direction vectors together with the coordinate frame they are in and their rate, as one
// value. Retargeting takes this, never a PoseSequence with the frame passed beside it, so a clip's
// frame cannot be dropped or swapped for another's on the way (STYLE: a frame mix-up is the bug
// this project is most likely to have).
#include "core/skeleton/coordinate_frame.h"
#include "core/skeleton/pose_sequence.h"

namespace gesturegen {

struct FramedPoses {
  PoseSequence dir_vecs;                              // frames × 27 unit vectors, in `frame`
  CoordinateFrame frame = CoordinateFrame::Dataset;   // dataset (up −y) or gltf (up +y)
  double fps = 15.0;                                  // frame k is at k / fps seconds

  Eigen::Index frame_count() const { return dir_vecs.rows(); }
};

}  // namespace gesturegen
