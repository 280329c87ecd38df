#pragma once
// What one gesture-memory entry holds (docs/model.md "The gesture memory"): the motion around one
// spoken word of the training data, ted10 direction vectors in the DATASET frame (up −y), raw
// (not mean-subtracted), 15 fps, from kGestureLeadFrames before the word's onset to
// kGestureFollowFrames after it. The window covers what the synthetic corpus's lexicon gesture
// does around its word (preparation from about 0.4 s before the stroke, the stroke from 0.08 s
// before the onset, the hold to 0.2 s after the word; docs/synthetic_corpus.md) and a real
// speaker's stroke, which leads its word by up to a few hundred milliseconds.
//
// An entry's weight says how much gesture its word brings, the product of two measures in [0, 1]:
//   departure    the mean angle of the window's 9 bones to the clip's rest pose (the
//                per-coordinate median of the clip's frames), in degrees, over
//                kFullWeightDepartureDeg, capped at 1: a word said with the arms at rest weighs
//                about nothing;
//   consistency  1 − the mean angle between the entry's window and the windows of the entries
//                its own word retrieves from other clips, over kConsistentWithinDeg, floored at
//                0: a window around a function word ("was", "a") holds whatever its neighbours
//                did, differs from clip to clip and so weighs little, while a word that calls
//                for a gesture looks alike wherever it is said.
// So the track is confident where the words predict the motion and the audio decides elsewhere.
#include <Eigen/Core>

#include "core/skeleton/pose_sequence.h"
#include "core/skeleton/ted10.h"

namespace gesturegen {

constexpr int kGestureLeadFrames = 6;     // 0.4 s before the onset
constexpr int kGestureFollowFrames = 12;  // 0.8 s from the onset on (exclusive)
constexpr int kGestureWindowFrames = kGestureLeadFrames + kGestureFollowFrames;
constexpr int kGestureTaperFrames = 3;    // confidence ramps over this many frames at each end
constexpr double kFullWeightDepartureDeg = 20.0;
constexpr double kConsistentWithinDeg = 30.0;

using PoseFrame = Eigen::Matrix<float, 1, ted10::kPoseDims>;

// The taper of a placed window at `offset` frames from its first frame: (offset + 1) /
// (kGestureTaperFrames + 1) over the first kGestureTaperFrames frames, the mirror over the last,
// 1 between, 0 outside [0, kGestureWindowFrames).
float window_taper(int offset);

// The per-coordinate median of a clip's frames: its rest pose (raw dir-vecs).
PoseFrame clip_rest_pose(const PoseSequence& clip);

// The mean angle in degrees of the window's bones to the rest pose's (window: kGestureWindowFrames
// rows of 27 floats, raw dir-vecs), and the weight it gives.
double window_departure_deg(const float* window, const PoseFrame& rest);
// The mean angle in degrees between two windows' bones, frame by frame.
double window_distance_deg(const float* a, const float* b);
// departure_deg: window_departure_deg; distance_deg: the mean window_distance_deg to the entries
// the word retrieves (0 when it retrieves none).
float gesture_weight(double departure_deg, double distance_deg);

}  // namespace gesturegen
