#pragma once
// The `gesturegen` Python module is assembled from one bind_*.cpp per area of the core.
// Conventions: numpy in, numpy out (float32, C-contiguous), no copies of large arrays where
// numpy can view C++ memory; C++ InputError → gesturegen.InputError (a ValueError subclass)
// carrying the same message, which names the file, the field and the problem.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "core/audio/audio_io.h"
#include "core/data/clip.h"
#include "core/gesture_dictionary/gesture_dictionary.h"
#include "core/skeleton/pose_sequence.h"
#include "core/text/timed_word.h"

namespace gesturegen {
struct NetworksLibrary;
}

namespace gesturegen::python {

namespace py = pybind11;

void bind_clip(py::module_& m);
void bind_metrics(py::module_& m);
void bind_text(py::module_& m);
void bind_retarget(py::module_& m);
void bind_audio(py::module_& m);
void bind_speech(py::module_& m);
void bind_dictionary(py::module_& m);
void bind_model(py::module_& m);

// (frames, 9, 3) float32 array that owns `poses` (moved in; no copy).
py::array_t<float> to_numpy(PoseSequence&& poses);

// Reads a (frames, 9, 3) or (frames, 27) array of direction vectors; `what` names it in errors.
PoseSequence pose_sequence_from_numpy(const py::handle& array, const char* what);

// read_clip's dict for a clip (dir_vecs moved into numpy, no copy): fps, skeleton, frame, audio,
// audio_offset_s, transcript, provenance, dir_vecs (frames, 9, 3).
py::dict clip_to_dict(Clip&& clip);

// A clip argument of a Python call: a .clip.json path (str or os.PathLike), or a dict as read_clip
// returns it (dir_vecs; fps and frame optional: 15 and 'dataset'). Vectors are checked as the
// clip reader checks them.
FramedPoses clip_from_argument(const py::handle& argument);

// A 1-D float32 array that owns `values` (moved in; no copy).
py::array_t<float> to_numpy(std::vector<float>&& values);

// A dictionary argument of a Python call: None (null), a GestureDictionary (copied, so the
// caller may change it meanwhile) or a .dict.json path (read and checked).
std::shared_ptr<const GestureDictionary> dictionary_from_argument(const py::handle& argument);

// Registers, once, the MiniLM weights the add-on's zip carries beside this module
// (assets/models/minilm) as a place to find them (text_featuriser_choice.h); every call that
// may featurise with MiniLM makes it first (bind_model.cpp).
void register_bundled_minilm();

// A 1-D array of samples (any numeric dtype, converted to float32); `what` names it in errors.
std::vector<float> samples_from_numpy(const py::handle& object, const char* what);

// Speech samples from Python: a 1-D (samples,) or 2-D (samples, channels) array of float32,
// float64 or int16 (scaled by 1/32768, as libsndfile reads 16-bit files), channels averaged
// (append_mixed_down), at `sample_rate` Hz. InputError("audio", …) for anything else.
MonoAudio audio_from_numpy(const py::handle& object, int sample_rate);

// Transcripts cross to and from Python as lists of {"word", "start", "end"} dicts, times in
// seconds; these two are the only places that build or read such a dict. `timed` false: start
// and end are None (the untimed words of a plain-text transcript).
py::list transcript_dicts(const Transcript& transcript, bool timed = true);
// Reads such a list; InputError naming the entry for anything else (a time that is None too).
Transcript transcript_from_python(const py::handle& transcript);

}  // namespace gesturegen::python
