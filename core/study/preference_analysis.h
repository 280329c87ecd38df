#pragma once
// The analysis of a pairwise study (the paper's Fig. 8): for every pair of conditions, how many
// raters preferred each one, and — when every condition has an e_div score — how often raters
// agree with the e_div ordering (the higher e_div judged the more diverse).
// Answers are the questionnaire's export files (questionnaire_page.h); "A"/"B" are mapped back to
// conditions through the key.
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/study/study_key.h"
#include "core/study/study_spec.h"

namespace gesturegen::study {

// One rater's answers: pair id → choice per question ("A", "B", "same"; absent when unanswered).
struct RaterAnswers {
  std::string source;  // the file it came from
  std::string rater;
  std::map<std::string, std::map<std::string, std::string>> choices;  // pair → question → choice
};

// The questions the page asks; "diversity" is the one every answer has.
const std::vector<std::string>& study_questions();

// Throws InputError(source, field, …) for a wrong format, an unknown pair id, a pair answered
// twice, a diversity choice other than "A"/"B" or an optional one other than "A"/"B"/"same"/null.
RaterAnswers parse_rater_answers(const nlohmann::json& document, const std::string& source, const StudyKey& key);
// Every *.json file in the folder, sorted by name; InputError when there is none.
std::vector<RaterAnswers> read_rater_answers(const std::filesystem::path& folder, const StudyKey& key);

struct PairTally {
  std::string pair_id;
  std::string first, second;  // the pair's conditions in spec order (not screen order)
  int first_count = 0, second_count = 0, same_count = 0;
  int answered() const { return first_count + second_count + same_count; }
  double first_percent() const;   // of all answers to this question for the pair; 0 when none
  double second_percent() const;
};

struct PreferenceReport {
  std::vector<std::string> conditions;         // spec order
  std::map<std::string, std::string> labels;   // condition → display label
  std::map<std::string, double> e_div;         // condition → score, when known
  int raters = 0;
  // question → one tally per pair, in the order of the conditions (pairs (0,1), (0,2), …).
  std::map<std::string, std::vector<PairTally>> tallies;
  // The diversity answers' agreement with the e_div ordering, over pairs whose scores differ.
  struct Agreement {
    int agree = 0, total = 0;
    double percent() const { return total ? 100.0 * agree / total : 0.0; }
  };
  std::optional<Agreement> e_div_agreement;
  std::map<std::string, Agreement> e_div_agreement_per_pair;  // pair id → agreement
};

// `spec` supplies labels and e_div scores; without one the condition names are the labels.
PreferenceReport analyse_preferences(const StudyKey& key, const std::vector<RaterAnswers>& answers,
                                     const StudySpec* spec);

nlohmann::json preference_report_to_json(const PreferenceReport& report);
std::string preference_report_markdown(const PreferenceReport& report);

}  // namespace gesturegen::study
