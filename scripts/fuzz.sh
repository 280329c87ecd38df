#!/usr/bin/env bash
# Coverage-guided fuzzing of every reader of outside data (docs/robustness.md).
#
#   scripts/fuzz.sh [--minutes M | --seconds S] [--runs N] [--build-only] [TARGET...]
#
# Builds build-fuzz/ (clang, libFuzzer, AddressSanitizer + UndefinedBehaviorSanitizer, no
# libtorch), then runs each TARGET (default: all, one after another) for M minutes (default 1) or
# N executions, whichever comes first, under `nice -n 19`. Each target keeps a working corpus in
# build-fuzz/corpus/TARGET, started from tests/fuzz/seeds/TARGET and tests/fuzz/regressions/TARGET,
# with the format's dictionary. A crash, leak, hang or sanitizer report leaves its input in
# build-fuzz/crashes/TARGET/ and makes the script exit 1: copy the input into
# tests/fuzz/regressions/TARGET/ (the ordinary suite's fuzz_replay.TARGET test then replays it),
# then fix the reader. One summary line per target: executions, coverage (libFuzzer's cov =
# edges, ft = features), corpus size, findings.
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=60
runs=-1
build_only=0
targets=()
while (($#)); do
  case "$1" in
    --minutes) seconds=$(awk "BEGIN { print int($2 * 60) }"); shift 2 ;;
    --seconds) seconds=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --build-only) build_only=1; shift ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done

all=(wav textgrid transcript_json transcript_file clip bone_map model_config checkpoint bvh gltf study_spec study_answers
     wordpiece gesture_dictionary)
json_targets=" transcript_json clip bone_map model_config checkpoint gltf study_spec study_answers gesture_dictionary "
((${#targets[@]})) || targets=("${all[@]}")
for target in "${targets[@]}"; do
  [[ " ${all[*]} " == *" $target "* ]] || { echo "fuzz.sh: no target '$target' (targets: ${all[*]})" >&2; exit 2; }
done

if ! command -v clang++ >/dev/null || ! compgen -G "/usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a" >/dev/null; then
  scripts/setup.sh
fi
build=build-fuzz
jobs=${GESTUREGEN_JOBS:-$(nproc)}
if [[ ! -f $build/CMakeCache.txt ]]; then
  cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
        -DGESTUREGEN_WITH_TORCH=OFF -DGESTUREGEN_FUZZ=ON -DPYTHON_EXECUTABLE=/usr/bin/python3 >/dev/null
fi
cmake --build "$build" -j "$jobs" --target "${targets[@]/#/fuzz_}"
((build_only)) && exit 0

# ASan/UBSan settings for the runs: every report is fatal and symbolised.
export ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=1:detect_leaks=1:symbolize=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}

failed=0
summary=()
for target in "${targets[@]}"; do
  corpus=$build/corpus/$target crashes=$build/crashes/$target logs=$build/logs
  mkdir -p "$corpus" "$crashes" "$logs"
  dict=$build/dicts/$target.dict
  mkdir -p "$(dirname "$dict")"
  { [[ $json_targets == *" $target "* ]] && cat tests/fuzz/dicts/json_common.dict; cat "tests/fuzz/dicts/$target.dict"; } > "$dict"
  inputs=("$corpus")
  for kind in seeds regressions; do
    [[ -d tests/fuzz/$kind/$target ]] && inputs+=("tests/fuzz/$kind/$target")
  done
  log=$logs/$target.log
  echo "fuzz: $target for ${seconds} s$( ((runs >= 0)) && echo " or $runs executions") → $log"
  status=0
  nice -n 19 "$build/fuzz/fuzz_$target" "${inputs[@]}" -dict="$dict" -max_total_time="$seconds" -runs="$runs" \
    -artifact_prefix="$crashes/" -rss_limit_mb=2048 -timeout=20 -print_final_stats=1 >"$log" 2>&1 || status=$?
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(grep -o 'cov: [0-9]*' <<<"$last" | grep -o '[0-9]*' || true)
  ft=$(grep -o 'ft: [0-9]*' <<<"$last" | grep -o '[0-9]*' || true)
  found=$(find "$crashes" -type f | wc -l)
  line=$(printf '%-16s %12s execs  cov %6s  ft %7s  corpus %5s  findings %s' "$target" "${execs:-?}" "${cov:-?}" \
         "${ft:-?}" "$(find "$corpus" -type f | wc -l)" "$found")
  summary+=("$line")
  echo "fuzz: $line"
  if ((status != 0 || found > 0)); then
    failed=1
    grep -E 'ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer)|runtime error|==[0-9]+==ERROR|Test unit written' "$log" | head -5 || true
    echo "fuzz: $target found a problem: copy $crashes/* into tests/fuzz/regressions/$target/, then fix the reader"
  fi
done
printf '%s\n' "fuzz: summary" "${summary[@]}"
exit $failed
