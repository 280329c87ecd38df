#include "core/study/preference_analysis.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "core/common/json_file.h"
#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_known_keys.h"

namespace gesturegen::study {

namespace fs = std::filesystem;
using nlohmann::json;

const std::vector<std::string>& study_questions() {
  static const std::vector<std::string> questions = {"diversity", "human_likeness", "smoothness"};
  return questions;
}

double PairTally::first_percent() const { return answered() ? 100.0 * first_count / answered() : 0.0; }
double PairTally::second_percent() const { return answered() ? 100.0 * second_count / answered() : 0.0; }

RaterAnswers parse_rater_answers(const json& document, const std::string& source, const StudyKey& key) {
  check_format(JsonFields(document, source, ""), "gesturegen-study-answers", 1);
  // Every key the questionnaire page has exported (questionnaire_page.h); "submitted" and "order"
  // are kept for the record and not read.
  refuse_unknown_keys(document, {"format", "version", "rater", "submitted", "order", "answers"}, source, "");
  RaterAnswers answers;
  answers.source = source;
  if (document.contains("rater") && document["rater"].is_string()) answers.rater = document["rater"];
  if (!document.contains("answers") || !document["answers"].is_array())
    throw InputError(source, "answers", "must be an array");
  for (std::size_t i = 0; i < document["answers"].size(); ++i) {
    const json& entry = document["answers"][i];
    const std::string where = "answers[" + std::to_string(i) + "]";
    if (!entry.is_object() || !entry.contains("pair") || !entry["pair"].is_string())
      throw InputError(source, where + ".pair", "must name a pair");
    refuse_unknown_keys(entry, {"pair", "diversity", "human_likeness", "smoothness"}, source, where);
    const std::string id = entry["pair"];
    if (!key.find(id)) throw InputError(source, where + ".pair", "'" + id + "' is not a pair of this study");
    if (answers.choices.count(id)) throw InputError(source, where + ".pair", "'" + id + "' is answered twice");
    auto& choices = answers.choices[id];
    for (const std::string& question : study_questions()) {
      const bool required = question == "diversity";
      if (!entry.contains(question) || entry[question].is_null()) {
        if (required) throw InputError(source, where + "." + question, "is missing");
        continue;
      }
      const json& value = entry[question];
      const std::string choice = value.is_string() ? value.get<std::string>() : "";
      const bool valid = choice == "A" || choice == "B" || (!required && choice == "same");
      if (!valid)
        throw InputError(source, where + "." + question,
                         required ? "must be \"A\" or \"B\"" : "must be \"A\", \"B\", \"same\" or null");
      choices[question] = choice;
    }
  }
  return answers;
}

std::vector<RaterAnswers> read_rater_answers(const fs::path& folder, const StudyKey& key) {
  if (!fs::is_directory(folder)) throw InputError(folder.string(), "", "is not a folder of answer files");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder))
    if (entry.is_regular_file() && entry.path().extension() == ".json") files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw InputError(folder.string(), "", "holds no answer files (*.json)");
  std::vector<RaterAnswers> all;
  for (const fs::path& file : files) {
    all.push_back(parse_rater_answers(read_json_file(file), file.string(), key));
  }
  return all;
}

PreferenceReport analyse_preferences(const StudyKey& key, const std::vector<RaterAnswers>& answers,
                                     const StudySpec* spec) {
  PreferenceReport report;
  report.conditions = key.conditions;
  report.raters = static_cast<int>(answers.size());
  for (const std::string& name : key.conditions) report.labels[name] = name;
  if (spec)
    for (const StudyCondition& condition : spec->conditions) {
      report.labels[condition.name] = condition.label;
      if (condition.e_div) report.e_div[condition.name] = *condition.e_div;
    }
  const bool scored = std::all_of(key.conditions.begin(), key.conditions.end(),
                                  [&](const std::string& name) { return report.e_div.count(name) > 0; });

  // Pairs in the order of the conditions, so reports read the same whatever the shuffled ids.
  auto position = [&](const std::string& name) {
    return std::find(key.conditions.begin(), key.conditions.end(), name) - key.conditions.begin();
  };
  std::vector<const StudyPair*> pairs;
  for (const StudyPair& pair : key.pairs) pairs.push_back(&pair);
  std::sort(pairs.begin(), pairs.end(), [&](const StudyPair* a, const StudyPair* b) {
    // By value: std::minmax of temporaries would return dangling references.
    const auto order = [&](const StudyPair* p) {
      const long l = static_cast<long>(position(p->left)), r = static_cast<long>(position(p->right));
      return std::pair<long, long>(std::min(l, r), std::max(l, r));
    };
    return order(a) < order(b);
  });

  PreferenceReport::Agreement overall;
  for (const std::string& question : study_questions()) {
    std::vector<PairTally> tallies;
    for (const StudyPair* pair : pairs) {
      PairTally tally;
      tally.pair_id = pair->id;
      const bool left_first = position(pair->left) < position(pair->right);
      tally.first = left_first ? pair->left : pair->right;
      tally.second = left_first ? pair->right : pair->left;
      for (const RaterAnswers& rater : answers) {
        const auto found = rater.choices.find(pair->id);
        if (found == rater.choices.end()) continue;
        const auto choice = found->second.find(question);
        if (choice == found->second.end()) continue;
        if (choice->second == "same") { ++tally.same_count; continue; }
        const std::string& chosen = choice->second == "A" ? pair->left : pair->right;
        (chosen == tally.first ? tally.first_count : tally.second_count) += 1;
      }
      if (question == "diversity" && scored && report.e_div[tally.first] != report.e_div[tally.second]) {
        const bool first_higher = report.e_div[tally.first] > report.e_div[tally.second];
        PreferenceReport::Agreement agreement;
        agreement.agree = first_higher ? tally.first_count : tally.second_count;
        agreement.total = tally.first_count + tally.second_count;
        report.e_div_agreement_per_pair[pair->id] = agreement;
        overall.agree += agreement.agree;
        overall.total += agreement.total;
      }
      tallies.push_back(tally);
    }
    const bool any = std::any_of(tallies.begin(), tallies.end(), [](const PairTally& t) { return t.answered() > 0; });
    if (question == "diversity" || any) report.tallies[question] = tallies;
  }
  if (scored) report.e_div_agreement = overall;
  return report;
}

namespace {

double round2(double value) { return std::round(value * 100.0) / 100.0; }

std::string percent_text(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f %%", value);
  return buffer;
}

}  // namespace

json preference_report_to_json(const PreferenceReport& report) {
  json document = {{"format", "gesturegen-study-report"}, {"version", 1}, {"raters", report.raters},
                   {"conditions", json::array()}, {"questions", json::object()}};
  for (const std::string& name : report.conditions) {
    json condition = {{"name", name}, {"label", report.labels.at(name)}};
    if (report.e_div.count(name)) condition["e_div"] = report.e_div.at(name);
    document["conditions"].push_back(condition);
  }
  for (const auto& [question, tallies] : report.tallies) {
    json rows = json::array();
    for (const PairTally& t : tallies) {
      json row = {{"pair", t.pair_id}, {"first", t.first}, {"second", t.second},
                  {"first_count", t.first_count}, {"second_count", t.second_count},
                  {"same_count", t.same_count}, {"answered", t.answered()},
                  {"first_percent", round2(t.first_percent())}, {"second_percent", round2(t.second_percent())}};
      if (question == "diversity" && report.e_div_agreement_per_pair.count(t.pair_id)) {
        const auto& a = report.e_div_agreement_per_pair.at(t.pair_id);
        row["e_div_agreement"] = {{"agree", a.agree}, {"total", a.total}, {"percent", round2(a.percent())}};
      }
      rows.push_back(row);
    }
    document["questions"][question] = rows;
  }
  if (report.e_div_agreement) {
    const auto& a = *report.e_div_agreement;
    document["e_div_agreement"] = {{"agree", a.agree}, {"total", a.total}, {"percent", round2(a.percent())}};
  } else {
    document["e_div_agreement"] = nullptr;
  }
  return document;
}

std::string preference_report_markdown(const PreferenceReport& report) {
  static const std::map<std::string, std::string> titles = {
      {"diversity", "Which shows more diverse gestures?"},
      {"human_likeness", "Which looks more human-like?"},
      {"smoothness", "Which moves more smoothly?"}};
  std::string md = "# User study: pairwise preferences\n\n";
  md += std::to_string(report.raters) + " rater" + (report.raters == 1 ? "" : "s") + ", " +
        std::to_string(report.conditions.size()) + " conditions.\n";
  for (const std::string& question : study_questions()) {
    const auto found = report.tallies.find(question);
    if (found == report.tallies.end()) continue;
    md += "\n## " + titles.at(question) + "\n\n";
    md += "| Condition 1 | Condition 2 | prefer 1 | prefer 2 | no preference | answers |";
    md += question == "diversity" && report.e_div_agreement ? " agree with e_div |\n" : "\n";
    md += "|---|---|---:|---:|---:|---:|";
    md += question == "diversity" && report.e_div_agreement ? "---:|\n" : "\n";
    for (const PairTally& t : found->second) {
      md += "| " + report.labels.at(t.first) + " | " + report.labels.at(t.second) + " | " +
            percent_text(t.first_percent()) + " (" + std::to_string(t.first_count) + ") | " +
            percent_text(t.second_percent()) + " (" + std::to_string(t.second_count) + ") | " +
            std::to_string(t.same_count) + " | " + std::to_string(t.answered()) + " |";
      if (question == "diversity" && report.e_div_agreement) {
        const auto agreement = report.e_div_agreement_per_pair.find(t.pair_id);
        md += agreement == report.e_div_agreement_per_pair.end()
                  ? " equal e_div |"
                  : " " + percent_text(agreement->second.percent()) + " (" + std::to_string(agreement->second.agree) +
                        "/" + std::to_string(agreement->second.total) + ") |";
      }
      md += "\n";
    }
  }
  if (report.e_div_agreement) {
    const auto& a = *report.e_div_agreement;
    md += "\nRaters agree with the e_div ordering (the higher e_div judged more diverse) in " +
          percent_text(a.percent()) + " of " + std::to_string(a.total) + " judgements (" + std::to_string(a.agree) +
          ").\n";
  } else {
    md += "\nNot every condition has an e_div score in the study spec: no agreement with e_div is reported.\n";
  }
  return md;
}

}  // namespace gesturegen::study
