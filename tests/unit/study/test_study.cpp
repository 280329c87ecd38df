// Study spec, key, questionnaire and preference analysis: the reader rejects bad specs naming the
// field, the key has every pair once with seeded left/right placement, the page holds no key,
// and fabricated answers give the percentages counted by hand.
#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/study/preference_analysis.h"
#include "core/study/preference_chart.h"
#include "core/study/questionnaire_page.h"
#include "core/study/study_key.h"
#include "core/study/study_spec.h"
#include "test_support/input_error_of.h"

namespace gesturegen::study {
namespace {

using nlohmann::json;
using test::input_error_of;

json minimal_spec() {
  return {{"format", "gesturegen-study"}, {"version", 1}, {"audio", "speech.wav"},
          {"conditions", {{{"name", "a"}, {"clip", "a.clip.json"}}, {{"name", "b"}, {"clip", "/abs/b.clip.json"}}}}};
}

void expect_field_error(const json& document, const std::string& field) {
  try {
    parse_study_spec(document, "s.study.json", "/base");
    ADD_FAILURE() << "accepted a spec with a bad " << field;
  } catch (const InputError& error) {
    EXPECT_EQ(error.source(), "s.study.json");
    EXPECT_EQ(error.field(), field) << error.what();
  }
}

TEST(StudySpec, ReadsDefaultsAndResolvesPathsAgainstTheSpecFolder) {
  const StudySpec spec = parse_study_spec(minimal_spec(), "s.study.json", "/base");
  EXPECT_EQ(spec.audio, "/base/speech.wav");
  EXPECT_EQ(spec.conditions[0].clip, "/base/a.clip.json");
  EXPECT_EQ(spec.conditions[1].clip, "/abs/b.clip.json");
  EXPECT_EQ(spec.conditions[0].label, "a");
  EXPECT_EQ(spec.character, "default");
  EXPECT_EQ(spec.bone_map, "auto");
  EXPECT_EQ(spec.engine, "BLENDER_WORKBENCH");
  EXPECT_EQ(spec.width, 640);
  EXPECT_FALSE(spec.fps);
  EXPECT_FALSE(spec.has_e_div());
  // And study.json is the same spec with absolute paths.
  const StudySpec again = parse_study_spec(study_spec_to_json(spec), "study.json", "/elsewhere");
  EXPECT_EQ(again.audio, spec.audio);
  EXPECT_EQ(again.conditions[1].clip, spec.conditions[1].clip);
}

TEST(StudySpec, ABoneMapFileIsResolvedAgainstTheSpecFolderAPresetIsKept) {
  json d = minimal_spec();
  d["bonemap"] = "rigs/hero.bonemap.json";
  const StudySpec file = parse_study_spec(d, "s.study.json", "/base");
  EXPECT_EQ(file.bone_map, "/base/rigs/hero.bonemap.json");
  EXPECT_EQ(parse_study_spec(study_spec_to_json(file), "study.json", "/elsewhere").bone_map, file.bone_map);
  d["bonemap"] = "mixamo";
  EXPECT_EQ(parse_study_spec(d, "s.study.json", "/base").bone_map, "mixamo");
}

TEST(StudySpec, RejectsBadFieldsByName) {
  json d = minimal_spec();
  d["format"] = "gesturegen-clip";
  expect_field_error(d, "format");
  d = minimal_spec(); d["version"] = 2; expect_field_error(d, "version");
  d = minimal_spec(); d.erase("audio"); expect_field_error(d, "audio");
  d = minimal_spec(); d["conditions"].erase(1); expect_field_error(d, "conditions");
  d = minimal_spec(); d["conditions"][1]["name"] = "a"; expect_field_error(d, "conditions[1].name");
  d = minimal_spec(); d["conditions"][0]["name"] = "../x"; expect_field_error(d, "conditions[0].name");
  d = minimal_spec(); d["conditions"][1].erase("clip"); expect_field_error(d, "conditions[1].clip");
  d = minimal_spec(); d["conditions"][0]["e_div"] = -1; expect_field_error(d, "conditions[0].e_div");
  d = minimal_spec(); d["conditions"][0]["e_div"] = "high"; expect_field_error(d, "conditions[0].e_div");
  d = minimal_spec(); d["resolution"] = {321, 240}; expect_field_error(d, "resolution");
  d = minimal_spec(); d["resolution"] = {320}; expect_field_error(d, "resolution");
  d = minimal_spec(); d["engine"] = "CYCLES"; expect_field_error(d, "engine");
  d = minimal_spec(); d["fps"] = 0; expect_field_error(d, "fps");
  d = minimal_spec(); d["seed"] = -3; expect_field_error(d, "seed");
  d = minimal_spec(); d["character"] = "hero.fbx"; expect_field_error(d, "character");
  d = minimal_spec(); d["stickman"] = "yes"; expect_field_error(d, "stickman");
  d = minimal_spec(); d["bonemap"] = 3; expect_field_error(d, "bonemap");
  d = minimal_spec(); d["bonemap"] = ""; expect_field_error(d, "bonemap");
}

TEST(StudyKey, HasEveryPairOnceAndIsDeterministicPerSeed) {
  const std::vector<std::string> names = {"s2s", "speech2gesture", "joint", "trimodal", "dynamic", "static"};
  const StudyKey key = make_study_key(names, 11);
  ASSERT_EQ(key.pairs.size(), 15u);
  std::set<std::pair<std::string, std::string>> unordered;
  for (std::size_t i = 0; i < key.pairs.size(); ++i) {
    const StudyPair& pair = key.pairs[i];
    EXPECT_EQ(pair.id, "pair_" + std::string(i + 1 < 10 ? "0" : "") + std::to_string(i + 1));
    EXPECT_EQ(pair.video, "pairs/" + pair.id + ".mp4");
    EXPECT_NE(pair.left, pair.right);
    unordered.insert(std::minmax(pair.left, pair.right));
  }
  EXPECT_EQ(unordered.size(), 15u);
  EXPECT_EQ(study_key_to_json(make_study_key(names, 11)), study_key_to_json(key));
  // Another seed gives another arrangement, and over many seeds each side is used about equally.
  EXPECT_NE(study_key_to_json(make_study_key(names, 12)), study_key_to_json(key));
  int first_on_left = 0, total = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed)
    for (const StudyPair& pair : make_study_key(names, seed).pairs) {
      const auto rank = [&](const std::string& n) { return std::find(names.begin(), names.end(), n) - names.begin(); };
      first_on_left += rank(pair.left) < rank(pair.right);
      ++total;
    }
  EXPECT_NEAR(static_cast<double>(first_on_left) / total, 0.5, 0.05);
  // Round trip through JSON.
  EXPECT_EQ(study_key_to_json(parse_study_key(study_key_to_json(key), "key.json")), study_key_to_json(key));
}

TEST(StudyKey, RejectsKeysNamingUnknownConditions) {
  json document = study_key_to_json(make_study_key({"x", "y"}, 0));
  document["pairs"][0]["left"] = "z";
  EXPECT_THROW(parse_study_key(document, "key.json"), InputError);
}

TEST(Questionnaire, PageListsEveryPairVideoButNotTheKey) {
  const StudyKey key = make_study_key({"proposed_dynamic", "trimodal", "seq2seq"}, 5);
  const std::string page = questionnaire_html(key, "Study <1>");
  for (const StudyPair& pair : key.pairs) {
    EXPECT_NE(page.find("\"" + pair.id + "\""), std::string::npos);
    EXPECT_NE(page.find(pair.video), std::string::npos);
  }
  for (const std::string& name : key.conditions) EXPECT_EQ(page.find(name), std::string::npos) << name;
  EXPECT_NE(page.find("Study &lt;1&gt;"), std::string::npos);
}

// Three conditions, key with seed 3; answers fabricated in screen terms from the wanted choices.
struct Fixture {
  StudyKey key = make_study_key({"p", "q", "r"}, 3);
  StudySpec spec;
  Fixture() {
    spec = parse_study_spec(
        {{"format", "gesturegen-study"}, {"version", 1}, {"audio", "s.wav"},
         {"conditions", {{{"name", "p"}, {"clip", "p"}, {"label", "Proposed"}, {"e_div", 14.4}},
                         {{"name", "q"}, {"clip", "q"}, {"e_div", 9.0}},
                         {{"name", "r"}, {"clip", "r"}, {"e_div", 2.0}}}}},
        "s", "/");
  }
  // `preferred` maps each unordered pair "xy" (spec order) to the condition the rater prefers.
  json answers(const std::map<std::string, std::string>& preferred) const {
    json list = json::array();
    for (const StudyPair& pair : key.pairs) {
      const std::string name = pair.left < pair.right ? pair.left + pair.right : pair.right + pair.left;
      const std::string choice = preferred.at(name) == pair.left ? "A" : "B";
      list.push_back({{"pair", pair.id}, {"diversity", choice}, {"human_likeness", "same"}, {"smoothness", nullptr}});
    }
    return {{"format", "gesturegen-study-answers"}, {"version", 1}, {"rater", "r"}, {"answers", list}};
  }
};

TEST(PreferenceAnalysis, FabricatedAnswersGiveTheKnownPercentages) {
  const Fixture f;
  // Four raters. p vs q: p, p, p, q (75 %); p vs r: all p (100 %); q vs r: q, r, r, r (25 %).
  std::vector<RaterAnswers> raters;
  const std::vector<std::map<std::string, std::string>> wanted = {
      {{"pq", "p"}, {"pr", "p"}, {"qr", "q"}}, {{"pq", "p"}, {"pr", "p"}, {"qr", "r"}},
      {{"pq", "p"}, {"pr", "p"}, {"qr", "r"}}, {{"pq", "q"}, {"pr", "p"}, {"qr", "r"}}};
  for (std::size_t i = 0; i < wanted.size(); ++i)
    raters.push_back(parse_rater_answers(f.answers(wanted[i]), "rater" + std::to_string(i), f.key));
  const PreferenceReport report = analyse_preferences(f.key, raters, &f.spec);
  const auto& diversity = report.tallies.at("diversity");
  ASSERT_EQ(diversity.size(), 3u);
  EXPECT_EQ(diversity[0].first, "p"); EXPECT_EQ(diversity[0].second, "q");
  EXPECT_EQ(diversity[0].first_count, 3); EXPECT_EQ(diversity[0].second_count, 1);
  EXPECT_DOUBLE_EQ(diversity[0].first_percent(), 75.0);
  EXPECT_EQ(diversity[1].first, "p"); EXPECT_EQ(diversity[1].second, "r");
  EXPECT_DOUBLE_EQ(diversity[1].first_percent(), 100.0);
  EXPECT_EQ(diversity[2].first, "q"); EXPECT_EQ(diversity[2].second, "r");
  EXPECT_DOUBLE_EQ(diversity[2].first_percent(), 25.0);
  // e_div order p > q > r: agreeing choices are p, p, q → 3 + 4 + 1 of 12.
  ASSERT_TRUE(report.e_div_agreement);
  EXPECT_EQ(report.e_div_agreement->agree, 8);
  EXPECT_EQ(report.e_div_agreement->total, 12);
  // Optional questions: all "same" for human likeness, none for smoothness (not reported).
  EXPECT_EQ(report.tallies.at("human_likeness")[0].same_count, 4);
  EXPECT_EQ(report.tallies.count("smoothness"), 0u);
  const json document = preference_report_to_json(report);
  EXPECT_EQ(document["questions"]["diversity"][0]["first_percent"], 75.0);
  EXPECT_EQ(document["e_div_agreement"]["percent"], 66.67);
  const std::string md = preference_report_markdown(report);
  EXPECT_NE(md.find("| Proposed | q | 75.0 % (3) | 25.0 % (1) |"), std::string::npos) << md;
  const std::string svg = preference_chart_svg(report, "diversity");
  EXPECT_NE(svg.find("data-percent=\"75.00\""), std::string::npos);
  std::size_t groups = 0;
  for (std::size_t at = svg.find("<g class=\"pair\">"); at != std::string::npos; at = svg.find("<g class=\"pair\">", at + 1)) ++groups;
  EXPECT_EQ(groups, 3u);
  const image::RgbaImage chart = preference_chart_image(report, "diversity");
  EXPECT_GT(chart.width, 480);
}

TEST(PreferenceAnalysis, PairsAreReportedInConditionOrderWhateverTheShuffledIds) {
  const std::vector<std::string> names = {"c0", "c1", "c2", "c3", "c4", "c5"};
  const StudyKey key = make_study_key(names, 9);
  const PreferenceReport report = analyse_preferences(key, {}, nullptr);
  const auto& tallies = report.tallies.at("diversity");
  ASSERT_EQ(tallies.size(), 15u);
  std::size_t n = 0;
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = i + 1; j < names.size(); ++j, ++n) {
      EXPECT_EQ(tallies[n].first, names[i]) << n;
      EXPECT_EQ(tallies[n].second, names[j]) << n;
    }
}

TEST(PreferenceAnalysis, RejectsBadAnswerFilesNamingTheField) {
  const Fixture f;
  json document = f.answers({{"pq", "p"}, {"pr", "p"}, {"qr", "q"}});
  document["answers"][1]["diversity"] = "C";
  try {
    parse_rater_answers(document, "bad.json", f.key);
    FAIL();
  } catch (const InputError& error) {
    EXPECT_EQ(error.source(), "bad.json");
    EXPECT_EQ(error.field(), "answers[1].diversity");
  }
  document = f.answers({{"pq", "p"}, {"pr", "p"}, {"qr", "q"}});
  document["answers"][2]["pair"] = document["answers"][0]["pair"];
  EXPECT_THROW(parse_rater_answers(document, "twice.json", f.key), InputError);
  document["answers"][2]["pair"] = "pair_99";
  EXPECT_THROW(parse_rater_answers(document, "unknown.json", f.key), InputError);
}

TEST(StudySpec, AnUnknownKeyIsRefusedNamingTheFileAndTheKey) {
  // study.json as study_spec_to_json writes it, every optional field set, loads.
  json every_field = minimal_spec();
  every_field["transcript"] = "t.json";
  every_field["fps"] = 25;
  every_field["conditions"][0]["label"] = "A";
  every_field["conditions"][0]["e_div"] = 3.5;
  const StudySpec spec = parse_study_spec(every_field, "s.study.json", "/base");
  const json written = study_spec_to_json(spec);
  EXPECT_NO_THROW(parse_study_spec(written, "study.json", "/"));
  json misspelled = written;
  misspelled["resolutoin"] = {320, 240};
  EXPECT_EQ(input_error_of([&] { parse_study_spec(misspelled, "study.json", "/"); }),
            "study.json: resolutoin: is not a known setting");
  json in_a_condition = written;
  in_a_condition["conditions"][1]["lable"] = "B";
  EXPECT_EQ(input_error_of([&] { parse_study_spec(in_a_condition, "study.json", "/"); }),
            "study.json: conditions[1].lable: is not a known setting");
}

TEST(StudyKey, AnUnknownKeyIsRefusedNamingTheFileAndTheKey) {
  const json written = study_key_to_json(make_study_key({"x", "y", "z"}, 4));
  EXPECT_NO_THROW(parse_study_key(written, "key.json"));
  json misspelled = written;
  misspelled["seeed"] = 4;
  EXPECT_EQ(input_error_of([&] { parse_study_key(misspelled, "key.json"); }), "key.json: seeed: is not a known setting");
  json in_a_pair = written;
  in_a_pair["pairs"][2]["rigth"] = "x";
  EXPECT_EQ(input_error_of([&] { parse_study_key(in_a_pair, "key.json"); }),
            "key.json: pairs[2].rigth: is not a known setting");
}

TEST(PreferenceAnalysis, AnUnknownKeyIsRefusedNamingTheFileAndTheKey) {
  const Fixture f;
  // As the questionnaire page exports it: with "submitted" and "order", which the analysis does not read.
  json exported = f.answers({{"pq", "p"}, {"pr", "p"}, {"qr", "q"}});
  exported["submitted"] = "2026-12-23T19:00:00.000Z";
  exported["order"] = json::array();
  for (const StudyPair& pair : f.key.pairs) exported["order"].push_back(pair.id);
  EXPECT_NO_THROW(parse_rater_answers(exported, "answers_r.json", f.key));
  json misspelled = exported;
  misspelled["ratr"] = "r";
  EXPECT_EQ(input_error_of([&] { parse_rater_answers(misspelled, "answers_r.json", f.key); }),
            "answers_r.json: ratr: is not a known setting");
  json in_an_answer = exported;
  in_an_answer["answers"][0]["smoothnes"] = "A";
  EXPECT_EQ(input_error_of([&] { parse_rater_answers(in_an_answer, "answers_r.json", f.key); }),
            "answers_r.json: answers[0].smoothnes: is not a known setting");
}

}  // namespace
}  // namespace gesturegen::study
