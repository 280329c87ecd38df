cmake_minimum_required(VERSION 3.25)
project(gesturegen VERSION 0.1.0 LANGUAGES C CXX)

# Release unless the user asks otherwise: training and benchmarks are meaningless in Debug.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)   # everything also links into the Python module
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
  set(CMAKE_CXX_COMPILER_LAUNCHER "${CCACHE_PROGRAM}")
endif()

# The contract of DESIGN §8: build/bin/gesturegen and build/python/gesturegen*.so.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bin")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/lib")
set(GESTUREGEN_PYTHON_DIR "${CMAKE_BINARY_DIR}/python")

option(GESTUREGEN_BUILD_TESTS "Build the unit and integration tests" ON)
option(GESTUREGEN_WITH_TORCH "Build the neural models (needs libtorch)" ON)
# Hostile-input builds (docs/robustness.md): AddressSanitizer + UndefinedBehaviorSanitizer over
# everything, and libFuzzer targets for every reader of outside data (clang only; implies the
# sanitizers). Both leave out the Python module, which an instrumented build cannot load into an
# uninstrumented interpreter.
option(GESTUREGEN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GESTUREGEN_FUZZ "Build the libFuzzer targets in tests/fuzz (needs clang; implies GESTUREGEN_SANITIZE)" OFF)

include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)
include(cmake/Sanitizers.cmake)

add_subdirectory(core)
add_subdirectory(retarget)
if(NOT GESTUREGEN_SANITIZE)
  add_subdirectory(blender_addon)
endif()

if(GESTUREGEN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
