#include "core/text/transcript_io.h"

#include <cmath>

#include "core/common/atomic_file.h"
#include "core/common/input_error.h"
#include "core/text/plain_text_words.h"
#include "core/text/text_file_encoding.h"
#include "core/text/textgrid_reader.h"
#include "core/text/transcript_json.h"
#include "core/text/utf8_text.h"

namespace gesturegen {

namespace {

bool starts_with(std::string_view text, std::string_view prefix) {
  return text.substr(0, prefix.size()) == prefix;
}

// Every Praat text file starts `File type = "…"`; parse_textgrid refuses the types that are
// not "ooTextFile" by name rather than letting them pass as plain text.
bool is_praat_header(std::string_view text) { return starts_with(text, "File type"); }

// Praat's "chronological" TextGrid form, which gesturegen does not read.
bool is_chronological_textgrid(std::string_view text) {
  return starts_with(text, "\"Praat chronological TextGrid");
}

}  // namespace

TranscriptFile read_transcript(const std::filesystem::path& path) {
  const std::string source = path.string();
  const std::string bytes = read_whole_file(path);
  if (starts_with(bytes, "ooBinaryFile"))
    throw InputError(source, "", "is a binary Praat file: save it from Praat as a text file (Save as text file...)");
  const std::string text = decode_text_file(bytes, source).utf8;
  const std::string_view content = trim_separators(text);
  if (content.empty()) throw InputError(source, "", "is empty (no words)");

  TranscriptFile file;
  if (is_chronological_textgrid(content))
    throw InputError(source, "line 1",
                     "is a chronological TextGrid, which gesturegen does not read: save it from Praat "
                     "as a text file (Save as text file...)");
  if (is_praat_header(content)) {
    file.form = TranscriptForm::TextGrid;
    TextGridWords grid = parse_textgrid(text, source);
    file.words = std::move(grid.words);
    file.tier = std::move(grid.tier_name);
  } else if (content.front() == '[' || content.front() == '{') {
    file.form = TranscriptForm::Json;
    file.words = parse_transcript_json(text, source);
  } else {
    file.form = TranscriptForm::PlainText;
    for (std::string& word : plain_text_words(text)) file.words.push_back({std::move(word), 0.0, 0.0});
    if (file.words.empty()) throw InputError(source, "", "holds no words (only punctuation)");
  }
  return file;
}

void check_transcript_within(const Transcript& words, double audio_duration_s, const std::string& source) {
  if (!std::isfinite(audio_duration_s) || audio_duration_s < 0)
    throw InputError(source, "", "the audio duration " + std::to_string(audio_duration_s) + " s is not usable");
  for (size_t i = 0; i < words.size(); ++i)
    if (!(words[i].end_s <= audio_duration_s + kTranscriptEndTolerance_s))
      throw InputError(source, "[" + std::to_string(i) + "] (\"" + words[i].word + "\")",
                       "ends at " + std::to_string(words[i].end_s) + " s, past the end of the audio (" +
                           std::to_string(audio_duration_s) + " s)");
}

void write_transcript_json(const std::filesystem::path& path, const Transcript& words) {
  write_text_atomically(path, transcript_to_json_text(words, path.string()));
}

}  // namespace gesturegen
