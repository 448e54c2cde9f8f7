#!/usr/bin/env bash
# The README's main job: installs dependencies, builds, and runs the kiosk
# headless on the built-in default case (the small CTA phantom), playing the
# bundled demo session (kiosk/demo: turn the head, bifocal magnification,
# attenuation up to viewpoint-based, highlighting) and writing every frame to
# out/kiosk-demo/; then renders the four views plain and with the effects
# with volfocus-render, which prints the frame times and the error against
# the CPU reference.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
out="${OUT_DIR:-$root/out}"
"$root/scripts/build.sh"
mkdir -p "$out"
rm -rf "$out/kiosk-demo"

SDL_VIDEODRIVER="${SDL_VIDEODRIVER:-offscreen}" "$build/kiosk/volfocus-kiosk" --windowed 960x540 --no-evdev \
  --state-dir "$out/kiosk-state" --play "$root/kiosk/demo/demo-session.txt" --frames-out "$out/kiosk-demo"
echo "Kiosk demo: $(ls "$out/kiosk-demo" | wc -l) frames in $out/kiosk-demo/"

render="$build/src/render/volfocus-render"
"$render" --phantom small --view quad --size 960x720 --out "$out/quad-plain.png"
"$render" --phantom small --view quad --size 960x720 --mapping bifocal --magnification 2 \
  --attenuation viewpoint --power 8 --highlight --reference --out "$out/quad-effects.png"
echo "Open $out/kiosk-demo/ (the last frame shows every effect), $out/quad-plain.png and $out/quad-effects.png."
