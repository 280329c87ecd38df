#pragma once
// A gesture dictionary at generation, from the speech's words to the motion and the report
// (docs/dictionary.md): the spoken words as the gesture memory cuts them (spoken_words.h), the
// phrases matched (phrase_matching.h), the entries scheduled (dictionary_schedule.h) and played
// on the generated motion (dictionary_compositing.h).
#include <vector>

#include <nlohmann/json.hpp>

#include "core/gesture_dictionary/dictionary_schedule.h"
#include "core/text/timed_word.h"

namespace gesturegen {

struct DictionaryPlan {
  std::vector<SpokenWord> words;  // the speech's, frames at 15 fps
  DictionarySchedule schedule;
  bool similar_phrases = false;   // whether similar phrases were looked for
};

// `frames`: the generated clip's length at 15 fps. `featuriser`: MiniLM's for similar phrases
// (match_phrases); null: said phrases only.
DictionaryPlan plan_dictionary(const GestureDictionary& dictionary, const Transcript& words, int frames,
                               const TextFeaturiser* featuriser);

// What a clip's provenance says the dictionary did:
//   {"entries": n, "similar_phrases": bool,
//    "played": [{"entry", "phrase", "said" (the spoken words), "match": "said"|"similar",
//                "similarity", "stroke_frame", "frames": [start, end], "arms", "mirrored"}],
//    "not_played": [{"entry", "phrase", "reason"}]}
nlohmann::json dictionary_report_json(const GestureDictionary& dictionary, const DictionaryPlan& plan);

// One line per played and unplayed entry, for a log: "entry 0 \"enormous\": plays at frame 45 …".
std::vector<std::string> dictionary_report_lines(const nlohmann::json& report);

}  // namespace gesturegen
