#!/usr/bin/env bash
# What an engine does with Standee (docs/engines.md), checked from outside the source tree:
#   1. configure and build the runtime alone (-DSTANDEE_RUNTIME_ONLY=ON: no CGAL, Boost, GL, GLFW
#      or ImGui looked for), static and shared, and install it into a temporary prefix;
#   2. the shared library exports exactly the C ABI's functions (nm -D against standee.h);
#   3. examples/c_orbit built out of tree against the installed copy three ways (find_package with
#      the shared and with the static library, pkg-config), each run on PACKAGE: the three print
#      the same draw data;
#   4. the ABI-3 caller (tests/c_api, compiled against the frozen ABI-3 header) runs on the
#      installed shared library;
#   5. with STANDEE_CLI (a full build's standee-cli): examples/c_glfw, which draws through the
#      installed reference renderer, built against the installed copy through find_package and
#      through pkg-config; its headless screenshots at three azimuths match `standee-cli render
#      --no-ground` (ImageMagick's compare), and its frame cost is printed.
# Prints the configure + build time, the install tree and library sizes, and the orbit's
# evaluation cost.
#   scripts/install_check.sh PACKAGE.stdpkg ANIMATED.stdpkg [WORK_DIR [STANDEE_CLI]]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
package=$1
animated=$2
work=${3:-$(mktemp -d)}
cli=${4:-}
jobs=${STANDEE_JOBS:-2}
prefix="$work/prefix"
rm -rf "$work/runtime" "$prefix" "$work/orbit-"* "$work/abi3" "$work/glfw-"*
mkdir -p "$work"
say() { echo "install_check: $*"; }

started=$SECONDS
cmake -S "$root" -B "$work/runtime" -DSTANDEE_RUNTIME_ONLY=ON -DSTANDEE_RUNTIME_SHARED=ON -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_INSTALL_PREFIX="$prefix" > "$work/runtime-configure.log"
for unwanted in CGAL_DIR Boost_DIR glfw3_DIR glm_DIR OpenGL_GL_PREFERENCE IMGUI_STATIC_FOUND GTest_DIR; do
  if grep -q "^$unwanted[:=]" "$work/runtime/CMakeCache.txt"; then
    say "the runtime-only configure looked for $unwanted"
    exit 1
  fi
done
cmake --build "$work/runtime" -j"$jobs" > "$work/runtime-build.log"
say "runtime-only configure + build: $((SECONDS - started)) s on $jobs jobs"
cmake --install "$work/runtime" > /dev/null
say "install tree: $(du -sk "$prefix" | cut -f1) KiB; $(cd "$prefix" && find . -type f | sort | tr '\n' ' ')"
lib=$(readlink -f "$prefix/lib/libstandee_runtime.so")
strip -o "$work/stripped.so" "$lib"
say "shared library: $(basename "$lib"), $(stat -c %s "$lib") bytes, stripped $(stat -c %s "$work/stripped.so")"
say "SONAME: $(objdump -p "$lib" | awk '/SONAME/ {print $2}')"

# Exactly the declared C ABI leaves the shared library.
declared=$(grep -oE '^STANDEE_API [^(]*\b(standee_[a-z0-9_]+)\(' "$root/core/runtime/include/standee/standee.h" |
  grep -oE 'standee_[a-z0-9_]+' | sort -u)
exported=$(nm -D --defined-only "$lib" | awk '{print $3}' | sed 's/@.*//' | grep -v '^STANDEE_1$' | sort -u)
if [[ "$declared" != "$exported" ]]; then
  say "the shared library's exports differ from standee.h's functions:"
  diff <(echo "$declared") <(echo "$exported") || true
  exit 1
fi
say "exports: the $(echo "$declared" | wc -l) functions of standee.h, nothing else"

# examples/c_orbit against the installed copy.
for link in shared static; do
  cmake -S "$root/examples/c_orbit" -B "$work/orbit-$link" -DCMAKE_PREFIX_PATH="$prefix" -DSTANDEE_LINK=$link \
    -DCMAKE_C_FLAGS="-Wall -Wextra -Werror" > /dev/null
  cmake --build "$work/orbit-$link" > /dev/null
done
mkdir -p "$work/orbit-pkgconfig"
# shellcheck disable=SC2046
cc -std=c11 -Wall -Wextra -Werror -o "$work/orbit-pkgconfig/orbit" "$root/examples/c_orbit/orbit.c" \
  $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs standee-runtime) -Wl,-rpath,"$prefix/lib"
if ldd "$work/orbit-static/orbit" | grep -q libstandee_runtime; then
  say "the static orbit links the shared library"
  exit 1
fi
for way in shared static pkgconfig; do
  "$work/orbit-$way/orbit" "$package" 16 > "$work/orbit-$way.txt"
done
grep -v '^evaluation' "$work/orbit-shared.txt" > "$work/orbit-shared.frames"
for way in static pkgconfig; do
  if ! diff <(grep -v '^evaluation' "$work/orbit-$way.txt") "$work/orbit-shared.frames" > /dev/null; then
    say "orbit through $way draws something else than through find_package (shared)"
    diff <(grep -v '^evaluation' "$work/orbit-$way.txt") "$work/orbit-shared.frames" || true
    exit 1
  fi
done
say "examples/c_orbit built three ways (find_package shared, find_package static, pkg-config): same draw data"
grep '^evaluation' "$work/orbit-shared.txt" | sed 's/^/install_check: shared /'
grep '^evaluation' "$work/orbit-static.txt" | sed 's/^/install_check: static /'

# An older caller on the installed library.
mkdir -p "$work/abi3"
cc -std=c11 -I"$root/tests/c_api/abi3" -o "$work/abi3/c_api_test" "$root/tests/c_api/c_api_test.c" \
  -L"$prefix/lib" -lstandee_runtime -lm -Wl,-rpath,"$prefix/lib"
"$work/abi3/c_api_test" "$package" "$animated"
say "the ABI-3 C test passes on the installed shared library (ABI $(grep -oE 'STANDEE_ABI_VERSION [0-9]+' \
  "$root/core/runtime/include/standee/standee.h" | cut -d' ' -f2))"

# examples/c_glfw: the reference renderer from the installed copy, pictures compared with Standee's.
if [[ -z "$cli" ]]; then
  say "no STANDEE_CLI given: examples/c_glfw not checked"
  exit 0
fi
cmake -S "$root/examples/c_glfw" -B "$work/glfw-cmake" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_C_FLAGS="-Wall -Wextra -Wpedantic -Werror" > /dev/null
cmake --build "$work/glfw-cmake" > /dev/null
mkdir -p "$work/glfw-pkgconfig"
export PKG_CONFIG_PATH="$prefix/lib/pkgconfig"
reference=$(pkg-config --variable=reference_gl_dir standee-runtime)
# shellcheck disable=SC2046
cc -std=c11 -Wall -Wextra -Wpedantic -Werror -o "$work/glfw-pkgconfig/glfw_orbit" "$root/examples/c_glfw/glfw_orbit.c" \
  "$reference/standee_gl.c" -I"$reference" $(pkg-config --cflags --libs standee-runtime glfw3 gl) -lm \
  -Wl,-rpath,"$prefix/lib"
say "examples/c_glfw built two ways (find_package, pkg-config) with the installed reference renderer"
# A pixel differs when a channel is off by more than 12 % (the golden tests' 32 of 255); at most
# 0.5 % of the pixels may differ, and the PSNR must stay above 30 dB.
size=512
for azimuth in 0 30 100; do
  xvfb-run -a "$cli" render "$package" --azimuth "$azimuth" --no-ground --size ${size}x$size \
    -o "$work/glfw-render-$azimuth.png" > /dev/null
  for way in cmake pkgconfig; do
    shot="$work/glfw-$way-$azimuth.ppm"
    xvfb-run -a "$work/glfw-$way/glfw_orbit" "$package" --screenshot "$azimuth" "$shot" --size ${size}x$size > /dev/null
    differing=$(compare -metric AE -fuzz 12% "$work/glfw-render-$azimuth.png" "$shot" "$work/glfw-diff-$way-$azimuth.png" 2>&1 || true)
    psnr=$(compare -metric PSNR "$work/glfw-render-$azimuth.png" "$shot" null: 2>&1 || true)
    if ! awk -v d="$differing" -v p="$psnr" -v n=$((size * size)) \
        'BEGIN { exit !(d ~ /^[0-9.e+]+$/ && d <= 0.005 * n && (p == "inf" || p + 0 >= 30)) }'; then
      say "c_glfw ($way) at azimuth $azimuth differs from standee-cli render: $differing pixels, PSNR $psnr dB" \
        "(diff: $work/glfw-diff-$way-$azimuth.png)"
      exit 1
    fi
    say "c_glfw ($way) at azimuth $azimuth: $differing of $((size * size)) pixels differ, PSNR $psnr dB"
  done
done
xvfb-run -a "$work/glfw-cmake/glfw_orbit" "$package" --bench 360 | sed 's/^/install_check: c_glfw /'
