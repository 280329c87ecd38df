// Python: the generator (core/generate/clip_generation.h), present when the module is built with
// libtorch (GESTUREGEN_HAVE_MODEL). It runs in libgesturegen_networks.so, opened by the first
// load_model() (core/networks/networks_library.h): importing the module never loads libtorch.
//   load_model(path=None) -> Model      None: $GESTUREGEN_MODEL, else assets/models/demo.safetensors
//   Model.path                          the model file
//   Model.generate(audio=None, transcript=None, text=None, wav_path=None, transcribe=True,
//                  words_path=None) -> clip dict
// The clip dict has read_clip's keys: dir_vecs (frames, 9, 3) float32 in the DATASET frame
// (up −y), fps (15), skeleton, frame, audio (path or None), audio_offset_s, transcript,
// provenance. With text, the built-in voice speaks it and its WAV is written to wav_path (a
// temporary file when None); clip["audio"] is that path. Exactly one of audio / text.
// Audio whose transcript is plain text or missing is transcribed first (generation_transcript.h)
// unless transcribe=False: the timed words go to words_path (a temporary file when None) and
// clip["transcription"] says what happened ({"method", "words_path", "summary"}).
#if defined(GESTUREGEN_HAVE_MODEL)
#include <dlfcn.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <optional>
#include <pybind11/stl.h>

#include "blender_addon/module/bindings.h"
#include "core/audio/audio_io.h"
#include "core/common/input_error.h"
#include "core/generate/clip_generation.h"
#include "core/networks/networks_library.h"
#include "core/speech/generation_transcript.h"

namespace gesturegen::python {

namespace {

struct Model {
  std::filesystem::path path;
};

std::filesystem::path temporary_file(const std::string& suffix) {
  static std::atomic<int> counter{0};
  return std::filesystem::temp_directory_path() /
         ("gesturegen-speech-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + suffix);
}

}  // namespace

const NetworksLibrary& python_networks() {
  static const NetworksLibrary& library = [] () -> const NetworksLibrary& {
    const NetworksLibrary& opened = networks();
    // The Blender add-on's zip carries the MiniLM weights in assets/models/minilm beside this
    // module; look there too (text_featuriser_choice.h).
    Dl_info self{};
    if (::dladdr(reinterpret_cast<void*>(&temporary_file), &self) && self.dli_fname)
      opened.add_minilm_search_folder(std::filesystem::path(self.dli_fname).parent_path() / "assets" / "models" /
                                      "minilm");
    return opened;
  }();
  return library;
}

void bind_model(py::module_& m) {
  py::class_<Model>(m, "Model", "A gesture model file; generate() runs it on speech.")
      .def_property_readonly("path", [](const Model& model) { return model.path.string(); })
      .def(
          "generate",
          [](const Model& model, std::optional<std::string> audio, std::optional<std::string> transcript,
             std::optional<std::string> text, std::optional<std::string> wav_path, bool transcribe,
             std::optional<std::string> words_path) {
            ClipRequest request;
            request.model = model.path;
            if (audio) request.audio = *audio;
            if (transcript) request.transcript = *transcript;
            if (text) request.text = *text;
            if (audio && text) throw InputError("generate", "text", "give audio or text, not both");
            if (!audio && !text) throw InputError("generate", "audio", "give audio (and a transcript) or text");
            GeneratedClip generated;
            std::optional<GenerationTranscript> transcribed;
            {
              py::gil_scoped_release release;
              if (request.audio && transcribe) {
                transcribed = transcribe_for_generation(
                    *request.audio, request.transcript,
                    words_path ? std::filesystem::path(*words_path) : temporary_file(".words.json"));
                if (transcribed) request.transcript = transcribed->words_path;
              }
              generated = python_networks().generate_clip(request);
              if (generated.speech) {
                const std::filesystem::path wav = wav_path ? std::filesystem::path(*wav_path) : temporary_file(".wav");
                write_wav(wav, *generated.speech);
                generated.clip.audio = AudioReference{std::filesystem::absolute(wav).string(), 0.0};
              } else if (audio) {
                generated.clip.audio = AudioReference{std::filesystem::absolute(*audio).string(), 0.0};
              }
            }
            py::dict clip = clip_to_dict(std::move(generated.clip));
            if (transcribed) {
              py::dict transcription;
              transcription["method"] = to_string(transcribed->transcription.method);
              transcription["words_path"] = std::filesystem::absolute(transcribed->words_path).string();
              transcription["summary"] = transcribed->transcription.summary();
              clip["transcription"] = transcription;
            }
            return clip;
          },
          py::arg("audio") = py::none(), py::arg("transcript") = py::none(), py::arg("text") = py::none(),
          py::arg("wav_path") = py::none(), py::arg("transcribe") = true, py::arg("words_path") = py::none(),
          "Generates a clip (dataset frame, 15 fps) for speech audio (+ transcript) or for text spoken by "
          "the built-in voice (its WAV written to wav_path or a temporary file). Audio whose transcript is "
          "plain text or missing is transcribed first unless transcribe=False (the script aligned, or the "
          "words recognised; the timed words written to words_path or a temporary file, and "
          "clip['transcription'] = {'method', 'words_path', 'summary'}). Returns read_clip's dict.");
  m.def(
      "load_model",
      [](std::optional<std::string> path) {
        // Here, not at import, the networks library (libtorch) is opened: enabling the add-on
        // and torch-free calls stay instant.
        const NetworksLibrary& library = python_networks();
        Model model{path ? std::filesystem::path(*path) : library.default_model_path()};
        if (!std::filesystem::is_regular_file(model.path))
          throw InputError(model.path.string(), "", "is not a model file (does not exist)");
        return model;
      },
      py::arg("path") = py::none(),
      "A model by path (None: $GESTUREGEN_MODEL, else the bundled assets/models/demo.safetensors). "
      "Opens the networks library (libtorch) on its first call; the file is checked (format version, "
      "architecture) when generate() loads it.");
}

}  // namespace gesturegen::python
#endif  // GESTUREGEN_HAVE_MODEL
