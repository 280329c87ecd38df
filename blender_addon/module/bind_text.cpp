// gesturegen.read_transcript / write_transcript / words_per_frame / text_feature: the text
// front end (core/text) for Python. Transcripts cross as lists of {"word", "start", "end"}
// dicts, times in seconds (None for the untimed words of a plain-text transcript).
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "blender_addon/module/bindings.h"
#include "core/common/input_error.h"
#include "core/text/frame_alignment.h"
#include "core/text/text_featuriser.h"
#include "core/text/transcript_io.h"
#include "core/model_inputs/text_featuriser_choice.h"

namespace gesturegen::python {

namespace {

std::vector<std::string> frame_words_from_python(const py::handle& words) {
  if (py::isinstance<py::str>(words) || !py::isinstance<py::sequence>(words))
    throw InputError("words", "", "must be a list of words, one per frame ('' or None for silence)");
  std::vector<std::string> frames;
  const auto sequence = py::reinterpret_borrow<py::sequence>(words);
  for (size_t i = 0; i < sequence.size(); ++i) {
    const py::handle item = sequence[i];
    if (item.is_none()) {
      frames.push_back(kPadToken);
    } else if (py::isinstance<py::str>(item)) {
      frames.push_back(item.cast<std::string>());
    } else {
      throw InputError("words", "[" + std::to_string(i) + "]", "must be a string or None");
    }
  }
  return frames;
}

}  // namespace

void bind_text(py::module_& m) {
  m.def(
      "read_transcript", [](const std::filesystem::path& path) { const TranscriptFile file = read_transcript(path);
        return transcript_dicts(file.words, file.has_times()); },
      py::arg("path"),
      "Reads a transcript: JSON [{'word','start','end'}] or {'words': [...]}, a Praat TextGrid (long or short "
      "text form, UTF-8 or UTF-16; the 'words' tier, else the first interval tier; silence dropped) or plain "
      "text, recognised by content, not extension. Returns a list of {'word', 'start', 'end'} dicts, times in "
      "seconds; for plain text start and end are None. Raises gesturegen.InputError naming the file.");
  m.def(
      "write_transcript",
      [](const std::filesystem::path& path, const py::object& transcript) {
        write_transcript_json(path, transcript_from_python(transcript));
      },
      py::arg("path"), py::arg("transcript"),
      "Writes a transcript (list of {'word', 'start', 'end'} dicts, seconds) as JSON, atomically.");
  m.def(
      "words_per_frame",
      [](const py::object& transcript, int frame_count, double fps) {
        return words_per_frame(transcript_from_python(transcript), frame_count, fps);
      },
      py::arg("transcript"), py::arg("frame_count"), py::arg("fps") = 15.0,
      "One word per frame: frame f (time f/fps s) takes the word whose [start, end) covers it, else '' "
      "(silence). Returns a list of frame_count strings.");
  m.def(
      "text_feature",
      [](const py::object& words, const std::string& featuriser) {
        const std::vector<std::string> frames = frame_words_from_python(words);
        TextFeature feature{};
        if (featuriser == "hashed") {
          feature = HashedTextFeaturiser().featurise(frames);
        } else if (featuriser == "minilm") {
          register_bundled_minilm();
          py::gil_scoped_release release;
          feature = text_featuriser_for(TextFeatures::MiniLM, "text_feature")->featurise(frames);
        } else {
          throw InputError("text_feature", "featuriser", "must be \"hashed\" or \"minilm\", got \"" + featuriser + "\"");
        }
        return to_numpy(std::vector<float>(feature.begin(), feature.end()));
      },
      py::arg("words"), py::arg("featuriser") = "hashed",
      "The text feature of a segment: words one per frame ('' or None for silence) → float32 (384,), unit "
      "length (all zeros when every frame is silent). featuriser='hashed' (words and bigrams hashed; "
      "deterministic across machines) or 'minilm' (the all-MiniLM-L6-v2 sentence embedding of the segment's "
      "words; raises InputError when its weights are not installed: scripts/setup.sh).");
}

}  // namespace gesturegen::python
