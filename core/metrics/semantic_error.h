#pragma once
// Does a gesture mean what is said? The semantic error compares the arms of a generated clip
// with the ground truth's while the truth HOLDS a lexicon gesture (docs/results.md,
// docs/synthetic_corpus.md), for clips whose provenance lists their gesture phrases (the
// synthetic corpus writes them; any annotated clip may):
//   provenance.gestures = [{"gesture": class, "arms": "left"|"right"|"both",
//                           "stroke_end": s, "hold_end": s, ...}]   (times in seconds)
// Beats ("gesture": "beat") are rhythm, not meaning, and are not scored.
//
// One hold window covers the frames f (15 fps: f / fps seconds) with stroke_end ≤ f / fps ≤
// hold_end. Its error is the mean over its frames of the mean angle, in degrees, between the
// four generated arm bones (both upper arms and forearms, ted10 bones 4, 5, 7, 8) and the
// truth's. A one-handed gesture may be made with either hand: its window is scored against the
// truth and against the truth mirrored left↔right (x → −x in the dataset frame, the two arms
// swapped), and the smaller error counts. The same error of one still pose held through every
// window (the mean pose) is the baseline, so
//   ratio = error / still-pose error      (1 = no better than not gesturing; 0 = exact)
// Per class and overall, every window weighs the same.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/skeleton/pose_sequence.h"

namespace gesturegen {

using PoseFrame = Eigen::Matrix<float, 1, ted10::kPoseDims>;  // one frame of 9 unit bone vectors

struct HoldWindow {
  std::string gesture;   // the class ("deixis", "self", …)
  bool one_handed = false;
  int first_frame = 0;   // inclusive
  int last_frame = 0;    // inclusive
};

// The lexicon gestures' hold windows of a clip, clipped to [0, frames). A clip without a
// "gestures" list gives none. Throws InputError (naming `source`) for a malformed entry.
std::vector<HoldWindow> hold_windows(const nlohmann::json& provenance, int frames, double fps,
                                     const std::string& source);

// Mean angle in degrees between the four arm bones of two frames (unit dir-vecs, dataset frame).
double arm_angle_deg(const PoseFrame& a, const PoseFrame& b);

// The frame mirrored left↔right about the body's midplane (dataset frame: x → −x, left and
// right bones swapped).
PoseFrame mirrored(const PoseFrame& frame);

struct SemanticClassError {
  int windows = 0;
  int frames = 0;
  double error_deg = 0;       // mean over windows
  double still_error_deg = 0; // the still pose's, same windows
  double ratio() const { return still_error_deg > 0 ? error_deg / still_error_deg : 0.0; }
};

struct SemanticErrorReport {
  SemanticClassError overall;
  std::map<std::string, SemanticClassError> classes;
};

class SemanticErrorAccumulator {
 public:
  explicit SemanticErrorAccumulator(const PoseFrame& still_pose);

  // Scores the windows of one clip. `generated` and `truth` hold the clip's frames
  // [offset, offset + rows); only the frames of a window inside [offset + first_scored,
  // offset + rows) count (a segment's seed frames are the truth and are not scored), and a
  // window with no such frame is skipped.
  void add(const PoseSequence& generated, const PoseSequence& truth, const std::vector<HoldWindow>& windows,
           int offset = 0, int first_scored = 0);

  bool empty() const { return report_.overall.windows == 0; }
  SemanticErrorReport report() const;

 private:
  PoseFrame still_;
  SemanticErrorReport report_;  // sums until report() divides
};

// {"error_deg", "mean_pose_error_deg", "ratio", "windows", "frames",
//  "classes": {class: {same fields}}}
nlohmann::json to_json(const SemanticErrorReport& report);

// The mean pose of a set of frames: the per-bone mean direction, renormalised.
PoseFrame mean_pose_of(const std::vector<const PoseSequence*>& sequences);

}  // namespace gesturegen
