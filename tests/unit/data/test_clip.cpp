#include <fstream>

#include <gtest/gtest.h>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/data/clip.h"
#include "core/skeleton/direction_vectors.h"
#include "core/skeleton/normalisation.h"
#include "test_support/test_paths.h"

namespace gesturegen {
namespace {

using nlohmann::json;

json minimal_clip(int frames) {
  json poses = json::array();
  const PoseSequence mean = mean_pose_frame();
  for (int f = 0; f < frames; ++f) {
    json pose = json::array();
    for (int b = 0; b < 9; ++b) {
      const Eigen::Vector3f v = bone_vector(mean, 0, b).normalized();
      pose.push_back({v.x(), v.y(), v.z()});
    }
    poses.push_back(pose);
  }
  return {{"format", "gesturegen-clip"}, {"version", 1}, {"fps", 15}, {"skeleton", "ted10"},
          {"frame", "dataset"}, {"dir_vecs", poses}};
}

std::string error_of(const json& document) {
  try {
    parse_clip(document, "bad.clip.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(Clip, MinimalCoreIsAccepted) {
  const Clip clip = parse_clip(minimal_clip(3), "x");
  EXPECT_EQ(clip.frame_count(), 3);
  EXPECT_EQ(clip.frame, CoordinateFrame::Dataset);
  EXPECT_DOUBLE_EQ(clip.fps, 15.0);
  EXPECT_FALSE(clip.audio.has_value());
}

TEST(Clip, WriteThenReadRoundTripsEveryField) {
  const auto dir = test::scratch_dir("clip-roundtrip");
  Clip clip = parse_clip(minimal_clip(4), "x");
  clip.frame = CoordinateFrame::Gltf;
  clip.fps = 30;
  clip.audio = AudioReference{"speech.wav", 1.25};
  clip.transcript = Transcript{{"hello", 0.1, 0.4}, {"café", 0.5, 0.9}};
  clip.provenance = {{"model", "demo"}, {"seed", 7}, {"memory_mode", "static"}};
  write_clip(dir / "a.clip.json", clip);
  const Clip back = read_clip(dir / "a.clip.json");
  EXPECT_EQ(back.frame, CoordinateFrame::Gltf);
  EXPECT_DOUBLE_EQ(back.fps, 30);
  ASSERT_TRUE(back.audio.has_value());
  EXPECT_EQ(back.audio->path, "speech.wav");
  EXPECT_DOUBLE_EQ(back.audio->offset_s, 1.25);
  ASSERT_EQ(back.transcript->size(), 2u);
  EXPECT_EQ((*back.transcript)[1].word, "café");
  EXPECT_EQ(back.provenance["memory_mode"], "static");
  EXPECT_TRUE(back.dir_vecs.isApprox(clip.dir_vecs, 1e-6f));
  // The temporary file is gone.
  int files = 0;
  for ([[maybe_unused]] const auto& entry : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1);
}

TEST(Clip, BadDocumentsAreRefusedNamingTheField) {
  json doc = minimal_clip(2);
  doc["format"] = "other";
  EXPECT_NE(error_of(doc).find("bad.clip.json: format"), std::string::npos);

  doc = minimal_clip(2);
  doc["version"] = 2;
  EXPECT_NE(error_of(doc).find("version"), std::string::npos);

  doc = minimal_clip(2);
  doc["skeleton"] = "smplx";
  EXPECT_NE(error_of(doc).find("skeleton"), std::string::npos);

  doc = minimal_clip(2);
  doc["frame"] = "blender";
  EXPECT_NE(error_of(doc).find("frame"), std::string::npos);

  doc = minimal_clip(2);
  doc["dir_vecs"] = json::array();
  EXPECT_NE(error_of(doc).find("no frames"), std::string::npos);

  doc = minimal_clip(2);
  doc["dir_vecs"][1].erase(3);
  EXPECT_NE(error_of(doc).find("dir_vecs[1]"), std::string::npos);

  doc = minimal_clip(2);
  doc["dir_vecs"][1][4] = {0.0, 0.0, 3.0};
  EXPECT_NE(error_of(doc).find("dir_vecs[1][4]: is not a unit"), std::string::npos);

  doc = minimal_clip(2);
  doc["dir_vecs"][0][2] = {1e300, 0.0, 0.0};  // a finite double that no float holds
  EXPECT_NE(error_of(doc).find("dir_vecs[0][2]: is not a finite number"), std::string::npos) << error_of(doc);

  doc = minimal_clip(2);
  doc["fps"] = 0;
  EXPECT_NE(error_of(doc).find("fps"), std::string::npos);

  doc = minimal_clip(2);
  doc.erase("dir_vecs");
  EXPECT_NE(error_of(doc).find("dir_vecs: is missing"), std::string::npos);

  doc = minimal_clip(2);
  doc["transcript"] = {{{"word", "b"}, {"start", 1.0}, {"end", 1.2}}, {{"word", "a"}, {"start", 0.5}, {"end", 0.7}}};
  EXPECT_NE(error_of(doc).find("times run backwards"), std::string::npos);
  EXPECT_NE(error_of(doc).find("bad.clip.json transcript: [1].start"), std::string::npos) << error_of(doc);
}

TEST(Clip, NaNInTheFileIsRefused) {
  const auto dir = test::scratch_dir("clip-nan");
  std::string text = minimal_clip(2).dump();
  const std::string marker = "\"dir_vecs\":[[[";
  const auto at = text.find(marker);
  ASSERT_NE(at, std::string::npos);
  const auto number = at + marker.size();
  text.replace(number, text.find(',', number) - number, "NaN");  // as Python's json writes it
  std::ofstream(dir / "nan.clip.json") << text;
  try {
    read_clip(dir / "nan.clip.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("nan.clip.json"), std::string::npos);
  }
}

TEST(Clip, MissingFileIsRefusedNamingIt) {
  try {
    read_clip("/nonexistent/take.clip.json");
    FAIL();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("/nonexistent/take.clip.json"), std::string::npos);
  }
}

TEST(Clip, FailedWriteLeavesTheOldFileIntact) {
  const auto dir = test::scratch_dir("clip-atomic");
  const Clip clip = parse_clip(minimal_clip(2), "x");
  write_clip(dir / "keep.clip.json", clip);
  const std::string before = read_whole_file(dir / "keep.clip.json");
  Clip broken = clip;
  EXPECT_THROW(write_file_atomically(dir / "keep.clip.json",
                                     [](const std::filesystem::path& temp) {
                                       std::ofstream(temp) << "partial";
                                       throw std::runtime_error("disk full");
                                     }),
               std::runtime_error);
  EXPECT_EQ(read_whole_file(dir / "keep.clip.json"), before);
}

TEST(Clip, AnUnknownKeyIsRefusedNamingTheFileAndTheKey) {
  json misspelled = minimal_clip(2);
  misspelled["transcirpt"] = json::array();
  EXPECT_EQ(error_of(misspelled), "bad.clip.json: transcirpt: is not a known setting");
  json audio = minimal_clip(2);
  audio["audio"] = {{"path", "a.wav"}, {"offset", 0.5}};
  EXPECT_EQ(error_of(audio), "bad.clip.json: audio.offset: is not a known setting");
}

TEST(Clip, AClipAsExportTedWritesItLoadsWithItsFreeFormProvenance) {
  // scripts/export_ted.py's clip: every optional field, and provenance keys of its own.
  json document = minimal_clip(2);
  document["audio"] = {{"path", "v_000.wav"}, {"offset_s", 0}};
  document["transcript"] = json::array({{{"word", "so"}, {"start", 0.0}, {"end", 0.3}}});
  document["provenance"] = {{"source", "ted-gesture"}, {"vid", "v"}, {"speaker", "v"}, {"clip", 0},
                            {"start_time", 1.5}, {"end_time", 9.0}, {"any tool's own key", true}};
  const Clip clip = parse_clip(document, "v_000.clip.json");
  ASSERT_TRUE(clip.audio.has_value());
  EXPECT_EQ(clip.audio->path, "v_000.wav");
  ASSERT_TRUE(clip.transcript.has_value());
  EXPECT_EQ(clip.transcript->size(), 1u);
  EXPECT_EQ(clip.provenance["vid"], "v");
}

}  // namespace
}  // namespace gesturegen
