include(GoogleTest)

# Real third-party samples (non-commercial, never copied into the repo) live beside the
# checkout; tests that use them skip when the folder is absent.
set(GESTUREGEN_SHARED_DATA "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH
    "Folder of optional third-party samples (speech, bvh, rigs)")

set(GESTUREGEN_TEST_ENV
  "GESTUREGEN_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "GESTUREGEN_BUILD_DIR=${CMAKE_BINARY_DIR}"
  "GESTUREGEN_CLI=${CMAKE_BINARY_DIR}/bin/gesturegen"
  "GESTUREGEN_SHARED_DATA=${GESTUREGEN_SHARED_DATA}"
  "PYTHONPATH=${GESTUREGEN_PYTHON_DIR}")

# Unit tests mirror the source tree: tests/unit/<area>/*.cpp become one executable per area.
file(GLOB UNIT_AREAS LIST_DIRECTORIES true RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/unit"
     CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/unit/*")
foreach(area IN LISTS UNIT_AREAS)
  if(NOT IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/unit/${area}")
    continue()
  endif()
  file(GLOB area_sources CONFIGURE_DEPENDS "unit/${area}/*.cpp")
  if(NOT area_sources)
    continue()
  endif()
  set(needs_torch FALSE)
  if(area MATCHES "^(model|train|generate|bench)$")
    set(needs_torch TRUE)
    if(NOT TARGET gesture_model)
      continue()
    endif()
  endif()
  add_executable(unit_${area} ${area_sources} test_support/test_paths.cpp)
  target_include_directories(unit_${area} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(unit_${area} PRIVATE gesture_core gesture_retarget GTest::gtest_main
                        TinyGLTF::TinyGLTF OpenEXR::OpenEXR)
  if(needs_torch)
    target_link_libraries(unit_${area} PRIVATE gesture_model ${TORCH_LIBRARIES})
  endif()
  if(area STREQUAL "image")  # PNGs are read back with Debian's libpng, not gesturegen's writer
    find_package(PNG REQUIRED)
    target_link_libraries(unit_${area} PRIVATE PNG::PNG)
  endif()
  # The unit tests find their folders through compile definitions (the environment, when set,
  # overrides them): gtest_discover_tests cannot pass a list of environment variables.
  target_compile_definitions(unit_${area} PRIVATE
    GESTUREGEN_TEST_BUILD_DIR="${CMAKE_BINARY_DIR}"
    GESTUREGEN_TEST_SHARED_DATA="${GESTUREGEN_SHARED_DATA}")
  gtest_discover_tests(unit_${area} TEST_PREFIX "${area}." DISCOVERY_TIMEOUT 60)
endforeach()

# Fuzz targets, and in every build their replay over the seeds and regression inputs.
add_subdirectory(fuzz)

if(GESTUREGEN_SANITIZE)
  return()  # the integration and Blender tests need the Python module, which this build leaves out
endif()

# The add-on tests install the zip a user installs. Packaging it bundles libraries and data
# (about 30 s), so it is made once per ctest run, by the fixture addon.package, and every test
# of the zip reads that one ($GESTUREGEN_ADDON_ZIP): the Blender tests install it,
# integration.test_extension_zip checks what is inside.
set(GESTUREGEN_ADDON_ZIP "${CMAKE_BINARY_DIR}/dist/gesturegen_blender.zip")
add_test(NAME addon.package COMMAND bash "${PROJECT_SOURCE_DIR}/scripts/package_addon.sh" "${CMAKE_BINARY_DIR}" "${GESTUREGEN_ADDON_ZIP}")
set_tests_properties(addon.package PROPERTIES FIXTURES_SETUP addon_zip TIMEOUT 600)
list(APPEND GESTUREGEN_TEST_ENV "GESTUREGEN_ADDON_ZIP=${GESTUREGEN_ADDON_ZIP}")
# Integration tests drive the CLI and the Python module as a user would, with /usr/bin/python3
# (Blender's interpreter, the one the module is built for).
file(GLOB INTEGRATION_TESTS CONFIGURE_DEPENDS "integration/test_*.py")
foreach(script IN LISTS INTEGRATION_TESTS)
  get_filename_component(name "${script}" NAME_WE)
  add_test(NAME integration.${name}
           COMMAND /usr/bin/python3 -m unittest -v "${name}"
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/integration")
  set_tests_properties(integration.${name} PROPERTIES ENVIRONMENT "${GESTUREGEN_TEST_ENV}")
endforeach()
set_tests_properties(integration.test_extension_zip PROPERTIES FIXTURES_REQUIRED addon_zip)

# The clean-root tier: the extension zip installed and used in roots holding only Blender's bpy
# (tools/clean_roots, made by scripts/setup_clean_roots.sh; chroot needs root), one test per root.
file(GLOB CLEAN_ROOTS CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/tools/clean_root_requirements/*.txt")
foreach(requirements IN LISTS CLEAN_ROOTS)
  get_filename_component(root "${requirements}" NAME_WE)
  add_test(NAME cleanroot.${root}.journey
           COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/clean_root/run_journey.py" "${root}")
  set_tests_properties(cleanroot.${root}.journey PROPERTIES ENVIRONMENT "${GESTUREGEN_TEST_ENV}" TIMEOUT 600
                       FIXTURES_REQUIRED addon_zip SKIP_RETURN_CODE 77)  # 77: not root (run_journey.py)
endforeach()
# The add-on's own tests (those that install the zip, and compat's) in the current LTS's root
# too: Blender 5.2 on Python 3.13, which no other tier runs. The other Blender tests import the
# build tree's module, which needs the host's libraries.
file(GLOB ADDON_TESTS CONFIGURE_DEPENDS "blender/test_addon_*.py" "blender/test_compat.py")
foreach(script IN LISTS ADDON_TESTS)
  get_filename_component(name "${script}" NAME_WE)
  add_test(NAME cleanroot.debian13-bpy52.${name}
           COMMAND /usr/bin/python3 "${CMAKE_CURRENT_SOURCE_DIR}/clean_root/run_journey.py" debian13-bpy52 "${script}")
  set_tests_properties(cleanroot.debian13-bpy52.${name} PROPERTIES
                       ENVIRONMENT "${GESTUREGEN_TEST_ENV}" TIMEOUT 600 FIXTURES_REQUIRED addon_zip SKIP_RETURN_CODE 77)
endforeach()

# Oracle tests compare gesturegen with the reference implementations themselves, from PyPI
# (librosa, lmdb, pyarrow), in the venv scripts/setup.sh makes: tools/venvs/oracles.
file(GLOB ORACLE_TESTS CONFIGURE_DEPENDS "oracles/test_*.py")
set(ORACLE_PYTHON "${PROJECT_SOURCE_DIR}/tools/venvs/oracles/bin/python")
foreach(script IN LISTS ORACLE_TESTS)
  get_filename_component(name "${script}" NAME_WE)
  add_test(NAME oracles.${name}
           COMMAND sh -c "[ -x \"$0\" ] || { echo \"no $0: run scripts/setup.sh\"; exit 1; }; exec \"$0\" -m unittest -v \"$1\""
                   "${ORACLE_PYTHON}" "${name}"
           WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/oracles")
  set_tests_properties(oracles.${name} PROPERTIES ENVIRONMENT "${GESTUREGEN_TEST_ENV}")
endforeach()

# Blender tests run inside headless Blender, each script in every Blender the project supports,
# through one harness (tests/blender/blender_harness.py): blender34.* in Debian's Blender 3.4
# program (a raised exception must fail the test, hence --python-exit-code 1), blender45.* and
# blender50.* in the bpy 4.5 LTS and 5.0 modules from PyPI, in the virtual environments
# scripts/setup.sh makes under tools/venvs/ (Python 3.11, the module's /usr/bin/python3 ABI).
find_program(BLENDER_EXECUTABLE blender)
set(BLENDER_HARNESS "${CMAKE_CURRENT_SOURCE_DIR}/blender/blender_harness.py")
set(GESTUREGEN_BPY_VERSIONS 45 50)
file(GLOB BLENDER_TESTS CONFIGURE_DEPENDS "blender/test_*.py")
foreach(script IN LISTS BLENDER_TESTS)
  get_filename_component(name "${script}" NAME_WE)
  if(BLENDER_EXECUTABLE)
    add_test(NAME blender34.${name}
             COMMAND "${BLENDER_EXECUTABLE}" -b --factory-startup --python-exit-code 1
                     --python "${BLENDER_HARNESS}" -- "${script}")
  else()
    add_test(NAME blender34.${name} COMMAND sh -c "echo 'blender is not installed: run scripts/setup.sh'; exit 1")
  endif()
  set_tests_properties(blender34.${name} PROPERTIES ENVIRONMENT "${GESTUREGEN_TEST_ENV}" TIMEOUT 600
                       FIXTURES_REQUIRED addon_zip)
  foreach(version IN LISTS GESTUREGEN_BPY_VERSIONS)
    set(bpy_python "${PROJECT_SOURCE_DIR}/tools/venvs/bpy${version}/bin/python")
    # Checked when the test runs, not at configure time: setup.sh may make the venv later.
    add_test(NAME blender${version}.${name}
             COMMAND sh -c "[ -x \"$0\" ] || { echo \"no $0: run scripts/setup.sh\"; exit 1; }; exec \"$0\" \"$@\""
                     "${bpy_python}" "${BLENDER_HARNESS}" "${script}")
    set_tests_properties(blender${version}.${name} PROPERTIES ENVIRONMENT "${GESTUREGEN_TEST_ENV}" TIMEOUT 600
                         FIXTURES_REQUIRED addon_zip)
  endforeach()
endforeach()
