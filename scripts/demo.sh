#!/usr/bin/env bash
# The README's main job: installs dependencies, builds, and renders the
# built-in default case (the small CTA phantom) headless into out/: the four
# views plain and with the focus+context effects, with the frame times and
# the error against the CPU reference.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
out="${OUT_DIR:-$root/out}"
"$root/scripts/build.sh"
mkdir -p "$out"
render="$build/src/render/volfocus-render"
"$render" --phantom small --view quad --size 960x720 --out "$out/quad-plain.png"
"$render" --phantom small --view quad --size 960x720 --mapping bifocal --magnification 2 \
  --attenuation viewpoint --power 8 --highlight --reference --out "$out/quad-effects.png"
echo "Open $out/quad-plain.png and $out/quad-effects.png."
