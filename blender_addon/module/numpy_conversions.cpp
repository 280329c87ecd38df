#include <string>

#include "blender_addon/module/bindings.h"
#include "core/audio/audio_io.h"
#include "core/common/input_error.h"

namespace gesturegen::python {

std::vector<float> samples_from_numpy(const py::handle& object, const char* what) {
  auto array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!array) throw InputError(what, "", "must be a 1-D array of numbers");
  if (array.ndim() != 1)
    throw InputError(what, "shape", "has " + std::to_string(array.ndim()) + " dimensions but must be 1-D (samples,)");
  return std::vector<float>(array.data(), array.data() + array.size());
}

MonoAudio audio_from_numpy(const py::handle& object, int sample_rate) {
  if (!py::isinstance<py::array>(object)) throw InputError("audio", "", "must be a file path or a numpy array of samples");
  const auto given = py::reinterpret_borrow<py::array>(object);
  const char kind = given.dtype().kind();
  const bool int16 = kind == 'i' && given.dtype().itemsize() == 2;
  if (kind != 'f' && !int16)
    throw InputError("audio", "dtype", "must be float32, float64 or int16 samples, got " +
                                           py::str(given.dtype()).cast<std::string>());
  if (given.ndim() != 1 && given.ndim() != 2)
    throw InputError("audio", "shape", "has " + std::to_string(given.ndim()) +
                                           " dimensions but must be (samples,) or (samples, channels)");
  // int16 is scaled to [-1, 1) by 1/32768, as libsndfile reads a 16-bit file, so an array and
  // the WAV holding the same numbers give the same speech.
  auto floats = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(given);
  std::vector<float> scaled(floats.data(), floats.data() + floats.size());
  if (int16)
    for (float& value : scaled) value /= 32768.0f;
  const size_t channels = given.ndim() == 2 ? size_t(given.shape(1)) : 1;
  MonoAudio audio;
  audio.sample_rate = sample_rate;
  if (channels == 0) throw InputError("audio", "shape", "has no channels");
  append_mixed_down(audio.samples, scaled.data(), scaled.size() / channels, int(channels), "audio");
  return audio;
}

py::list transcript_dicts(const Transcript& transcript, bool timed) {
  py::list out;
  for (const TimedWord& w : transcript) {
    py::dict word;
    word["word"] = w.word;
    word["start"] = timed ? py::object(py::float_(w.start_s)) : py::none();
    word["end"] = timed ? py::object(py::float_(w.end_s)) : py::none();
    out.append(word);
  }
  return out;
}

namespace {

double time_from_python(const py::dict& entry, const char* key, const std::string& field) {
  if (!entry.contains(key)) throw InputError("transcript", field + "." + key, "is missing");
  const py::handle value = entry[key];
  if (value.is_none())
    throw InputError("transcript", field + "." + key,
                     "is None: the words have no times (a plain-text transcript; time it with the voice first)");
  if (!py::isinstance<py::float_>(value) && !py::isinstance<py::int_>(value))
    throw InputError("transcript", field + "." + key, "must be a number of seconds");
  return value.cast<double>();
}

}  // namespace

Transcript transcript_from_python(const py::handle& transcript) {
  if (py::isinstance<py::str>(transcript) || !py::isinstance<py::sequence>(transcript))
    throw InputError("transcript", "", "must be a list of {\"word\", \"start\", \"end\"} dicts");
  Transcript words;
  const auto sequence = py::reinterpret_borrow<py::sequence>(transcript);
  for (size_t i = 0; i < sequence.size(); ++i) {
    const std::string field = "[" + std::to_string(i) + "]";
    const py::handle item = sequence[i];
    if (!py::isinstance<py::dict>(item))
      throw InputError("transcript", field, "must be a dict {\"word\", \"start\", \"end\"}");
    const auto entry = py::reinterpret_borrow<py::dict>(item);
    if (!entry.contains("word") || !py::isinstance<py::str>(entry["word"]))
      throw InputError("transcript", field + ".word", "must be a string");
    words.push_back({entry["word"].cast<std::string>(), time_from_python(entry, "start", field),
                     time_from_python(entry, "end", field)});
  }
  return words;
}

py::array_t<float> to_numpy(PoseSequence&& poses) {
  auto* owned = new PoseSequence(std::move(poses));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<PoseSequence*>(p); });
  const py::ssize_t frames = owned->rows();
  return py::array_t<float>({frames, py::ssize_t(9), py::ssize_t(3)},
                            {py::ssize_t(27 * sizeof(float)), py::ssize_t(3 * sizeof(float)),
                             py::ssize_t(sizeof(float))},
                            owned->data(), free_when_done);
}

py::array_t<float> to_numpy(std::vector<float>&& values) {
  auto* owned = new std::vector<float>(std::move(values));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<float>*>(p); });
  return py::array_t<float>({py::ssize_t(owned->size())}, {py::ssize_t(sizeof(float))},
                            owned->data(), free_when_done);
}

PoseSequence pose_sequence_from_numpy(const py::handle& object, const char* what) {
  auto array = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(object);
  if (!array) throw InputError(what, "", "must be an array of numbers");
  const bool frames_bones_xyz = array.ndim() == 3 && array.shape(1) == 9 && array.shape(2) == 3;
  const bool frames_flat = array.ndim() == 2 && array.shape(1) == 27;
  if (!frames_bones_xyz && !frames_flat) {
    std::string shape = "(";
    for (py::ssize_t i = 0; i < array.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(array.shape(i));
    throw InputError(what, "shape", "is " + shape + ") but must be (frames, 9, 3) or (frames, 27)");
  }
  PoseSequence poses(array.shape(0), 27);
  std::copy(array.data(), array.data() + array.size(), poses.data());
  return poses;
}

}  // namespace gesturegen::python
