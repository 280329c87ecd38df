// Study specs and study keys; what the readers accept, the writers write and the readers read
// again, and a key's questionnaire page keeps its data inside its script.
#include <optional>

#include "core/common/json_file.h"
#include "core/study/questionnaire_page.h"
#include "core/study/study_key.h"
#include "core/study/study_spec.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace gesturegen;
  std::optional<nlohmann::json> document;
  fuzz::read_or_refuse([&] { document = parse_json_text(fuzz::as_text(data, size), "fuzz.study.json"); });
  if (!document) return 0;
  std::optional<study::StudySpec> spec;
  fuzz::read_or_refuse([&] { spec = study::parse_study_spec(*document, "fuzz.study.json", "/nonexistent/study"); });
  if (spec) {
    study::parse_study_spec(study::study_spec_to_json(*spec), "round trip", "/nonexistent/study");
    study::parse_study_key(study::study_key_to_json(study::make_study_key(*spec)), "made key");
  }
  std::optional<study::StudyKey> key;
  fuzz::read_or_refuse([&] { key = study::parse_study_key(*document, "fuzz.key.json"); });
  if (key) {
    study::parse_study_key(study::study_key_to_json(*key), "round trip");
    // The key's ids and paths go into the questionnaire's script: none may end it early.
    const std::string page = study::questionnaire_html(*key, "Study");
    std::size_t scripts_ended = 0;
    for (std::size_t at = page.find("</script"); at != std::string::npos; at = page.find("</script", at + 1))
      ++scripts_ended;
    if (scripts_ended != 1) __builtin_trap();
  }
  return 0;
}
