#include "core/gesture_dictionary/dictionary_playback.h"

#include <fmt/core.h>

#include "core/text/frame_alignment.h"

namespace gesturegen {

DictionaryPlan plan_dictionary(const GestureDictionary& dictionary, const Transcript& words, int frames,
                               const TextFeaturiser* featuriser) {
  DictionaryPlan plan;
  plan.words = spoken_words(words_per_frame(words, frames));
  plan.similar_phrases = featuriser && looks_for_similar_phrases(dictionary);
  const std::vector<PhraseMatch> matches = match_phrases(dictionary, plan.words, featuriser);
  plan.schedule = schedule_entries(dictionary, matches, plan.words, frames);
  return plan;
}

nlohmann::json dictionary_report_json(const GestureDictionary& dictionary, const DictionaryPlan& plan) {
  nlohmann::json played = nlohmann::json::array(), not_played = nlohmann::json::array();
  for (const PlayedEntry& p : plan.schedule.played) {
    std::string said;
    for (size_t w = p.match.first_word; w < p.match.first_word + p.match.word_count; ++w)
      said += (said.empty() ? "" : " ") + plan.words[w].word;
    played.push_back({{"entry", p.match.entry},
                      {"phrase", dictionary.entries[p.match.entry].phrase},
                      {"said", said},
                      {"match", p.match.said ? "said" : "similar"},
                      {"similarity", p.match.similarity},
                      {"stroke_frame", p.stroke_frame},
                      {"frames", {p.start, p.end}},
                      {"arms", hand_name(p.arms)},
                      {"mirrored", p.mirrored}});
  }
  for (const UnplayedEntry& u : plan.schedule.unplayed)
    not_played.push_back({{"entry", u.entry}, {"phrase", dictionary.entries[u.entry].phrase}, {"reason", u.reason}});
  return {{"entries", dictionary.entries.size()},
          {"similar_phrases", plan.similar_phrases},
          {"played", std::move(played)},
          {"not_played", std::move(not_played)}};
}

std::vector<std::string> dictionary_report_lines(const nlohmann::json& report) {
  std::vector<std::string> lines;
  for (const auto& p : report.at("played")) {
    const auto frames = p.at("frames");
    lines.push_back(fmt::format("entry {} \"{}\": plays on {} arm{} at frame {} (frames {}:{}), {} \"{}\" (similarity {:.2f})",
                                p.at("entry").get<size_t>(), p.at("phrase").get<std::string>(),
                                p.at("arms").get<std::string>(), p.at("arms") == "both" ? "s" : "",
                                p.at("stroke_frame").get<int>(), frames[0].get<int>(), frames[1].get<int>(),
                                p.at("match") == "said" ? "said as" : "similar to", p.at("said").get<std::string>(),
                                p.at("similarity").get<double>()) +
                    (p.at("mirrored").get<bool>() ? ", mirrored" : ""));
  }
  for (const auto& u : report.at("not_played"))
    lines.push_back(fmt::format("entry {} \"{}\": {}", u.at("entry").get<size_t>(), u.at("phrase").get<std::string>(),
                                u.at("reason").get<std::string>()));
  if (!report.at("similar_phrases").get<bool>())
    lines.push_back("similar phrases were not looked for (no MiniLM weights, or every threshold is 1): "
                    "only the entries' own words play");
  return lines;
}

}  // namespace gesturegen
