// gesturegen.load_audio / log_mel / speak / write_wav: the audio front end for Python.
// Arrays out are float32 views of C++ memory (no copy); arrays in may be any numeric dtype.
#include <pybind11/stl.h>

#include <string>
#include <vector>

#include "blender_addon/module/bindings.h"
#include "core/audio/audio_io.h"
#include "core/audio/log_mel.h"
#include "core/audio/voice.h"
#include "core/common/input_error.h"
#include "core/common/input_warning.h"

namespace gesturegen::python {

void bind_audio(py::module_& m) {
  m.attr("SAMPLE_RATE") = kModelSampleRate;

  m.def(
      "load_audio",
      [](const std::string& path) {
        MonoAudio audio;
        std::vector<std::string> warnings;  // a cut-short WAV: raised as Python warnings below
        {
          py::gil_scoped_release release;
          const ScopedInputWarningSink collect([&](const std::string& message) { warnings.push_back(message); });
          audio = load_audio(path);
        }
        for (const std::string& warning : warnings)
          if (PyErr_WarnEx(PyExc_UserWarning, warning.c_str(), 1) < 0) throw py::error_already_set();
        return to_numpy(std::move(audio.samples));
      },
      py::arg("path"),
      "Reads any audio file libsndfile reads (WAV, FLAC, OGG, …; any channels and rate) as a float32 "
      "array of 16 kHz mono samples (channels averaged, resampled with libsamplerate's best sinc). "
      "Raises gesturegen.InputError naming the file when it is missing, unreadable, empty or holds NaN; "
      "a WAV cut short of what its header declares is read with a UserWarning saying so.");

  m.def(
      "log_mel",
      [](const py::object& samples) {
        const std::vector<float> input = samples_from_numpy(samples, "samples");
        LogMelSpectrogram spectrogram;
        {
          py::gil_scoped_release release;
          spectrogram = log_mel(input);
        }
        const py::ssize_t mels = spectrogram.mels, frames = spectrogram.frames;
        // to_numpy owns the values; reshape gives a (mels, frames) view of the same memory.
        py::array flat = to_numpy(std::move(spectrogram.values));
        return flat.attr("reshape")(mels, frames);
      },
      py::arg("samples"),
      "librosa-compatible log-Mel of 16 kHz mono samples (DESIGN §8): n_fft 1024, hop 512, 128 Slaney "
      "mels 0–8 kHz, power 2, centred with reflect padding, dB relative to the maximum with an 80 dB "
      "floor. Returns float32 (128, 1 + len(samples) // 512). Any numeric 1-D array is accepted.");

  m.def(
      "speak",
      [](const std::string& text, const std::string& voice, int words_per_minute, int pitch) {
        SpokenText spoken;
        {
          py::gil_scoped_release release;
          spoken = speak(text, VoiceSettings{voice, words_per_minute, pitch});
        }
        py::dict result;
        result["sample_rate"] = spoken.audio.sample_rate;
        result["samples"] = to_numpy(std::move(spoken.audio.samples));
        result["transcript"] = transcript_dicts(spoken.transcript);
        return result;
      },
      py::arg("text"), py::arg("voice") = "en-us", py::arg("words_per_minute") = 160, py::arg("pitch") = 50,
      "Speaks text with the built-in espeak-ng voice. Returns {'samples': float32 16 kHz mono, "
      "'sample_rate': 16000, 'transcript': [{'word', 'start', 'end'}]} with times in seconds. "
      "Deterministic. Raises gesturegen.InputError for empty text, an unknown voice, or a rate "
      "(80–450 wpm) or pitch (0–100) out of range.");

  m.def(
      "write_wav",
      [](const std::string& path, const py::object& samples, int sample_rate) {
        MonoAudio audio;
        audio.samples = samples_from_numpy(samples, "samples");
        audio.sample_rate = sample_rate;
        py::gil_scoped_release release;
        write_wav(path, audio);
      },
      py::arg("path"), py::arg("samples"), py::arg("sample_rate") = kModelSampleRate,
      "Writes mono samples as a 16-bit PCM WAV file, atomically (values beyond ±1 are clipped). "
      "Raises gesturegen.InputError for NaN samples or a missing folder; an existing file is then kept.");
}

}  // namespace gesturegen::python
