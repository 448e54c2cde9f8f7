#!/usr/bin/env bash
# Configures and builds VolFocus.
#   scripts/build.sh [TARGET...]             the normal build in build/ (BUILD_DIR overrides)
#   scripts/build.sh --sanitize [TARGET...]  the sanitizer tree in build-asan/ (ASAN_BUILD_DIR
#       overrides): clang with AddressSanitizer, UBSan and libFuzzer's coverage, holding
#       both the whole test suite and the fuzz targets (scripts/fuzz.sh), so that one
#       build serves both
# With no TARGET it builds everything. CMAKE_ARGS adds options to the configure step.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
options=()
if [ "${1:-}" = "--sanitize" ]; then
  shift
  build="${ASAN_BUILD_DIR:-$root/build-asan}"
  export CC=clang CXX=clang++
  # Warnings are errors in the normal build, which GCC compiles; clang's
  # view of the same code is for the sanitizers, not a second warning gate.
  options=(-DVOLFOCUS_SANITIZE=ON -DVOLFOCUS_FUZZ=ON -DVOLFOCUS_BUILD_BENCH=OFF -DVOLFOCUS_WERROR=OFF)
else
  build="${BUILD_DIR:-$root/build}"
fi
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-RelWithDebInfo}" "${options[@]}" \
  ${CMAKE_ARGS:-} >/dev/null
if [ $# -gt 0 ]; then
  cmake --build "$build" --parallel --target "$@"
else
  cmake --build "$build" --parallel
fi
