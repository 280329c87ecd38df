#pragma once
// Resampling joint rotations to another frame rate. Frame k of the result is at time k / fps_out
// seconds; it is slerped between the two source frames around k · fps_in / fps_out. The result
// covers the source's span [0, (n − 1) / fps_in] s and never extrapolates past it.
#include "retarget/retarget_solver.h"

namespace gesturegen {

// `fps` > 0. Returns a copy when it equals animation.fps. Hemisphere continuity is kept.
JointAnimation resample_animation(const JointAnimation& animation, double fps);

}  // namespace gesturegen
