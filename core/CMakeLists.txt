# libgesture_core: everything that needs no libtorch (skeleton, audio, text, data, metrics).
# Sources are picked up per concern folder, so adding a file needs no edit here.
file(GLOB GESTURE_CORE_SOURCES CONFIGURE_DEPENDS
  common/*.cpp skeleton/*.cpp audio/*.cpp text/*.cpp speech/*.cpp data/*.cpp metrics/*.cpp image/*.cpp figure/*.cpp study/*.cpp)
add_library(gesture_core STATIC ${GESTURE_CORE_SOURCES})
target_include_directories(gesture_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gesture_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::SNDFILE PkgConfig::SAMPLERATE PkgConfig::ESPEAK_NG PkgConfig::UTF8PROC gesturegen_pocketsphinx fmt::fmt
          Threads::Threads ZLIB::ZLIB OpenEXR::OpenEXR)
target_compile_definitions(gesture_core PUBLIC
  GESTUREGEN_VERSION="${PROJECT_VERSION}"
  GESTUREGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_property(SOURCE speech/speech_model.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  GESTUREGEN_POCKETSPHINX_MODEL_DIR="${POCKETSPHINX_MODEL_DIR}")
gesturegen_warnings(gesture_core)

# libgesture_model: the neural parts. The only place that includes <torch/torch.h>
# (≈20 s per translation unit), so it gets a precompiled header.
file(GLOB GESTURE_MODEL_SOURCES CONFIGURE_DEPENDS model/*.cpp train/*.cpp generate/*.cpp bench/*.cpp)
if(GESTUREGEN_WITH_TORCH AND GESTURE_MODEL_SOURCES)
  add_library(gesture_model STATIC ${GESTURE_MODEL_SOURCES})
  target_link_libraries(gesture_model PUBLIC gesture_core PRIVATE ${TORCH_LIBRARIES})
  target_precompile_headers(gesture_model PRIVATE <torch/torch.h>)
  target_compile_definitions(gesture_model PUBLIC GESTUREGEN_HAVE_MODEL=1)
  gesturegen_warnings(gesture_model)
endif()

# The gesturegen CLI: parses and reports; the work lives in the libraries.
file(GLOB GESTURE_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(gesturegen ${GESTURE_CLI_SOURCES})
target_link_libraries(gesturegen PRIVATE gesture_core gesture_retarget CLI11::CLI11 fmt::fmt)
if(TARGET gesture_model)
  target_link_libraries(gesturegen PRIVATE gesture_model)
endif()
gesturegen_warnings(gesturegen)
