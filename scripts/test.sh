#!/usr/bin/env bash
# One command: install what is missing, build, and run every test — first the normal build
# (core, app and GUI tests; GUI tests start their own virtual X server), valgrind memcheck on
# the C ABI sample, the runtime built alone, installed and linked from outside
# (scripts/install_check.sh), then the whole suite again under AddressSanitizer +
# UndefinedBehaviorSanitizer, the instance threads test under ThreadSanitizer, and a short run of
# every fuzz target, built in the sanitizer build's tree (docs/reliability.md §3, §4).
#   ./scripts/test.sh            everything
#   STANDEE_SKIP_SANITIZERS=1 ./scripts/test.sh   the normal build only (quicker, local use)
#   STANDEE_FUZZ_SECONDS=N       seconds per fuzz target (default 10; 0 skips fuzzing)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=${STANDEE_JOBS:-2}
clang_version=${STANDEE_CLANG_VERSION:-14}
# Each stage prints its name; the summary at the end says how long each took (CI's budget).
stage_names=()
stage_seconds=()
stage_started=$SECONDS
stage() {
  if ((${#stage_names[@]} > 0)); then stage_seconds+=($((SECONDS - stage_started))); fi
  stage_names+=("$1")
  stage_started=$SECONDS
  echo "== $1"
}
stage_summary() {
  stage_seconds+=($((SECONDS - stage_started)))
  echo "== stages (seconds)"
  for i in "${!stage_names[@]}"; do printf '  %5d  %s\n' "${stage_seconds[$i]}" "${stage_names[$i]}"; done
  printf '  %5d  total\n' "$SECONDS"
}
trap stage_summary EXIT
stage "dependencies"
"$root/scripts/deps.sh"

stage "build (RelWithDebInfo, warnings as errors)"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTANDEE_BUILD_TESTS=ON > /dev/null
cmake --build "$root/build" -j"$jobs"
stage "tests"
ctest --test-dir "$root/build" --output-on-failure -j"$jobs" -LE gui
# The GUI tests drive the real editor and viewer under Xvfb with xdotool and fixed waits, which a
# loaded machine can outrun: a GUI test that fails is run once more (a failure that repeats still
# fails the stage; ctest prints the first failure too).
stage "GUI tests"
ctest --test-dir "$root/build" --output-on-failure -j"$jobs" -L gui --repeat until-pass:2
# The runtime alone, through its C ABI, on the whole mannequin package the tests just exported:
# no invalid access, no use of uninitialised memory, no leak.
stage "valgrind memcheck: the C ABI sample (c_api_test) on the mannequin package"
valgrind --quiet --error-exitcode=1 --leak-check=full --errors-for-leak-kinds=definite,indirect \
  "$root/build/tests/c_api_test" "$root/build/tests/c_api_data/mannequin.stdpkg"

# What an engine does: the runtime configured and built alone, installed, and a C program built
# against the installed copy (find_package and pkg-config), docs/engines.md.
stage "the runtime alone: install, exports, a C program against the installed copy"
"$root/scripts/install_check.sh" "$root/build/tests/c_api_data/mannequin.stdpkg" \
  "$root/build/tests/animated_data/animated.stdpkg" "$root/build-install-check" "$root/build/app/standee-cli"

if [[ "${STANDEE_SKIP_SANITIZERS:-0}" != "1" ]]; then
  # One sanitizer build serves the tests and the fuzz targets: clang (GCC takes twice as long to
  # compile with ASan + UBSan), every library also instrumented for libFuzzer's coverage.
  stage "build (clang, ASan + UBSan, with the fuzz targets)"
  cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER="clang-$clang_version" \
    -DCMAKE_CXX_COMPILER="clang++-$clang_version" -DSTANDEE_SANITIZE=ON -DSTANDEE_FUZZ=ON -DSTANDEE_BUILD_TESTS=ON \
    > /dev/null
  cmake --build "$root/build-asan" -j"$jobs"
  stage "tests under ASan + UBSan"
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  # Sized to fit CI: the five heaviest measurements (3-6 times slower under the sanitizers, 8
  # minutes of the two cores together) run in the normal build only; a lighter test of each family
  # still runs here, so the same code is checked (docs/reliability.md section 4).
  heavy='^(Quality\.ViewCentresMatchTheTruthAndParallaxHelps|Quality\.PartsCentroidsAndElevations|'
  heavy+='BdhAnimals\.NarrowGapsBuildAndEveryVariantStaysInTheInputsBounds|'
  heavy+='SaveReliability\.SigkillDuringSavesNeverLosesTheFile|Mannequin\.RegeneratesTheCommittedSampleByteForByte)$'
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  LSAN_OPTIONS=suppressions="$root/tests/lsan.supp":print_suppressions=0 \
    ctest --test-dir "$root/build-asan" --output-on-failure -j"$jobs" -LE gui -E "$heavy"
  stage "GUI tests under ASan + UBSan"
  # The GUI programs load Mesa's driver, which keeps allocations past exit from libraries it has
  # already unloaded (unsymbolisable, so not suppressible by name): leak checking is off for the
  # GUI label only; every other ASan and UBSan check stays on.
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 \
    ctest --test-dir "$root/build-asan" --output-on-failure -j"$jobs" -L gui --repeat until-pass:2
  # The runtime and the test only (no CGAL): instances of one package on four threads.
  stage "build (ThreadSanitizer): instance_threads_test"
  cmake -S "$root" -B "$root/build-tsan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTANDEE_TSAN=ON -DSTANDEE_BUILD_TESTS=ON \
    -DSTANDEE_BUILD_GUI=OFF -DSTANDEE_BUILD_BENCHMARKS=OFF > /dev/null
  cmake --build "$root/build-tsan" -j"$jobs" --target instance_threads_test
  stage "instance_threads_test under ThreadSanitizer"
  TSAN_OPTIONS=halt_on_error=1:second_deadlock_stack=1 "$root/build-tsan/tests/instance_threads_test"

  fuzz_seconds=${STANDEE_FUZZ_SECONDS:-10}
  if [[ "$fuzz_seconds" != "0" ]]; then
    stage "fuzzing (${fuzz_seconds} s per target)"
    STANDEE_FUZZ_BUILD="$root/build-asan" "$root/scripts/fuzz.sh" "$fuzz_seconds"
  fi
fi
