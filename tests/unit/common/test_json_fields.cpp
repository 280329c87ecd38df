// Typed reads of outside JSON (core/common/json_fields.h) and the one JSON parse
// (core/common/json_file.h): a field of the wrong type or out of range is an InputError naming
// the file and the field's path, never nlohmann's type_error or an undefined cast.
#include <cmath>

#include <gtest/gtest.h>

#include "core/common/input_error.h"
#include "core/common/json_fields.h"
#include "core/common/json_file.h"
#include "test_support/input_error_of.h"

namespace gesturegen {
namespace {

using nlohmann::json;

using test::input_error_of;

TEST(JsonFields, AbsentFieldsGiveTheFallbackAndPresentOnesTheirValue) {
  const json object = {{"name", "hips"}, {"normalized", true}, {"fps", 29.97}, {"count", 12}, {"children", {1, 2}}};
  const JsonFields fields(object, "rig.gltf", "nodes[3]");
  EXPECT_EQ(fields.text("name", "none"), "hips");
  EXPECT_EQ(fields.text("missing", "none"), "none");
  EXPECT_TRUE(fields.boolean("normalized", false));
  EXPECT_FALSE(fields.boolean("missing", false));
  EXPECT_DOUBLE_EQ(fields.number("fps", 15.0), 29.97);
  EXPECT_DOUBLE_EQ(fields.number("missing", 15.0), 15.0);
  EXPECT_EQ(fields.integer("count", 0, 0, 100), 12);
  EXPECT_EQ(fields.integer("missing", -1, -1, 100), -1);
  EXPECT_EQ(fields.array("children").size(), 2u);
  EXPECT_TRUE(fields.array("missing").is_array());
  EXPECT_TRUE(fields.object("missing").empty());
  EXPECT_EQ(fields.field("count"), "nodes[3].count");
  EXPECT_EQ(JsonFields(object, "rig.gltf", "").field("count"), "count");
}

TEST(JsonFields, AFieldOfAnotherTypeNamesTheFileTheFieldAndBothTypes) {
  const json object = {{"name", 7}, {"children", "none"}, {"flag", "yes"}, {"fps", "fast"}};
  const JsonFields fields(object, "rig.gltf", "nodes[3]");
  EXPECT_EQ(input_error_of([&] { fields.text("name", ""); }), "rig.gltf: nodes[3].name: must be a string, not number");
  EXPECT_EQ(input_error_of([&] { fields.array("children"); }), "rig.gltf: nodes[3].children: must be an array, not string");
  EXPECT_EQ(input_error_of([&] { fields.boolean("flag", false); }), "rig.gltf: nodes[3].flag: must be true or false, not string");
  EXPECT_EQ(input_error_of([&] { fields.number("fps", 0); }), "rig.gltf: nodes[3].fps: must be a number, not string");
  EXPECT_EQ(input_error_of([&] { JsonFields(json::array(), "a.json", ""); }), "a.json: (document): must be a JSON object, not array");
  EXPECT_EQ(input_error_of([&] { fields.fields("name"); }), "rig.gltf: nodes[3].name: must be an object, not number");
}

TEST(JsonFields, IntegersAreWholeAndInRangeBeforeAnyCast) {
  const json object = json::parse(R"({"three": 3.0, "half": 3.5, "huge": 1e300, "negative": -1,
                                      "top": 18446744073709551615, "edge": 9.3e18})");
  const JsonFields fields(object, "f.json", "");
  EXPECT_EQ(fields.integer("three", 0, 0, 10), 3);
  EXPECT_NE(input_error_of([&] { fields.integer("half", 0, 0, 10); }).find("must be a whole number, not 3.5"), std::string::npos);
  EXPECT_NE(input_error_of([&] { fields.integer("huge", 0, 0, INT64_MAX); }).find("huge: must lie in"), std::string::npos);
  EXPECT_NE(input_error_of([&] { fields.integer("negative", 0, 0, 10); }).find("must lie in [0, 10], not -1"), std::string::npos);
  EXPECT_NE(input_error_of([&] { fields.integer("top", 0, 0, INT64_MAX); }).find("top: must lie in"), std::string::npos);
  // Beyond int64's range although below double(INT64_MAX), which rounds up to 2^63.
  EXPECT_NE(input_error_of([&] { fields.integer("edge", 0, INT64_MIN, INT64_MAX); }).find("edge: must lie in"), std::string::npos);
  EXPECT_EQ(input_error_of([&] { fields.required_integer("absent", 0, 1); }), "f.json: absent: is missing");
  EXPECT_EQ(input_error_of([&] { fields.required_text("absent"); }), "f.json: absent: is missing");
}

TEST(JsonFields, NumbersAreFiniteAndRequiredOnesThere) {
  // A document built in memory (Python's write_clip checks what it writes) can hold NaN.
  const json object = {{"fps", 15}, {"offset_s", std::nan("")}};
  const JsonFields fields(object, "a.clip.json", "audio");
  EXPECT_DOUBLE_EQ(fields.required_number("fps"), 15.0);
  EXPECT_EQ(input_error_of([&] { fields.number("offset_s", 0.0); }), "a.clip.json: audio.offset_s: must be a finite number");
  EXPECT_EQ(input_error_of([&] { fields.required_number("start"); }), "a.clip.json: audio.start: is missing");
}

TEST(JsonFields, RangesArePrintedAsTheNumbersAreWritten) {
  const json object = {{"dropout", 1.5}, {"rate", -0.5}, {"size", 2048}, {"seed", -1}};
  const JsonFields fields(object, "c.json", "ast");
  EXPECT_EQ(input_error_of([&] { fields.number("dropout", 0.0, 0.0, 0.9); }), "c.json: ast.dropout: must lie in [0, 0.9], not 1.5");
  EXPECT_EQ(input_error_of([&] { fields.number("rate", 0.0, 1e-3, 1e6); }), "c.json: ast.rate: must lie in [0.001, 1000000], not -0.5");
  EXPECT_EQ(input_error_of([&] { fields.integer("size", 0, 1, 1024); }), "c.json: ast.size: must lie in [1, 1024], not 2048");
  EXPECT_DOUBLE_EQ(fields.number("absent", 0.25, 0.0, 0.9), 0.25);
  EXPECT_NE(input_error_of([&] { fields.unsigned_integer("seed", 0); }).find("ast.seed: must lie in [0, 18446744073709551615], not -1"),
            std::string::npos);
  EXPECT_EQ(JsonFields(json::parse(R"({"seed": 18446744073709551615})"), "c.json", "").unsigned_integer("seed", 0), UINT64_MAX);
}

enum class Colour { Red, Green };
const EnumNames<Colour> kColours{{{Colour::Red, "red"}, {Colour::Green, "green"}}};

TEST(JsonFields, EnumNamesAreReadAndWrittenThroughOneTable) {
  const json object = {{"good", "green"}, {"bad", "blue"}, {"number", 3}};
  const JsonFields fields(object, "c.json", "");
  EXPECT_EQ(fields.choice("good", Colour::Red, kColours), Colour::Green);
  EXPECT_EQ(fields.choice("absent", Colour::Red, kColours), Colour::Red);
  EXPECT_EQ(input_error_of([&] { fields.choice("bad", Colour::Red, kColours); }), "c.json: bad: must be one of red, green, not \"blue\"");
  EXPECT_EQ(input_error_of([&] { fields.choice("number", Colour::Red, kColours); }), "c.json: number: must be one of red, green, not 3");
  EXPECT_EQ(kColours.name(Colour::Green), "green");
}

TEST(JsonFields, ListsNameTheElementThatIsWrong) {
  const json object = {{"channels", {32, 0}}, {"long", {1, 2, 3}}, {"words", {"big", ""}}, {"word", "big"}};
  const JsonFields fields(object, "c.json", "unet");
  EXPECT_EQ(fields.integer_list("absent", {7}, 1, 64, 1, 2), std::vector<int64_t>{7});
  EXPECT_EQ(input_error_of([&] { fields.integer_list("channels", {}, 1, 64, 1, 2); }), "c.json: unet.channels[1]: must lie in [1, 64], not 0");
  EXPECT_EQ(input_error_of([&] { fields.integer_list("long", {}, 1, 64, 1, 2); }),
            "c.json: unet.long: must be a list of 1 to 2 whole numbers, not [1,2,3]");
  EXPECT_EQ(input_error_of([&] { fields.text_list("words", {}, 10); }), "c.json: unet.words: must hold non-empty strings only; [1] is \"\"");
  EXPECT_EQ(input_error_of([&] { fields.text_list("word", {}, 10); }), "c.json: unet.word: must be a list of at most 10 strings");
}

TEST(JsonFields, UnknownKeysAreRefusedOnceEveryFieldIsRead) {
  const json object = {{"format", "gesturegen-model-config"}, {"version", 1}, {"name", "tiny"}, {"nmae", "typo"}};
  const JsonFields fields(object, "c.json", "");
  check_format(fields, "gesturegen-model-config", 1);
  fields.text("name", "");
  EXPECT_EQ(input_error_of([&] { fields.refuse_unknown_keys(); }), "c.json: nmae: is not a known setting");
  fields.text("nmae", "");  // asked for, even though this reader ignores it
  EXPECT_NO_THROW(fields.refuse_unknown_keys());
}

TEST(JsonParse, ErrorsNameTheLineAndThePlaceInsideALargerFile) {
  EXPECT_EQ(input_error_of([] { parse_json_text("{\n  \"a\": 1,\n  \"b\": ]\n}", "t.json"); }).rfind("t.json: line 3: is not valid JSON: ", 0), 0u);
  EXPECT_EQ(input_error_of([] { parse_json_text("{\"a\":\n1,,}", "m.safetensors", "header"); })
                .rfind("m.safetensors: header, line 2: is not valid JSON", 0),
            0u);
  EXPECT_NE(input_error_of([] { parse_json_text("{\"a\": 1e999}", "t.json"); }).find("t.json: is not valid JSON"), std::string::npos);
  EXPECT_NE(input_error_of([] { parse_json_text("{\"a\": NaN}", "t.json"); }).find("NaN or Infinity"), std::string::npos);
  EXPECT_EQ(parse_json_text("{\"a\": [1, 2]}", "t.json")["a"][1], 2);
}

}  // namespace
}  // namespace gesturegen
