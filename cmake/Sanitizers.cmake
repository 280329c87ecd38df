# GESTUREGEN_SANITIZE and GESTUREGEN_FUZZ (see CMakeLists.txt and docs/robustness.md). The flags
# apply to every target, so the libraries the tests and fuzz targets link are instrumented too.
if(GESTUREGEN_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "GESTUREGEN_FUZZ needs clang (libFuzzer): configure with "
                        "-DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ (scripts/fuzz.sh does)")
  endif()
  set(GESTUREGEN_SANITIZE ON CACHE BOOL "" FORCE)
endif()

if(GESTUREGEN_SANITIZE)
  # Any sanitizer report ends the process with an error, so a test cannot pass over one.
  set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all)
  add_compile_options(${sanitizers} -fno-omit-frame-pointer)
  add_link_options(${sanitizers})
  if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_compile_options(-gline-tables-only)  # file:line in reports, at a fraction of -g's cost
  else()
    add_compile_options(-g1)
  endif()
  if(GESTUREGEN_FUZZ)
    # Coverage counters for libFuzzer in every library; only the fuzz targets link its main().
    add_compile_options(-fsanitize=fuzzer-no-link)
  endif()
endif()
