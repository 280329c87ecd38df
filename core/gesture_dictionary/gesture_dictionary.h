#pragma once
// The gesture dictionary a user owns (docs/dictionary.md): phrases and the motion to play when
// one is spoken. On disk it is `*.dict.json` (assets_schema/gesture_dictionary.schema.json):
//   {"format": "gesturegen-gesture-dictionary", "version": 1,
//    "entries": [{"phrase": "enormous", "dir_vecs": [[[x,y,z] × 9] × frames], "stroke": 12,
//                 "hand": "both", "strength": 1, "offset": 0, "enabled": true,
//                 "threshold": 0.8, "source": {...}}]}
// The motion is ted10 direction vectors in the dataset frame (up −y) at 15 fps, copied in, so the
// file is portable on its own; "source" says where it was copied from (free-form provenance).
// "threshold" may be left out (kDefaultSimilarityThreshold); every other field but "source" is
// written always. A key not listed here is refused, as in every gesturegen format.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/skeleton/pose_sequence.h"

namespace gesturegen {

constexpr int kGestureDictionaryVersion = 1;
constexpr double kDictionaryFps = 15.0;
// Shorter motion is a twitch, not a gesture; the blend into and out of it would swallow it.
constexpr int kMinEntryFrames = 3;
// The cosine, word by word, between the spoken words' MiniLM features and the entry phrase's (each
// word alone) at or above which the entry plays though its words were not said
// (docs/dictionary.md, "Similar phrases": synonyms measured 0.79–0.90, antonyms 0.62, unrelated
// words at most 0.44).
constexpr float kDefaultSimilarityThreshold = 0.7f;

// Which arms an entry drives. Both: the clavicles, upper arms and forearms of both sides; Left or
// Right: that side's three; Either: one side, the motion's own active arm (active_hand) or, where
// that arm is busy with another entry and the other is free, the mirror image on the other arm.
enum class GestureHand { Both, Left, Right, Either };
std::string hand_name(GestureHand hand);  // "both", "left", "right", "either"
// The hand a name names (the file's names, above); InputError(who, "", "is \"x\"; it must be both,
// left, right or either") for any other text.
GestureHand parse_hand_name(const std::string& text, const std::string& who);

struct DictionaryEntry {
  std::string phrase;     // as the user wrote it; matched by phrase_words (phrase_matching.h)
  PoseSequence dir_vecs;  // frames × 27, unit vectors, dataset frame, 15 fps; at least kMinEntryFrames
  int stroke = 0;         // the frame of dir_vecs that lands on the phrase's first word onset
  GestureHand hand = GestureHand::Both;
  float strength = 1.f;   // 0 to 1; 1: the arms follow the entry exactly
  int offset = 0;         // frames at 15 fps the stroke lands after the onset (negative: before)
  bool enabled = true;
  std::optional<float> threshold;  // (0, 1]; nullopt: kDefaultSimilarityThreshold
  nlohmann::json source = nlohmann::json::object();  // where the motion was copied from

  int frame_count() const { return int(dir_vecs.rows()); }
  float similarity_threshold() const { return threshold.value_or(kDefaultSimilarityThreshold); }
};

struct GestureDictionary {
  std::vector<DictionaryEntry> entries;
};

// Throws InputError(source, "<field>", …) naming the first field of `entry` that is not usable:
// a phrase with no word, fewer than kMinEntryFrames frames, a stroke outside the motion, a strength
// outside [0, 1], a threshold outside (0, 1], vectors that are not unit. `field` is the entry's
// place ("entries[3]", or "" for an entry being added), prefixed to the field's name.
void check_entry(const DictionaryEntry& entry, const std::string& source, const std::string& field);

// The reader checks every entry with check_entry; a missing file is an InputError too.
GestureDictionary parse_gesture_dictionary(const nlohmann::json& document, const std::string& source);
GestureDictionary read_gesture_dictionary(const std::filesystem::path& path);
nlohmann::json gesture_dictionary_to_json(const GestureDictionary& dictionary);
// Atomically (temp file, then rename): a failed write leaves the old file as it was.
void write_gesture_dictionary(const std::filesystem::path& path, const GestureDictionary& dictionary);

// The arm that moves more in the motion (the sum of the frame-to-frame turns of its upper arm and
// forearm): Left or Right, Right on a tie. What an Either entry plays on first.
GestureHand active_hand(const PoseSequence& dir_vecs);

}  // namespace gesturegen
