// The one format-and-version check (check_format, core/common/json_fields.h) every gesturegen
// file passes first: one wording for a wrong format, a wrong version, a missing field and a
// format that is not a string, naming the file and the field.
#include <gtest/gtest.h>

#include "core/common/json_fields.h"
#include "test_support/input_error_of.h"

namespace gesturegen {
namespace {

using nlohmann::json;

using test::input_error_of;

std::string error_of(const json& document, const FormatFields& where = {}) {
  return input_error_of([&] { check_format(JsonFields(document, "a.clip.json", ""), "gesturegen-clip", 1, where); });
}

TEST(CheckFormat, AcceptsTheFormatAtItsVersion) {
  EXPECT_NO_THROW(check_format(JsonFields({{"format", "gesturegen-clip"}, {"version", 1}}, "a.clip.json", ""),
                               "gesturegen-clip", 1));
  // 1.0 is the whole number 1, as everywhere in JsonFields.
  EXPECT_NO_THROW(check_format(JsonFields(json::parse(R"({"format": "gesturegen-clip", "version": 1.0})"), "a.clip.json", ""),
                               "gesturegen-clip", 1));
}

TEST(CheckFormat, AWrongFormatNamesTheOneExpectedAndTheOneFound) {
  EXPECT_EQ(error_of({{"format", "gesturegen-bonemap"}, {"version", 1}}),
            "a.clip.json: format: must be \"gesturegen-clip\", found \"gesturegen-bonemap\"");
}

TEST(CheckFormat, AFormatThatIsNotAStringIsAWrongFormat) {
  EXPECT_EQ(error_of({{"format", 3}, {"version", 1}}), "a.clip.json: format: must be \"gesturegen-clip\", found 3");
  EXPECT_EQ(error_of({{"format", nullptr}, {"version", 1}}), "a.clip.json: format: must be \"gesturegen-clip\", found null");
}

TEST(CheckFormat, AWrongVersionNamesTheOneThisBuildReads) {
  EXPECT_EQ(error_of({{"format", "gesturegen-clip"}, {"version", 2}}), "a.clip.json: version: is 2; this gesturegen reads version 1");
  EXPECT_EQ(error_of({{"format", "gesturegen-clip"}, {"version", 1.5}}), "a.clip.json: version: is 1.5; this gesturegen reads version 1");
  EXPECT_EQ(error_of({{"format", "gesturegen-clip"}, {"version", "one"}}),
            "a.clip.json: version: is \"one\"; this gesturegen reads version 1");
}

TEST(CheckFormat, AMissingFieldIsNamed) {
  EXPECT_EQ(error_of({{"version", 1}}), "a.clip.json: format: is missing");
  EXPECT_EQ(error_of({{"format", "gesturegen-clip"}}), "a.clip.json: version: is missing");
  EXPECT_EQ(error_of(json::object()), "a.clip.json: format: is missing");
}

TEST(CheckFormat, HandWrittenFormatsMayLeaveBothOutButNotGetThemWrong) {
  const FormatFields hand_written{"version", true};
  EXPECT_NO_THROW(check_format(JsonFields(json::object(), "c.json", ""), "gesturegen-clip", 1, hand_written));
  EXPECT_EQ(error_of({{"version", 2}}, hand_written), "a.clip.json: version: is 2; this gesturegen reads version 1");
  EXPECT_EQ(error_of({{"format", "other"}}, hand_written), "a.clip.json: format: must be \"gesturegen-clip\", found \"other\"");
}

TEST(CheckFormat, SafetensorsMetadataKeepsItsVersionAsTextUnderFormatVersion) {
  const FormatFields metadata{"format_version"};
  const auto check = [&](const json& document) {
    check_format(JsonFields(document, "m.safetensors", "__metadata__"), "gesturegen-checkpoint", 1, metadata);
  };
  EXPECT_NO_THROW(check({{"format", "gesturegen-checkpoint"}, {"format_version", "1"}}));
  EXPECT_EQ(input_error_of([&] { check({{"format", "gesturegen-checkpoint"}, {"format_version", "2"}}); }),
            "m.safetensors: __metadata__.format_version: is 2; this gesturegen reads version 1");
  EXPECT_EQ(input_error_of([&] { check({{"format", "gesturegen-checkpoint"}}); }),
            "m.safetensors: __metadata__.format_version: is missing");
  EXPECT_EQ(input_error_of([&] { check({{"format", "gesturegen-text-encoder"}, {"format_version", "1"}}); }),
            "m.safetensors: __metadata__.format: must be \"gesturegen-checkpoint\", found \"gesturegen-text-encoder\"");
}

}  // namespace
}  // namespace gesturegen
