#pragma once
// The rater's questionnaire: one static HTML page (no server, no network), DIR/questionnaire/
// index.html, that plays each pair video (../pairs/<id>.mp4) in an order shuffled afresh for
// every rater, asks which side — "A" (left) or "B" (right) — shows more diverse gestures
// (required) and, optionally, which looks more human-like and which moves more smoothly
// ("A", "B" or "no preference"), and exports the answers as a JSON file through a Blob download:
//   {"format": "gesturegen-study-answers", "version": 1, "rater": TEXT, "submitted": ISO-8601,
//    "order": [ID…], "answers": [{"pair": ID, "diversity": "A"|"B",
//                                 "human_likeness": "A"|"B"|"same"|null,
//                                 "smoothness": "A"|"B"|"same"|null}…]}
// The page holds only pair ids and video paths, never the key.
#include <filesystem>
#include <string>

#include "core/study/study_key.h"

namespace gesturegen::study {

std::string questionnaire_html(const StudyKey& key, const std::string& title);

// Writes study_dir/questionnaire/index.html atomically.
void write_questionnaire(const std::filesystem::path& study_dir, const StudyKey& key,
                         const std::string& title = "Gesture study");

}  // namespace gesturegen::study
