// Python: the generator (core/generate/clip_generation.h) on gesturegen's torch-free runtime
// (core/runtime), in every build: the module never loads libtorch.
//   load_model(path=None, device="cpu") -> Model   opens the file now (a bad one raises here);
//                                      None: $GESTUREGEN_MODEL, else assets/models/demo.safetensors
//   Model.path                          the model file
//   Model.generate(audio=None, transcript=None, text=None, wav_path=None, transcribe=True,
//                  words_path=None, sample_rate=None, words=None, script=None, memory_strength=1,
//                  dictionary=None) -> clip dict
// The speech is one value (core/speech/speech.h) whichever way it comes:
//   audio        a file path, or a numpy array (samples,) or (samples, channels) of float32,
//                float64 or int16 at sample_rate Hz (resampled to 16 kHz, channels averaged);
//   its words    transcript (a file: timed, or plain text to align), words (timed
//                [{"word", "start", "end"}] dicts) or script (the words as a string, aligned);
//                none of them: recognised, unless transcribe=False;
//   text         spoken by the built-in voice instead of audio.
// The clip dict has read_clip's keys: dir_vecs (frames, 9, 3) float32 in the DATASET frame
// (up −y), fps (15), skeleton, frame, audio (path or None), audio_offset_s, transcript,
// provenance. Speech that exists only in memory is written to wav_path when given (the voice's
// to a temporary file otherwise, for Blender's sound strip); clip["audio"] is that file. Words
// the call aligned or recognised go to words_path when given, and clip["transcription"] says
// what happened ({"method", "words_path" (or None), "summary"}). No other file is written.
#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <mutex>
#include <filesystem>
#include <optional>
#include <pybind11/stl.h>

#include "blender_addon/module/bindings.h"
#include "core/audio/audio_io.h"
#include "core/common/input_error.h"
#include "core/generate/clip_generation.h"
#include "core/model_inputs/text_featuriser_choice.h"
#include "core/speech/speech.h"
#include "core/text/transcript_io.h"

namespace gesturegen::python {

namespace {

struct Model {
  std::filesystem::path path;
  std::shared_ptr<GenerationModel> opened;
};

std::filesystem::path temporary_file(const std::string& suffix) {
  static std::atomic<int> counter{0};
  return std::filesystem::temp_directory_path() /
         ("gesturegen-speech-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + suffix);
}

// The call's arguments as one request; check_speech_request then judges it as for the CLI.
SpeechRequest python_speech_request(const py::object& audio, std::optional<std::string> transcript,
                                    std::optional<std::string> text, bool transcribe,
                                    std::optional<int> sample_rate, const py::object& words,
                                    std::optional<std::string> script) {
  SpeechRequest request;
  if (py::isinstance<py::str>(audio)) {
    if (sample_rate) throw InputError("generate", "sample_rate", "is for audio given as an array, not a file path");
    request.audio_file = audio.cast<std::string>();
  } else if (!audio.is_none()) {
    if (!sample_rate) throw InputError("generate", "sample_rate", "is needed with audio given as an array");
    request.audio_samples = audio_from_numpy(audio, *sample_rate);
  }
  if (transcript) request.transcript = *transcript;
  if (!words.is_none()) request.words = transcript_from_python(words);
  if (script) request.script = *script;
  if (text) request.text = *text;
  request.transcribe = transcribe;
  return request;
}

// The clip's audio file: the one the speech was read from, else the in-memory speech written to
// wav_path (the voice's to a temporary file when wav_path is None); None for an array without one.
std::optional<std::filesystem::path> audio_file_for_clip(const Speech& speech, const SpeechRequest& request,
                                                         const std::optional<std::string>& wav_path) {
  if (speech.audio_file) return std::filesystem::absolute(*speech.audio_file);
  if (!wav_path && !request.text) return std::nullopt;
  const std::filesystem::path wav = wav_path ? std::filesystem::path(*wav_path) : temporary_file(".wav");
  write_wav(wav, speech.audio);
  return std::filesystem::absolute(wav);
}

py::dict transcription_dict(const Transcription& transcription, const std::optional<std::string>& words_path) {
  py::dict result;
  result["method"] = to_string(transcription.method);
  result["words_path"] = words_path ? py::object(py::str(std::filesystem::absolute(*words_path).string())) : py::none();
  result["summary"] = transcription.summary();
  return result;
}

}  // namespace

void register_bundled_minilm() {
  static std::once_flag registered;
  std::call_once(registered, [] {
    Dl_info self{};
    if (::dladdr(reinterpret_cast<void*>(&temporary_file), &self) && self.dli_fname)
      add_minilm_search_folder(std::filesystem::path(self.dli_fname).parent_path() / "assets" / "models" / "minilm");
  });
}

void bind_model(py::module_& m) {
  py::class_<Model>(m, "Model", "A gesture model file, opened; generate() runs it on speech.")
      .def_property_readonly("path", [](const Model& model) { return model.path.string(); })
      .def(
          "generate",
          [](const Model& model, const py::object& audio, std::optional<std::string> transcript,
             std::optional<std::string> text, std::optional<std::string> wav_path, bool transcribe,
             std::optional<std::string> words_path, std::optional<int> sample_rate, const py::object& words,
             std::optional<std::string> script, float memory_strength, const py::object& dictionary) {
            const SpeechRequest request =
                python_speech_request(audio, transcript, text, transcribe, sample_rate, words, script);
            check_speech_request(request);
            GenerationSettings settings;
            settings.memory_strength = memory_strength;
            settings.dictionary = dictionary_from_argument(dictionary);
            Speech speech;
            Clip clip;
            {
              py::gil_scoped_release release;
              speech = read_speech(request);
              if (speech.transcription && words_path) write_transcript_json(*words_path, speech.words);
              clip = generate_clip(*model.opened, speech, settings);
              if (const auto file = audio_file_for_clip(speech, request, wav_path))
                clip.audio = AudioReference{file->string(), 0.0};
            }
            py::dict result = clip_to_dict(std::move(clip));
            if (speech.transcription) result["transcription"] = transcription_dict(*speech.transcription, words_path);
            return result;
          },
          py::arg("audio") = py::none(), py::arg("transcript") = py::none(), py::arg("text") = py::none(),
          py::arg("wav_path") = py::none(), py::arg("transcribe") = true, py::arg("words_path") = py::none(),
          py::arg("sample_rate") = py::none(), py::arg("words") = py::none(), py::arg("script") = py::none(),
          py::arg("memory_strength") = 1.0f, py::arg("dictionary") = py::none(),
          "Generates a clip (dataset frame, 15 fps) for speech: audio (a file path, or a numpy array "
          "(samples,) or (samples, channels) of float32/float64/int16 at sample_rate Hz) with its words "
          "(transcript: a timed or plain-text file; words: timed [{'word', 'start', 'end'}] dicts; script: "
          "the words as a string), or text spoken by the built-in voice. Audio without timed words is "
          "transcribed unless transcribe=False (the script aligned, or the words recognised; written to "
          "words_path when given; clip['transcription'] = {'method', 'words_path', 'summary'}). Speech "
          "held only in memory is written to wav_path when given (the voice's to a temporary file "
          "otherwise). memory_strength (0 to 1): how strongly a gesture-memory model follows the gestures "
          "it retrieves for the words (other models refuse any value but 1). dictionary: a GestureDictionary or a "
          ".dict.json path whose entries play where their phrases are spoken (provenance['gesture_dictionary'] "
          "says what played). Returns read_clip's dict.");
  m.def(
      "load_model",
      [](std::optional<std::string> path, const std::string& device) {
        register_bundled_minilm();
        Model model{path ? std::filesystem::path(*path) : default_model_path(), nullptr};
        py::gil_scoped_release release;
        model.opened = open_generation_model(model.path, device);
        return model;
      },
      py::arg("path") = py::none(), py::arg("device") = "cpu",
      "Opens a model file (None: $GESTUREGEN_MODEL, else the bundled assets/models/demo.safetensors) for "
      "generation on gesturegen's torch-free runtime (device: 'cpu', the one choice). Raises "
      "gesturegen.InputError naming the file for a missing or bad model.");
}

}  // namespace gesturegen::python
