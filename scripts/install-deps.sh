#!/usr/bin/env bash
# Installs the Debian 12 packages VolFocus builds and tests with.
# Idempotent: does nothing when every package is already installed.
#   scripts/install-deps.sh          what the build, the tests and the demo need
#   scripts/install-deps.sh --bench  also VTK 9, Xvfb and xdotool for bench/vtk and bench/kiosk, dcm2niix
#                                    and eatmydata
#                                    for volfocus-bench-import (not CI)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libgtest-dev libgmock-dev libbenchmark-dev
  libglm-dev libpng-dev libjpeg-dev
  libdcmtk-dev libopenjp2-7-dev
  dcmtk dicom3tools orthanc libopenjp2-tools openjph-tools curl
  libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri glslang-tools
  libsdl2-dev libsdl2-ttf-dev fonts-dejavu-core libevdev-dev
  clang libclang-rt-14-dev clang-format-14 systemd
)
if [ "${1:-}" = "--bench" ]; then
  packages+=(python3-vtk9 xvfb xauth xdotool dcm2niix eatmydata)
elif [ $# -gt 0 ]; then
  echo "install-deps: the only option is --bench, not '$1'." >&2
  exit 64
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null || { echo "install-deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  sudo="sudo"
fi
echo "install-deps: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
