# libgesture_core: everything that needs no libtorch (skeleton, audio, text, data, metrics).
# Sources are picked up per concern folder, so adding a file needs no edit here.
file(GLOB GESTURE_CORE_SOURCES CONFIGURE_DEPENDS
  common/*.cpp skeleton/*.cpp gesture_memory/*.cpp gesture_dictionary/*.cpp runtime/*.cpp audio/*.cpp text/*.cpp speech/*.cpp data/*.cpp metrics/*.cpp image/*.cpp figure/*.cpp study/*.cpp)
# The torch-free files of the model folders, compiled into gesture_core and left out of
# gesture_model: the model config and what a model file holds (core/runtime reads them, the fuzz
# targets too), the text featuriser a model reads (on the runtime's MiniLM) and clip generation
# itself, which runs on core/runtime — so generate, demo, study plan and the Python module's
# generation load no libtorch.
set(GESTURE_TORCH_FREE_MODEL_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/model/model_config.cpp ${CMAKE_CURRENT_SOURCE_DIR}/model/minilm_config.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_files/safetensors_layout.cpp ${CMAKE_CURRENT_SOURCE_DIR}/model_files/checkpoint_metadata.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/model_files/minilm_file_metadata.cpp ${CMAKE_CURRENT_SOURCE_DIR}/model_inputs/text_featuriser_choice.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/generate/clip_generation.cpp)
add_library(gesture_core STATIC ${GESTURE_CORE_SOURCES} ${GESTURE_TORCH_FREE_MODEL_SOURCES} networks/networks_library.cpp)
target_include_directories(gesture_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gesture_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::SNDFILE PkgConfig::SAMPLERATE PkgConfig::FFTW3 PkgConfig::ESPEAK_NG PkgConfig::UTF8PROC gesturegen_pocketsphinx fmt::fmt
          Threads::Threads ZLIB::ZLIB OpenEXR::OpenEXR BLAS::BLAS ${CMAKE_DL_LIBS})
target_compile_definitions(gesture_core PUBLIC
  GESTUREGEN_VERSION="${PROJECT_VERSION}"
  GESTUREGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Eigen's float matrix products call BLAS sgemm (cmake/Dependencies.cmake says why).
set_property(SOURCE ${GESTURE_CORE_SOURCES} ${GESTURE_TORCH_FREE_MODEL_SOURCES} APPEND PROPERTY COMPILE_DEFINITIONS EIGEN_USE_BLAS)
set_property(SOURCE speech/speech_model.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  GESTUREGEN_POCKETSPHINX_MODEL_DIR="${POCKETSPHINX_MODEL_DIR}")
gesturegen_warnings(gesture_core)

# libgesture_model: the neural parts. The only place that includes <torch/torch.h>
# (≈20 s per translation unit), so it gets a precompiled header.
file(GLOB GESTURE_MODEL_SOURCES CONFIGURE_DEPENDS
  model/*.cpp model_files/*.cpp model_inputs/*.cpp train/*.cpp generate/*.cpp evaluate/*.cpp bench/*.cpp)
list(REMOVE_ITEM GESTURE_MODEL_SOURCES ${GESTURE_TORCH_FREE_MODEL_SOURCES})
if(GESTUREGEN_WITH_TORCH AND GESTURE_MODEL_SOURCES)
  add_library(gesture_model STATIC ${GESTURE_MODEL_SOURCES})
  target_link_libraries(gesture_model PUBLIC gesture_core PRIVATE ${TORCH_LIBRARIES} ${GLOO_LIBRARY})
  target_include_directories(gesture_model SYSTEM PRIVATE ${HNSWLIB_INCLUDE_DIR} ${GLOO_INCLUDE_DIR})
  target_precompile_headers(gesture_model PRIVATE <torch/torch.h>)
  target_compile_definitions(gesture_model PUBLIC GESTUREGEN_HAVE_MODEL=1)
  gesturegen_warnings(gesture_model)
endif()

# libgesturegen_networks.so: gesture_model behind the one table of core/networks/networks_library.h.
# The CLI and the Python module never link libtorch; they open this library on first use, so
# torch-free subcommands and `import gesturegen` start without libtorch's ~0.7 s load. Its
# version script exports the table's entry alone: its private copy of gesture_core stays hidden.
if(TARGET gesture_model)
  add_library(gesturegen_networks SHARED networks/networks_entry.cpp)
  target_link_libraries(gesturegen_networks PRIVATE gesture_model gesture_core ${TORCH_LIBRARIES} ${GLOO_LIBRARY})
  target_link_options(gesturegen_networks PRIVATE
    "-Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/networks/networks_library.map" "-Wl,--no-undefined")
  set_target_properties(gesturegen_networks PROPERTIES LINK_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/networks/networks_library.map")
  gesturegen_warnings(gesturegen_networks)
  # networks_library.cpp looks for the library only in builds that make it.
  set_source_files_properties(networks/networks_library.cpp PROPERTIES COMPILE_DEFINITIONS GESTUREGEN_HAVE_NETWORKS=1)
endif()

# The gesturegen CLI: parses and reports; the work lives in the libraries.
file(GLOB GESTURE_CLI_SOURCES CONFIGURE_DEPENDS cli/*.cpp)
add_executable(gesturegen ${GESTURE_CLI_SOURCES})
target_link_libraries(gesturegen PRIVATE gesture_core gesture_retarget CLI11::CLI11 fmt::fmt)
if(TARGET gesturegen_networks)
  # The model subcommands exist; they reach the networks through networks() at run time.
  target_compile_definitions(gesturegen PRIVATE GESTUREGEN_HAVE_MODEL=1)
  add_dependencies(gesturegen gesturegen_networks)
endif()
gesturegen_warnings(gesturegen)
