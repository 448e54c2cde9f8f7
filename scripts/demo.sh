#!/usr/bin/env bash
# The README's main job: installs dependencies, builds, and runs what the
# current build can show on the built-in default case.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
"$root/scripts/build.sh"
echo "Effect LUT speed against error (bench/EffectLutBench.cpp):"
"$build/bench/volfocus-bench-effect-lut"
