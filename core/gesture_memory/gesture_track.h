#pragma once
// The gesture track (docs/model.md "The gesture memory"): the retrieved entries' motion laid on
// the frames of the speech, each entry's window placed so that its own word's onset falls on the
// onset of the word it was retrieved for, with a per-frame confidence. The generator reads it per
// frame and in-paints: it follows the track where the confidence is high and makes audio-driven
// motion where it is 0.
//
// At frame t, each placed entry i contributes c_i(t) = weight_i · window_taper(t − onset_i +
// kGestureLeadFrames). The track's motion is the c-weighted mean of the entries' frames there
// (a strong gesture outweighs a neighbouring word said at rest), its confidence the largest c_i(t)
// times the strength (0: no track, 1: as trained). Where no entry reaches, both are 0.
#include <vector>

#include "core/gesture_memory/gesture_window.h"

namespace gesturegen {

struct PlacedGesture {
  const float* motion = nullptr;  // kGestureWindowFrames × 27, raw dir-vecs, dataset frame
  float weight = 0;               // gesture_weight of the entry
  int onset = 0;                  // the spoken word's onset, frames at 15 fps from the track's frame 0
};

struct GestureTrack {
  PoseSequence motion;              // frames × 27, MEAN-SUBTRACTED dir-vecs (the model's space); 0 where confidence is 0
  std::vector<float> confidence;    // frames, in [0, strength]
};

// The track over frames [first_frame, first_frame + frames) of the speech.
GestureTrack place_gestures(const std::vector<PlacedGesture>& placed, int first_frame, int frames, float strength);

// What the generator reads per frame: the 27 mean-subtracted coordinates times the confidence,
// then the confidence (so a zero track and a confident track at the mean pose differ).
constexpr int kGestureTrackDims = 28;
void write_generator_track(const GestureTrack& track, float* out /* frames × kGestureTrackDims */);

}  // namespace gesturegen
