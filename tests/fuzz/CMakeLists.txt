# Fuzz targets: one per reader of outside data (docs/robustness.md). With GESTUREGEN_FUZZ each is
# a libFuzzer executable (build-fuzz/fuzz/fuzz_NAME; scripts/fuzz.sh runs them); otherwise the
# same source is linked with replay_main.cpp. Either way the test fuzz_replay.NAME runs the target
# once on every seed (tests/fuzz/seeds/NAME) and every input a fuzzer ever crashed
# (tests/fuzz/regressions/NAME), so a bug found stays fixed in the ordinary suite.
set(GESTUREGEN_FUZZ_TARGETS
  wav textgrid transcript_json transcript_file clip bone_map model_config checkpoint bvh gltf
  study_spec study_answers wordpiece gesture_dictionary
  CACHE INTERNAL "")

foreach(name IN LISTS GESTUREGEN_FUZZ_TARGETS)
  set(target fuzz_${name})
  if(GESTUREGEN_FUZZ)
    add_executable(${target} fuzz_${name}.cpp)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} fuzz_${name}.cpp replay_main.cpp)
  endif()
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/fuzz")
  target_link_libraries(${target} PRIVATE gesture_core gesture_retarget)
  gesturegen_warnings(${target})

  set(inputs)
  foreach(kind seeds regressions)
    if(IS_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/${kind}/${name}")
      list(APPEND inputs "${CMAKE_CURRENT_SOURCE_DIR}/${kind}/${name}")
    endif()
  endforeach()
  if(inputs)
    # -runs=0: libFuzzer executes the inputs once and stops (the replay driver ignores it).
    add_test(NAME fuzz_replay.${name} COMMAND ${target} -runs=0 ${inputs})
  endif()
endforeach()
