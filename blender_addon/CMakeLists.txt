# The Python module `gesturegen` (pybind11), built twice from the same sources for the two
# CPython ABIs Blender ships: 3.11 (Blender 4.2–5.0, and /usr/bin/python3 on Debian 12, where the
# tests import it) and 3.13 (Blender 5.1+). The two files differ only in their ABI suffix, so
# both sit side by side in the extension and each Blender's import picks its own.
# One bind_*.cpp per area of the core; module.cpp calls each.
file(GLOB GESTURE_PY_SOURCES CONFIGURE_DEPENDS module/*.cpp)
pybind11_add_module(gesturegen_python MODULE NO_EXTRAS ${GESTURE_PY_SOURCES})
set_target_properties(gesturegen_python PROPERTIES
  OUTPUT_NAME gesturegen
  LIBRARY_OUTPUT_DIRECTORY "${GESTUREGEN_PYTHON_DIR}")
target_link_libraries(gesturegen_python PRIVATE gesture_core gesture_retarget)
# Generation runs on the torch-free runtime inside gesture_core: the module links no libtorch
# and opens no networks library (core/networks/networks_library.h is for train, evaluate, bench).

# CPython 3.13: no interpreter of that version on Debian 12, only its headers
# (scripts/setup_python313_headers.sh). An extension module needs nothing more: it links no
# libpython, the interpreter that imports it provides the symbols.
set(GESTUREGEN_PYTHON313_INCLUDE "${PROJECT_SOURCE_DIR}/tools/python3.13/include"
    CACHE PATH "CPython 3.13 headers (python3.13/Python.h below it) for the Blender 5.1+ module")
if(EXISTS "${GESTUREGEN_PYTHON313_INCLUDE}/python3.13/Python.h")
  add_library(gesturegen_python313 MODULE ${GESTURE_PY_SOURCES})
  target_include_directories(gesturegen_python313 SYSTEM PRIVATE
    "${GESTUREGEN_PYTHON313_INCLUDE}/python3.13"
    "${GESTUREGEN_PYTHON313_INCLUDE}")   # its pyconfig.h includes x86_64-linux-gnu/python3.13/pyconfig.h
  target_link_libraries(gesturegen_python313 PRIVATE pybind11::headers gesture_core gesture_retarget)
  set_target_properties(gesturegen_python313 PROPERTIES
    PREFIX "" OUTPUT_NAME gesturegen SUFFIX ".cpython-313-x86_64-linux-gnu.so"
    CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON   # as pybind11_add_module does
    LIBRARY_OUTPUT_DIRECTORY "${GESTUREGEN_PYTHON_DIR}")
else()
  message(WARNING "No CPython 3.13 headers in ${GESTUREGEN_PYTHON313_INCLUDE} (scripts/setup.sh fetches them): "
                  "the module for Blender 5.1+ is not built")
endif()
