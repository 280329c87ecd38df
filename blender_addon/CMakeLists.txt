# The Python module `gesturegen` (pybind11, for /usr/bin/python3 = Blender's Python 3.11).
# One bind_*.cpp per area of the core; module.cpp calls each.
file(GLOB GESTURE_PY_SOURCES CONFIGURE_DEPENDS module/*.cpp)
pybind11_add_module(gesturegen_python MODULE NO_EXTRAS ${GESTURE_PY_SOURCES})
set_target_properties(gesturegen_python PROPERTIES
  OUTPUT_NAME gesturegen
  LIBRARY_OUTPUT_DIRECTORY "${GESTUREGEN_PYTHON_DIR}")
target_link_libraries(gesturegen_python PRIVATE gesture_core gesture_retarget)
if(TARGET gesture_model)
  target_link_libraries(gesturegen_python PRIVATE gesture_model)
endif()
