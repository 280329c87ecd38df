#pragma once
// Playing the scheduled entries on generated motion (docs/dictionary.md, "How the motion follows
// an entry"). Each played entry drives its arms' bones (clavicle, upper arm, forearm of each side
// it drives; spine, neck and head stay the generator's): over the frames it covers with weight
// = its strength, and over kDictionaryBlendFrames frames on each side with a smooth ramp down to
// 0, holding its first (last) frame there, so the arms move from the generated motion into the
// entry and back out of it. Where entries meet, their targets are mixed by weight. A bone's
// output is the normalised blend (1 − w)·generated + w·target, w the largest weight on it, so at
// strength 1 the arms are exactly the entry's and more than kDictionaryBlendFrames frames away
// from every entry the motion is exactly the generator's.
#include "core/gesture_dictionary/dictionary_schedule.h"
#include "core/skeleton/pose_sequence.h"

namespace gesturegen {

constexpr int kDictionaryBlendFrames = 5;  // 1/3 s at 15 fps into and out of an entry

// The ramp's weight `distance` frames outside an entry (1 … kDictionaryBlendFrames; 0 beyond).
float blend_in_weight(int distance);

// The bones an entry on `arms` (Both, Left or Right) drives.
std::vector<int> driven_bones(GestureHand arms);

// The entry's frame as it plays: the mirror image (x → −x, left and right bones swapped) when
// the schedule mirrored it.
PoseSequence played_motion(const DictionaryEntry& entry, bool mirrored);

// `generated`: frames × 27 unit dir-vecs in the dataset frame at 15 fps, changed in place.
void play_entries(PoseSequence& generated, const GestureDictionary& dictionary, const DictionarySchedule& schedule);

}  // namespace gesturegen
