#pragma once
// The pairwise design of a study: every unordered pair of conditions is one question, shown as
// one side-by-side video. With the study seed, the pairs are numbered in a shuffled order and
// each pair's left/right placement is drawn, so neither file names nor the page reveal which
// condition is where. The key that undoes this is DIR/key.json (never shown to raters):
//   {"format": "gesturegen-study-key", "version": 1, "seed": S, "conditions": [NAME…],
//    "pairs": [{"id": "pair_01", "video": "pairs/pair_01.mp4", "left": NAME, "right": NAME}…]}
// Raters see "A" on the left and "B" on the right.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/study/study_spec.h"

namespace gesturegen::study {

struct StudyPair {
  std::string id;     // "pair_01" … (two digits, more when there are over 99 pairs)
  std::string video;  // relative to the study folder: "pairs/<id>.mp4"
  std::string left;   // condition shown as "A"
  std::string right;  // condition shown as "B"
};

struct StudyKey {
  std::uint64_t seed = 0;
  std::vector<std::string> conditions;  // in spec order
  std::vector<StudyPair> pairs;         // in id order

  const StudyPair* find(const std::string& id) const;
};

// n(n−1)/2 pairs for n conditions, numbered and placed from the seed. Deterministic: the same
// names and seed give the same key on every platform (own SplitMix64 generator and shuffle).
StudyKey make_study_key(const std::vector<std::string>& conditions, std::uint64_t seed);
StudyKey make_study_key(const StudySpec& spec);

nlohmann::json study_key_to_json(const StudyKey& key);
// Throws InputError(source, field, …) for anything but a key as above whose left/right names
// are among its conditions.
StudyKey parse_study_key(const nlohmann::json& document, const std::string& source);
StudyKey read_study_key(const std::filesystem::path& path);

}  // namespace gesturegen::study
