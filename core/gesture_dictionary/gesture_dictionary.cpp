#include "core/gesture_dictionary/gesture_dictionary.h"

#include <cmath>

#include <fmt/core.h>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_file.h"
#include "core/data/clip.h"
#include "core/gesture_dictionary/phrase_matching.h"

namespace gesturegen {

using nlohmann::json;

namespace {

const EnumNames<GestureHand>& hand_names() {
  static const EnumNames<GestureHand> names{{{GestureHand::Both, "both"},
                                             {GestureHand::Left, "left"},
                                             {GestureHand::Right, "right"},
                                             {GestureHand::Either, "either"}}};
  return names;
}

std::string field_of(const std::string& entry, const std::string& key) {
  return entry.empty() ? key : entry + "." + key;
}

// The turn in degrees between one bone's direction in two frames.
double turn_deg(const PoseSequence& poses, Eigen::Index a, Eigen::Index b, int bone) {
  const double cosine = std::clamp<double>(bone_vector(poses, a, bone).dot(bone_vector(poses, b, bone)), -1.0, 1.0);
  return std::acos(cosine) * 180.0 / M_PI;
}

DictionaryEntry parse_entry(const json& object, const std::string& source, const std::string& field) {
  const JsonFields fields(object, source, field);
  DictionaryEntry entry;
  entry.phrase = fields.required_text("phrase");
  fields.require("dir_vecs");
  entry.dir_vecs = parse_dir_vecs(fields.array("dir_vecs"), source, fields.field("dir_vecs"));
  entry.stroke = int(fields.required_integer("stroke", 0, entry.frame_count() - 1));
  entry.hand = fields.choice("hand", GestureHand::Both, hand_names());
  entry.strength = float(fields.number("strength", 1.0, 0.0, 1.0));
  entry.offset = int(fields.integer("offset", 0, -1000000, 1000000));
  entry.enabled = fields.boolean("enabled", true);
  if (fields.has("threshold")) entry.threshold = float(fields.number("threshold", 0.0, 0.0, 1.0));
  if (fields.has("source")) entry.source = fields.object("source");
  fields.refuse_unknown_keys();
  check_entry(entry, source, field);
  return entry;
}

}  // namespace

std::string hand_name(GestureHand hand) { return hand_names().name(hand); }

GestureHand parse_hand_name(const std::string& text, const std::string& who) {
  for (const auto& [hand, name] : hand_names().entries)
    if (text == name) return hand;
  throw InputError(who, "", "is \"" + text + "\"; it must be " + hand_names().list());
}

void check_entry(const DictionaryEntry& entry, const std::string& source, const std::string& field) {
  if (phrase_words(entry.phrase).empty())
    throw InputError(source, field_of(field, "phrase"),
                     "\"" + entry.phrase + "\" has no word (case and punctuation are ignored)");
  if (entry.frame_count() < kMinEntryFrames)
    throw InputError(source, field_of(field, "dir_vecs"),
                     "has " + std::to_string(entry.frame_count()) + " frames; an entry needs at least " +
                         std::to_string(kMinEntryFrames) + " (at 15 fps)");
  if (entry.stroke < 0 || entry.stroke >= entry.frame_count())
    throw InputError(source, field_of(field, "stroke"),
                     "is frame " + std::to_string(entry.stroke) + " of the entry's motion, which has frames 0 to " +
                         std::to_string(entry.frame_count() - 1));
  if (!(entry.strength >= 0.f && entry.strength <= 1.f))
    throw InputError(source, field_of(field, "strength"), fmt::format("is {:g}; it must be from 0 to 1", entry.strength));
  if (entry.threshold && !(*entry.threshold > 0.f && *entry.threshold <= 1.f))
    throw InputError(source, field_of(field, "threshold"),
                     fmt::format("is {:g}; a cosine similarity threshold must be in (0, 1]", *entry.threshold));
  PoseSequence copy = entry.dir_vecs;
  validate_dir_vecs(copy, source, field_of(field, "dir_vecs"));
}

GestureDictionary parse_gesture_dictionary(const json& document, const std::string& source) {
  const JsonFields fields(document, source, "");
  check_format(fields, "gesturegen-gesture-dictionary", kGestureDictionaryVersion);
  fields.require("entries");
  const json& entries = fields.array("entries");
  if (!entries.is_array()) throw InputError(source, "entries", "must be a list of entries");
  fields.refuse_unknown_keys();
  GestureDictionary dictionary;
  for (size_t i = 0; i < entries.size(); ++i)
    dictionary.entries.push_back(parse_entry(entries[i], source, "entries[" + std::to_string(i) + "]"));
  return dictionary;
}

GestureDictionary read_gesture_dictionary(const std::filesystem::path& path) {
  return parse_gesture_dictionary(read_json_file(path), path.string());
}

json gesture_dictionary_to_json(const GestureDictionary& dictionary) {
  json entries = json::array();
  for (const DictionaryEntry& entry : dictionary.entries) {
    json object = {{"phrase", entry.phrase},
                   {"dir_vecs", dir_vecs_to_json(entry.dir_vecs)},
                   {"stroke", entry.stroke},
                   {"hand", hand_name(entry.hand)},
                   {"strength", entry.strength},
                   {"offset", entry.offset},
                   {"enabled", entry.enabled}};
    if (entry.threshold) object["threshold"] = *entry.threshold;
    if (!entry.source.empty()) object["source"] = entry.source;
    entries.push_back(std::move(object));
  }
  return {{"format", "gesturegen-gesture-dictionary"}, {"version", kGestureDictionaryVersion}, {"entries", std::move(entries)}};
}

void write_gesture_dictionary(const std::filesystem::path& path, const GestureDictionary& dictionary) {
  write_text_atomically(path, gesture_dictionary_to_json(dictionary).dump() + "\n");
}

GestureHand active_hand(const PoseSequence& dir_vecs) {
  double left = 0, right = 0;
  for (Eigen::Index f = 1; f < dir_vecs.rows(); ++f) {
    left += turn_deg(dir_vecs, f - 1, f, ted10::kLeftUpperArm) + turn_deg(dir_vecs, f - 1, f, ted10::kLeftForearm);
    right += turn_deg(dir_vecs, f - 1, f, ted10::kRightUpperArm) + turn_deg(dir_vecs, f - 1, f, ted10::kRightForearm);
  }
  return left > right ? GestureHand::Left : GestureHand::Right;
}

}  // namespace gesturegen
