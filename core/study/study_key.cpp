#include "core/study/study_key.h"

#include <algorithm>
#include <set>

#include "core/common/json_fields.h"
#include "core/common/json_known_keys.h"
#include "core/common/json_file.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"

namespace gesturegen::study {

using nlohmann::json;

namespace {

// SplitMix64 (Steele, Lea, Flood 2014): tiny, and fully specified, unlike std::shuffle.
struct SplitMix64 {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, bound) by rejection, so small bounds carry no modulo bias.
  std::uint64_t below(std::uint64_t bound) {
    const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % bound);
    std::uint64_t value;
    do value = next(); while (value >= limit);
    return value % bound;
  }
};

}  // namespace

const StudyPair* StudyKey::find(const std::string& id) const {
  for (const StudyPair& pair : pairs)
    if (pair.id == id) return &pair;
  return nullptr;
}

StudyKey make_study_key(const std::vector<std::string>& conditions, std::uint64_t seed) {
  StudyKey key;
  key.seed = seed;
  key.conditions = conditions;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < conditions.size(); ++i)
    for (std::size_t j = i + 1; j < conditions.size(); ++j) pairs.emplace_back(i, j);
  SplitMix64 random{seed};
  for (std::size_t i = pairs.size(); i > 1; --i) std::swap(pairs[i - 1], pairs[random.below(i)]);  // Fisher–Yates
  const int digits = std::max<int>(2, static_cast<int>(std::to_string(pairs.size()).size()));
  for (std::size_t n = 0; n < pairs.size(); ++n) {
    StudyPair pair;
    std::string number = std::to_string(n + 1);
    pair.id = "pair_" + std::string(digits - std::min<int>(digits, static_cast<int>(number.size())), '0') + number;
    pair.video = "pairs/" + pair.id + ".mp4";
    const bool swap = random.next() >> 63;
    pair.left = conditions[swap ? pairs[n].second : pairs[n].first];
    pair.right = conditions[swap ? pairs[n].first : pairs[n].second];
    key.pairs.push_back(pair);
  }
  return key;
}

StudyKey make_study_key(const StudySpec& spec) {
  std::vector<std::string> names;
  for (const StudyCondition& condition : spec.conditions) names.push_back(condition.name);
  return make_study_key(names, spec.seed);
}

json study_key_to_json(const StudyKey& key) {
  json pairs = json::array();
  for (const StudyPair& pair : key.pairs)
    pairs.push_back({{"id", pair.id}, {"video", pair.video}, {"left", pair.left}, {"right", pair.right}});
  return {{"format", "gesturegen-study-key"}, {"version", 1}, {"seed", key.seed},
          {"conditions", key.conditions}, {"pairs", pairs}};
}

StudyKey parse_study_key(const json& document, const std::string& source) {
  const JsonFields fields(document, source, "");
  check_format(fields, "gesturegen-study-key", 1);
  // Every key study_key_to_json has written.
  refuse_unknown_keys(document, {"format", "version", "seed", "conditions", "pairs"}, source, "");
  StudyKey key;
  if (document.contains("seed") && document["seed"].is_number_unsigned()) key.seed = document["seed"].get<std::uint64_t>();
  if (!document.contains("conditions") || !document["conditions"].is_array())
    throw InputError(source, "conditions", "must be an array of condition names");
  for (const json& name : document["conditions"]) {
    if (!name.is_string()) throw InputError(source, "conditions", "must hold strings");
    key.conditions.push_back(name.get<std::string>());
  }
  const std::set<std::string> names(key.conditions.begin(), key.conditions.end());
  if (!document.contains("pairs") || !document["pairs"].is_array())
    throw InputError(source, "pairs", "must be an array");
  std::set<std::string> ids;
  for (std::size_t i = 0; i < document["pairs"].size(); ++i) {
    const json& entry = document["pairs"][i];
    const std::string where = "pairs[" + std::to_string(i) + "]";
    refuse_unknown_keys(entry, {"id", "video", "left", "right"}, source, where);
    StudyPair pair;
    for (auto [field, target] : {std::pair{"id", &pair.id}, std::pair{"video", &pair.video},
                                 std::pair{"left", &pair.left}, std::pair{"right", &pair.right}}) {
      if (!entry.is_object() || !entry.contains(field) || !entry[field].is_string())
        throw InputError(source, where + "." + field, "must be a string");
      *target = entry[field].get<std::string>();
    }
    if (!names.count(pair.left)) throw InputError(source, where + ".left", "'" + pair.left + "' is not a condition");
    if (!names.count(pair.right)) throw InputError(source, where + ".right", "'" + pair.right + "' is not a condition");
    if (pair.left == pair.right) throw InputError(source, where, "compares a condition with itself");
    if (!ids.insert(pair.id).second) throw InputError(source, where + ".id", "'" + pair.id + "' appears twice");
    key.pairs.push_back(pair);
  }
  return key;
}

StudyKey read_study_key(const std::filesystem::path& path) {
  return parse_study_key(read_json_file(path), path.string());
}

}  // namespace gesturegen::study
