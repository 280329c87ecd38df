#pragma once
// The collision rule measured as a user sees it (`gesturegen rig hands`): a clip retargeted with
// and without it on the same rig — how often a hand is inside the torso mesh
// (retarget/hand_torso_contact.h), the wrists' jitter, and how far the arm directions moved, on
// the frames the rule changed and on all others.
#include "retarget/clip_retargeting.h"
#include "retarget/hand_torso_contact.h"

namespace gesturegen {

struct HandClearanceCheck {
  HandTorsoContact before, after;          // frames = 0 when the rig has no mesh to measure on
  double jitter_before = 0, jitter_after = 0;   // wrist_jitter, rig units per frame²
  double largest_change_adjusted_deg = 0;  // arm directions, frames the rule changed
  double largest_change_elsewhere_deg = 0; // arm directions, every other frame (0 by construction)
  Eigen::Index frames = 0, frames_adjusted = 0;
  bool torso_from_mesh = false;
  float shoulder_width = 0;                // rig units, for reading the jitter
};

// `options.keep_hands_out` is ignored: both ways are run.
HandClearanceCheck check_hand_clearance(const FramedPoses& poses, const RigAsset& rig, RetargetOptions options);

}  // namespace gesturegen
