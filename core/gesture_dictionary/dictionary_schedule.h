#pragma once
// Which matched entries play, where, and on which arms (docs/dictionary.md, "When an entry
// plays"). A match's entry is laid so that its stroke frame lands on the onset of the phrase's
// first word, shifted by the entry's offset: it covers frames [onset + offset − stroke, … + its
// length), cut to the speech. Then, in the order of the strokes, on each arm:
//   - an entry that overlaps the one before it on a shared arm, with its stroke later, waits: the
//     earlier one plays through its stroke frame, the later one's preparation starts on the next
//     frame (the earlier one's retraction and the later one's first frames are dropped);
//   - when the two strokes fall on the same frame there is no room: the stronger entry plays
//     (then the more similar match, then the earlier entry) and the other is reported;
//   - an Either entry takes its motion's active arm (active_hand), or the mirror image on the
//     other arm when its own is busy at that time and the other is free.
// A match whose stroke falls outside the speech, and an enabled entry whose phrase is never
// spoken, are reported too; none of this is an error.
#include <string>
#include <vector>

#include "core/gesture_dictionary/gesture_dictionary.h"
#include "core/gesture_dictionary/phrase_matching.h"

namespace gesturegen {

struct PlayedEntry {
  PhraseMatch match;
  int stroke_frame = 0;  // the speech frame the entry's stroke lands on
  int start = 0, end = 0;  // speech frames it covers, end exclusive (after any cut)
  int motion_start = 0;  // the entry frame played at `start`
  GestureHand arms = GestureHand::Both;  // Both, Left or Right: what it drives
  bool mirrored = false;                 // an Either entry on the other arm
};

struct UnplayedEntry {
  size_t entry = 0;
  std::string reason;  // "is never said", "its stroke falls after the speech (frame 212 of 180)", …
};

struct DictionarySchedule {
  std::vector<PlayedEntry> played;      // in stroke order
  std::vector<UnplayedEntry> unplayed;  // enabled entries, or matches of them, that do not play
};

// `words`: the spoken words the matches index (their onsets, frames at 15 fps); `frames`: the
// speech's length in frames.
DictionarySchedule schedule_entries(const GestureDictionary& dictionary, const std::vector<PhraseMatch>& matches,
                                    const std::vector<SpokenWord>& words, int frames);

}  // namespace gesturegen
