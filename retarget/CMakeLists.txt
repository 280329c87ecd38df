# libgesture_retarget: rigs, bone maps, dir-vecs → joint rotations, glTF/BVH/EXR export.
# Depends on the skeleton code only; never on libtorch.
file(GLOB GESTURE_RETARGET_SOURCES CONFIGURE_DEPENDS *.cpp)
add_library(gesture_retarget STATIC ${GESTURE_RETARGET_SOURCES})
target_include_directories(gesture_retarget PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gesture_retarget
  PUBLIC gesture_core Eigen3::Eigen
  PRIVATE TinyGLTF::TinyGLTF OpenEXR::OpenEXR)
set_target_properties(gesture_retarget PROPERTIES LINKER_LANGUAGE CXX)
gesturegen_warnings(gesture_retarget)
