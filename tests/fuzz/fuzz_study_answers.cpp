// A rater's answer file as the questionnaire exports it, read against a fixed three-condition
// study, then analysed (tallies, agreement, the Markdown report).
#include <optional>

#include "core/common/json_file.h"
#include "core/study/preference_analysis.h"
#include "core/study/study_key.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace gesturegen;
  static const study::StudyKey key = study::make_study_key({"proposed", "trimodal", "seq2seq"}, 7);
  std::optional<study::RaterAnswers> answers;
  fuzz::read_or_refuse([&] {
    answers = study::parse_rater_answers(parse_json_text(fuzz::as_text(data, size), "fuzz.answers.json"),
                                         "fuzz.answers.json", key);
  });
  if (answers) {
    const study::PreferenceReport report = study::analyse_preferences(key, {*answers}, nullptr);
    study::preference_report_markdown(report);
    study::preference_report_to_json(report);
  }
  return 0;
}
