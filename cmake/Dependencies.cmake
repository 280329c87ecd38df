# Every dependency is a Debian 12 package installed by scripts/setup.sh (DESIGN §2).
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# The inference runtime's matrix products (core/runtime) go to OpenBLAS through Eigen's BLAS
# back end (EIGEN_USE_BLAS): it picks its kernels for the CPU it runs on (SSE to AVX-512) and
# uses every core, where Eigen's own products are compiled for the build's baseline ISA only.
set(BLA_VENDOR OpenBLAS)
find_package(BLAS REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(OpenEXR 3 REQUIRED)
find_package(ZLIB REQUIRED)        # PNG figures and charts (core/image)
pkg_check_modules(SNDFILE REQUIRED IMPORTED_TARGET sndfile)
pkg_check_modules(SAMPLERATE REQUIRED IMPORTED_TARGET samplerate)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)  # the log-Mel front end's FFT (core/audio/real_fft.h)

pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
pkg_check_modules(UTF8PROC REQUIRED IMPORTED_TARGET libutf8proc)  # Unicode data for the WordPiece tokenizer
# CMU PocketSphinx 5prealpha (Debian 12) and its US-English model: alignment and recognition
# (core/speech). pkg-config's modeldir tells where pocketsphinx-en-us put the model.
# Debian's pocketsphinx.pc names /usr/include/sphinxbase, which does not exist (the headers are
# under the multiarch folder), so the imported target is built from the folders that do.
pkg_check_modules(POCKETSPHINX REQUIRED pocketsphinx)
pkg_get_variable(POCKETSPHINX_MODEL_DIR pocketsphinx modeldir)
set(POCKETSPHINX_EXISTING_INCLUDE_DIRS "")
foreach(dir IN LISTS POCKETSPHINX_INCLUDE_DIRS)
  if(EXISTS "${dir}")
    list(APPEND POCKETSPHINX_EXISTING_INCLUDE_DIRS "${dir}")
  endif()
endforeach()
add_library(gesturegen_pocketsphinx INTERFACE)
target_include_directories(gesturegen_pocketsphinx SYSTEM INTERFACE ${POCKETSPHINX_EXISTING_INCLUDE_DIRS})
target_link_directories(gesturegen_pocketsphinx INTERFACE ${POCKETSPHINX_LIBRARY_DIRS})
target_link_libraries(gesturegen_pocketsphinx INTERFACE ${POCKETSPHINX_LIBRARIES})

# pybind11 from PyPI (tools/venvs/packaging, made by scripts/setup.sh): Debian's 2.10 predates
# CPython 3.13, and one pybind11 builds both modules (blender_addon/CMakeLists.txt). The module
# must target Blender's Python, /usr/bin/python3 (3.11): the pyenv python3 on PATH breaks
# pybind11's interpreter finder.
if(NOT PYTHON_EXECUTABLE)
  set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python the module is built for")
endif()
file(GLOB GESTUREGEN_PYBIND11_DIRS
     "${PROJECT_SOURCE_DIR}/tools/venvs/packaging/lib/python3*/site-packages/pybind11/share/cmake/pybind11")
find_package(pybind11 3.1 CONFIG REQUIRED HINTS ${GESTUREGEN_PYBIND11_DIRS})

if(GESTUREGEN_WITH_TORCH)
  find_package(Torch REQUIRED)
  # hnswlib (header-only, libhnswlib-dev): the dictionary's approximate nearest-neighbour index.
  find_path(HNSWLIB_INCLUDE_DIR hnswlib/hnswlib.h REQUIRED)
  # Gloo (libgloo-dev): the collectives under libtorch's c10d ProcessGroupGloo, which
  # core/train/data_parallel.cpp includes; Debian's libtorch links libgloo.so.0 but ships no
  # Gloo headers.
  find_path(GLOO_INCLUDE_DIR gloo/allreduce.h REQUIRED)
  find_library(GLOO_LIBRARY gloo REQUIRED)
endif()

if(GESTUREGEN_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
