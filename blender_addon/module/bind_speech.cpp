// gesturegen.transcribe: word timings from speech audio (core/speech) for Python — a script
// aligned to the speech, or the words recognised when there is none.
#include <pybind11/stl.h>

#include <optional>
#include <string>
#include <vector>

#include "blender_addon/module/bindings.h"
#include "core/audio/audio_io.h"
#include "core/common/input_error.h"
#include "core/speech/transcription.h"
#include "core/text/plain_text_words.h"

namespace gesturegen::python {

namespace {

const char* source_name(PronunciationSource source) {
  switch (source) {
    case PronunciationSource::Dictionary: return "dictionary";
    case PronunciationSource::LetterToSound: return "letter-to-sound";
    case PronunciationSource::None: return "gap";
  }
  return "";
}

std::vector<float> speech_from_python(const py::object& samples_or_path, int sample_rate) {
  const py::module_ os = py::module_::import("os");
  if (py::isinstance<py::str>(samples_or_path) || py::isinstance(samples_or_path, os.attr("PathLike"))) {
    const std::string path = py::str(os.attr("fspath")(samples_or_path));
    py::gil_scoped_release release;
    return load_audio(path).samples;
  }
  MonoAudio audio;
  audio.samples = samples_from_numpy(samples_or_path, "samples");
  audio.sample_rate = sample_rate;
  if (sample_rate <= 0) throw InputError("sample_rate", "", "must be a positive number of Hz");
  if (sample_rate == kModelSampleRate) return std::move(audio.samples);
  py::gil_scoped_release release;
  return resample(audio, kModelSampleRate).samples;
}

std::optional<std::vector<std::string>> script_from_python(const py::object& text) {
  if (text.is_none()) return std::nullopt;
  if (py::isinstance<py::str>(text)) {
    const std::string utf8 = text.cast<std::string>();
    return plain_text_words(utf8);
  }
  if (!py::isinstance<py::sequence>(text)) throw InputError("text", "", "must be None, a string or a list of words");
  std::vector<std::string> words;
  const auto sequence = py::reinterpret_borrow<py::sequence>(text);
  for (size_t i = 0; i < sequence.size(); ++i) {
    if (!py::isinstance<py::str>(sequence[i])) throw InputError("text", "[" + std::to_string(i) + "]", "must be a string");
    for (const std::string& w : plain_text_words(sequence[i].cast<std::string>())) words.push_back(w);
  }
  return words;
}

}  // namespace

void bind_speech(py::module_& m) {
  m.def(
      "transcribe",
      [](const py::object& samples_or_path, const py::object& text, int sample_rate) {
        const std::vector<float> samples = speech_from_python(samples_or_path, sample_rate);
        const std::optional<std::vector<std::string>> script = script_from_python(text);
        Transcription t;
        {
          py::gil_scoped_release release;
          t = transcribe_speech(samples, script, "text");
        }
        py::dict result;
        result["method"] = to_string(t.method);
        py::list words = transcript_dicts(t.words);
        for (size_t i = 0; i < t.aligned.size(); ++i)
          words[i].attr("__setitem__")("source", source_name(t.aligned[i].source));
        result["words"] = words;
        result["summary"] = t.summary();
        result["duration"] = t.audio_duration_s;
        return result;
      },
      py::arg("samples_or_path"), py::arg("text") = py::none(), py::arg("sample_rate") = kModelSampleRate,
      "Word timings from US-English speech (CMU PocketSphinx). samples_or_path: an audio file (any format, "
      "rate and channels load_audio reads) or a 1-D array of mono samples at sample_rate Hz. text: the "
      "script (a string, or a list of words) to align to the speech in one pass, checked against the "
      "sound (a script that does not belong to the speech is refused); None: recognise the words. Returns {'method': 'aligned'|'recognised', 'words': "
      "[{'word', 'start', 'end'(, 'source')}] (seconds; source for aligned words: 'dictionary', "
      "'letter-to-sound' or 'gap'), 'summary': [lines], 'duration': seconds}. Deterministic. Raises "
      "gesturegen.InputError for empty audio and for a script that does not match the speech (saying where).");
}

}  // namespace gesturegen::python
