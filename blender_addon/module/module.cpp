#include "blender_addon/module/bindings.h"
#include "core/common/input_error.h"

PYBIND11_MODULE(gesturegen, m) {
  using namespace gesturegen::python;
  m.doc() = "gesturegen: co-speech gestures from speech audio and word-timed text";
  m.attr("__version__") = GESTUREGEN_VERSION;
  py::register_exception<gesturegen::InputError>(m, "InputError", PyExc_ValueError);
  bind_clip(m);
  bind_metrics(m);
  bind_text(m);
  bind_retarget(m);
  bind_audio(m);
  bind_speech(m);
  bind_dictionary(m);
  bind_model(m);
}
