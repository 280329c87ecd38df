#!/usr/bin/env bash
# The hostile-input checks CI runs after the normal suite (docs/robustness.md):
#   1. the torch-free core built with clang, AddressSanitizer + UndefinedBehaviorSanitizer and
#      libFuzzer instrumentation (build-fuzz/, the folder scripts/fuzz.sh uses), and its tests:
#      every unit test and every fuzz target replayed over its seeds and regression inputs;
#   2. a fuzz smoke: every target fuzzed for FUZZ_SMOKE_SECONDS (default 5; 14 targets ≈ 1 min).
# Extra arguments go to ctest.
set -euo pipefail
cd "$(dirname "$0")/.."

if ! command -v clang++ >/dev/null || ! compgen -G "/usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a" >/dev/null; then
  scripts/setup.sh
fi
jobs=${GESTUREGEN_JOBS:-$(nproc)}
build=build-fuzz
started=$SECONDS
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
      -DGESTUREGEN_WITH_TORCH=OFF -DGESTUREGEN_FUZZ=ON -DPYTHON_EXECUTABLE=/usr/bin/python3 >/dev/null
cmake --build "$build" -j "$jobs"
echo "sanitized build: $((SECONDS - started)) s"

started=$SECONDS
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
# Leaks inside third-party libraries we cannot fix, each argued in the file.
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/sanitizers/lsan.supp}
# Left out here (the normal suite runs it): the voice test that calls espeak-ng from several
# threads at once. The voice forks a child per call (core/audio/espeak_process.cpp), and under
# ASan a child hung: seen once, asleep in futex_do_wait after 7 minutes, where the same test had
# passed in an earlier sanitized run. Most likely a lock another thread held at the fork (such as
# the sanitizer's allocator lock, which clang 14's runtime does not take across fork); not proven. A per-test timeout turns any other hang into a failure, not a stuck CI.
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 900 \
      -E '^audio\.Voice\.ConcurrentCallsGiveTheSameAudioAsOneCall$' "$@"
echo "sanitized tests: $((SECONDS - started)) s"

# GESTUREGEN_SKIP_FUZZ_SMOKE=1 leaves the smoke out (a quick local check of the sanitized tests).
if [[ "${GESTUREGEN_SKIP_FUZZ_SMOKE:-}" != 1 ]]; then
  started=$SECONDS
  scripts/fuzz.sh --seconds "${FUZZ_SMOKE_SECONDS:-5}"
  echo "fuzz smoke: $((SECONDS - started)) s"
fi
