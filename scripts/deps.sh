#!/usr/bin/env bash
# Installs the Debian packages Standee needs, if any is missing. Safe to re-run (fast when
# everything is there). Uses sudo when not run as root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config ccache clang-format clang-tidy-14
  libeigen3-dev nlohmann-json3-dev libstb-dev libcgal-dev libgmp-dev libmpfr-dev libboost-dev
  libimgui-dev libglfw3-dev libglm-dev libgl-dev libgl1-mesa-dri
  libgtest-dev libbenchmark-dev
  xvfb xauth xdotool imagemagick fonts-dejavu-core jq
  strace
  valgrind clang-14 libclang-rt-14-dev
)

missing=()
for package in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done
if ((${#missing[@]} == 0)); then
  exit 0
fi

echo "Installing: ${missing[*]}"
sudo=""
if [[ $(id -u) -ne 0 ]]; then sudo="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo apt-get update -qq
$sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
