# The Python module `gesturegen` (pybind11, for /usr/bin/python3 = Blender's Python 3.11).
# One bind_*.cpp per area of the core; module.cpp calls each.
file(GLOB GESTURE_PY_SOURCES CONFIGURE_DEPENDS module/*.cpp)
pybind11_add_module(gesturegen_python MODULE NO_EXTRAS ${GESTURE_PY_SOURCES})
set_target_properties(gesturegen_python PROPERTIES
  OUTPUT_NAME gesturegen
  LIBRARY_OUTPUT_DIRECTORY "${GESTUREGEN_PYTHON_DIR}")
target_link_libraries(gesturegen_python PRIVATE gesture_core gesture_retarget)
# Generation runs on the torch-free runtime inside gesture_core: the module links no libtorch
# and opens no networks library (core/networks/networks_library.h is for train, evaluate, bench).
