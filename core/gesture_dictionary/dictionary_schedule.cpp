#include "core/gesture_dictionary/dictionary_schedule.h"

#include <algorithm>
#include <set>

namespace gesturegen {

namespace {

bool drives_left(GestureHand arms) { return arms == GestureHand::Both || arms == GestureHand::Left; }
bool drives_right(GestureHand arms) { return arms == GestureHand::Both || arms == GestureHand::Right; }
bool share_an_arm(GestureHand a, GestureHand b) {
  return (drives_left(a) && drives_left(b)) || (drives_right(a) && drives_right(b));
}
GestureHand other_arm(GestureHand arm) { return arm == GestureHand::Left ? GestureHand::Right : GestureHand::Left; }

// Whether `a` plays before `b` when their strokes fall together (stronger, more similar, earlier entry).
bool wins_over(const DictionaryEntry& a_entry, const PlayedEntry& a, const DictionaryEntry& b_entry, const PlayedEntry& b) {
  if (a_entry.strength != b_entry.strength) return a_entry.strength > b_entry.strength;
  if (a.match.similarity != b.match.similarity) return a.match.similarity > b.match.similarity;
  return a.match.entry < b.match.entry;
}

std::string describe(const GestureDictionary& dictionary, size_t entry) {
  return "entry " + std::to_string(entry) + " (\"" + dictionary.entries[entry].phrase + "\")";
}

}  // namespace

DictionarySchedule schedule_entries(const GestureDictionary& dictionary, const std::vector<PhraseMatch>& matches,
                                    const std::vector<SpokenWord>& words, int frames) {
  DictionarySchedule schedule;
  std::vector<PlayedEntry> laid;
  for (const PhraseMatch& match : matches) {
    const DictionaryEntry& entry = dictionary.entries[match.entry];
    PlayedEntry p;
    p.match = match;
    p.stroke_frame = words[match.first_word].onset + entry.offset;
    if (p.stroke_frame < 0 || p.stroke_frame >= frames) {
      schedule.unplayed.push_back({match.entry, "its stroke falls outside the speech (frame " +
                                                    std::to_string(p.stroke_frame) + " of " + std::to_string(frames) +
                                                    ", said as \"" + words[match.first_word].word + "\")"});
      continue;
    }
    const int first = p.stroke_frame - entry.stroke;
    p.start = std::max(0, first);
    p.end = std::min(frames, first + entry.frame_count());
    p.motion_start = p.start - first;
    p.arms = entry.hand;
    laid.push_back(p);
  }
  std::stable_sort(laid.begin(), laid.end(),
                   [](const PlayedEntry& a, const PlayedEntry& b) { return a.stroke_frame < b.stroke_frame; });

  std::vector<PlayedEntry>& kept = schedule.played;
  auto overlapping = [&](const PlayedEntry& p, GestureHand arms) {
    std::vector<size_t> found;
    for (size_t k = 0; k < kept.size(); ++k)
      if (share_an_arm(kept[k].arms, arms) && p.start < kept[k].end && kept[k].start < p.end) found.push_back(k);
    return found;
  };
  for (PlayedEntry p : laid) {
    const DictionaryEntry& entry = dictionary.entries[p.match.entry];
    if (entry.hand == GestureHand::Either) {
      const GestureHand own = active_hand(entry.dir_vecs);
      p.arms = own;
      if (!overlapping(p, own).empty() && overlapping(p, other_arm(own)).empty()) {
        p.arms = other_arm(own);
        p.mirrored = true;
      }
    }
    bool plays = true;
    for (const size_t k : overlapping(p, p.arms)) {
      PlayedEntry& before = kept[k];
      if (p.stroke_frame > before.stroke_frame) {
        // The earlier one plays through its stroke; this one's preparation starts after it.
        const int cut = std::max(p.start, before.stroke_frame + 1);
        before.end = std::min(before.end, cut);
        p.motion_start += cut - p.start;
        p.start = cut;
      } else if (wins_over(entry, p, dictionary.entries[before.match.entry], before)) {
        schedule.unplayed.push_back({before.match.entry, "has no room beside " + describe(dictionary, p.match.entry) +
                                                             ", whose stroke falls on the same frame " +
                                                             std::to_string(p.stroke_frame) + " and which is stronger"});
        before.end = before.start;  // removed below
      } else {
        schedule.unplayed.push_back({p.match.entry, "has no room beside " + describe(dictionary, before.match.entry) +
                                                        ", whose stroke falls on the same frame " +
                                                        std::to_string(p.stroke_frame) + " and which is stronger"});
        plays = false;
        break;
      }
    }
    kept.erase(std::remove_if(kept.begin(), kept.end(), [](const PlayedEntry& k) { return k.end <= k.start; }), kept.end());
    if (plays) kept.push_back(p);
  }

  std::set<size_t> said;
  for (const PhraseMatch& match : matches) said.insert(match.entry);
  for (size_t e = 0; e < dictionary.entries.size(); ++e)
    if (dictionary.entries[e].enabled && !said.count(e)) schedule.unplayed.push_back({e, "is never said"});
  return schedule;
}

}  // namespace gesturegen
