#!/usr/bin/env bash
# One command: install what is missing, build, and run every test — first the normal build
# (core, app and GUI tests; GUI tests start their own virtual X server), then the whole suite
# again under AddressSanitizer + UndefinedBehaviorSanitizer.
#   ./scripts/test.sh            everything
#   STANDEE_SKIP_SANITIZERS=1 ./scripts/test.sh   the normal build only (quicker, local use)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
jobs=${STANDEE_JOBS:-2}
"$root/scripts/deps.sh"

echo "== build (RelWithDebInfo, warnings as errors)"
cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTANDEE_BUILD_TESTS=ON > /dev/null
cmake --build "$root/build" -j"$jobs"
echo "== tests"
ctest --test-dir "$root/build" --output-on-failure -j"$jobs"

if [[ "${STANDEE_SKIP_SANITIZERS:-0}" != "1" ]]; then
  echo "== build (ASan + UBSan)"
  cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSTANDEE_SANITIZE=ON \
    -DSTANDEE_BUILD_TESTS=ON > /dev/null
  cmake --build "$root/build-asan" -j"$jobs"
  echo "== tests under ASan + UBSan"
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 \
  LSAN_OPTIONS=suppressions="$root/tests/lsan.supp":print_suppressions=0 \
    ctest --test-dir "$root/build-asan" --output-on-failure -j"$jobs" -LE gui
  # The GUI programs load Mesa's driver, which keeps allocations past exit from libraries it has
  # already unloaded (unsymbolisable, so not suppressible by name): leak checking is off for the
  # GUI label only; every other ASan and UBSan check stays on.
  ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 \
    ctest --test-dir "$root/build-asan" --output-on-failure -j"$jobs" -L gui
fi
