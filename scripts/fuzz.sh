#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz (clang, ASan + UBSan, in build-fuzz/) and runs each
# for a fixed time, one after the other (one process: the machines are shared). Fails when any
# target finds a crash, a leak, a timeout or an out-of-memory; the input is then in
# build-fuzz/fuzz/artifacts/ (docs/reliability.md §3 says how to turn it into a regression test).
#   scripts/fuzz.sh                 every target, 20 s each (CI runs 10 s each: scripts/test.sh)
#   scripts/fuzz.sh 600             every target, 10 min each (a longer local run)
#   scripts/fuzz.sh 60 fuzz_png     one target
# The corpus each run grows is kept in build-fuzz/fuzz/corpus/NAME and reused by the next run.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
seconds=${1:-20}
shift || true
# STANDEE_FUZZ_BUILD: a build folder configured with -DSTANDEE_FUZZ=ON already (scripts/test.sh
# passes its sanitizer build); by default build-fuzz/, configured here with the fuzz targets only.
build=${STANDEE_FUZZ_BUILD:-$root/build-fuzz}
clang_version=${STANDEE_CLANG_VERSION:-14}

if [[ -z "${STANDEE_FUZZ_BUILD:-}" ]]; then
  echo "== build (clang-$clang_version, libFuzzer, ASan + UBSan) in $build"
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER="clang-$clang_version" \
    -DCMAKE_CXX_COMPILER="clang++-$clang_version" -DSTANDEE_FUZZ=ON -DSTANDEE_BUILD_GUI=OFF \
    -DSTANDEE_BUILD_TESTS=OFF -DSTANDEE_BUILD_BENCHMARKS=OFF > /dev/null
fi
cmake --build "$build" -j"${STANDEE_JOBS:-2}" --target standee_fuzz

mapfile -t listed < "$build/fuzz/targets.txt"
targets=("$@")
if ((${#targets[@]} == 0)); then
  for line in "${listed[@]}"; do targets+=("${line%% *}"); done
fi

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:allocator_may_return_null=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
mkdir -p "$build/fuzz/artifacts" "$build/fuzz/logs"
failed=()
summary=()
for target in "${targets[@]}"; do
  dict=""
  for line in "${listed[@]}"; do
    if [[ "${line%% *}" == "$target" && "${line#* }" != "-" ]]; then dict="-dict=${line#* }"; fi
  done
  corpus="$build/fuzz/corpus/$target"
  mkdir -p "$corpus"
  log="$build/fuzz/logs/$target.log"
  echo "== $target: ${seconds} s"
  status=0
  # -rss_limit_mb: a loader within its limits (limits.h) stays far below it, under ASan too.
  "$build/fuzz/$target" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2560 -print_final_stats=1 \
    -artifact_prefix="$build/fuzz/artifacts/$target-" $dict "$corpus" "$build/fuzz/seeds/$target" \
    > "$log" 2>&1 || status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  peak=$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  files=$(find "$corpus" -type f | wc -l)
  summary+=("$(printf '%-18s %6s s %10s runs  cov %6s  corpus %5s  peak %5s MB  %s' "$target" "$seconds" \
    "${runs:-?}" "${cov:-?}" "$files" "${peak:-?}" "$([[ $status == 0 ]] && echo ok || echo FAILED)")")
  if [[ $status != 0 ]]; then
    failed+=("$target")
    grep -E "ERROR|SUMMARY|fuzz property failed|Test unit written" "$log" | head -20 || true
    echo "   full log: $log"
  fi
done
echo "== fuzzing summary"
printf '%s\n' "${summary[@]}"
if ((${#failed[@]} > 0)); then
  echo "fuzzing found problems in: ${failed[*]} (inputs in $build/fuzz/artifacts/)"
  exit 1
fi
