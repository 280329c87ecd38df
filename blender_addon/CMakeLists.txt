# The Python module `gesturegen` (pybind11, for /usr/bin/python3 = Blender's Python 3.11).
# One bind_*.cpp per area of the core; module.cpp calls each.
file(GLOB GESTURE_PY_SOURCES CONFIGURE_DEPENDS module/*.cpp)
pybind11_add_module(gesturegen_python MODULE NO_EXTRAS ${GESTURE_PY_SOURCES})
set_target_properties(gesturegen_python PROPERTIES
  OUTPUT_NAME gesturegen
  LIBRARY_OUTPUT_DIRECTORY "${GESTUREGEN_PYTHON_DIR}")
target_link_libraries(gesturegen_python PRIVATE gesture_core gesture_retarget)
if(TARGET gesturegen_networks)
  # load_model() and Model.generate() open libgesturegen_networks.so (and so libtorch) on first
  # use: `import gesturegen` stays torch-free (core/networks/networks_library.h).
  target_compile_definitions(gesturegen_python PRIVATE GESTUREGEN_HAVE_MODEL=1)
  add_dependencies(gesturegen_python gesturegen_networks)
endif()
