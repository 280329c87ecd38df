#include "retarget/hand_clearance_check.h"

namespace gesturegen {

HandClearanceCheck check_hand_clearance(const FramedPoses& poses, const RigAsset& rig, RetargetOptions options) {
  options.keep_hands_out = false;
  const RetargetedClip free = retarget_onto(poses, rig, options);
  options.keep_hands_out = true;
  const RetargetedClip kept = retarget_onto(poses, rig, options);
  const RetargetSolver solver(rig.rig, kept.bone_map, rig.source);
  HandClearanceCheck check;
  check.frames = kept.animation.frame_count();
  std::vector<bool> adjusted(static_cast<size_t>(check.frames), false);
  for (Eigen::Index f = 0; f < check.frames; ++f)
    for (size_t k = 0; k < kept.animation.joints.size(); ++k)
      if (kept.animation.rotations[f][k].angularDistance(free.animation.rotations[f][k]) > 1e-6f)
        adjusted[static_cast<size_t>(f)] = true;
  std::vector<bool> elsewhere(adjusted.size());
  for (size_t f = 0; f < adjusted.size(); ++f) {
    elsewhere[f] = !adjusted[f];
    check.frames_adjusted += adjusted[f] ? 1 : 0;
  }
  check.largest_change_adjusted_deg = largest_arm_direction_change_deg(solver, free.animation, kept.animation, &adjusted);
  check.largest_change_elsewhere_deg = largest_arm_direction_change_deg(solver, free.animation, kept.animation, &elsewhere);
  check.jitter_before = wrist_jitter(solver, free.animation);
  check.jitter_after = wrist_jitter(solver, kept.animation);
  if (!rig.mesh.empty()) {
    check.before = measure_hand_torso_contact(solver, rig.mesh, free.animation);
    check.after = measure_hand_torso_contact(solver, rig.mesh, kept.animation);
  }
  const HandClearance clearance(solver, rig.mesh.empty() ? nullptr : &rig.mesh);
  check.torso_from_mesh = clearance.torso().from_mesh();
  check.shoulder_width = clearance.torso().shoulder_width();
  return check;
}

}  // namespace gesturegen
