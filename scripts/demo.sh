#!/usr/bin/env bash
# The README's main job: installs dependencies, builds, and starts the kiosk on
# the built-in full CTA phantom (512 x 512 x 183, generated at start):
#  * with a display ($DISPLAY or $WAYLAND_DISPLAY, and VOLFOCUS_HEADLESS unset)
#    fullscreen, live, for the mouse, a joystick or a 3D mouse (Alt+F4 or
#    Ctrl+C quits);
#  * otherwise headless, playing the bundled demo session recorded on that
#    case (kiosk/demo: turn the head, bifocal magnification, attenuation up to
#    viewpoint-based, highlighting) and writing its 420 frames to
#    out/kiosk-demo/.
# Then volfocus-render draws the four views of the small phantom plain and
# with the effects and prints the frame times and the error against the CPU
# reference (the small one, so that the reference takes seconds, not minutes).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${BUILD_DIR:-$root/build}"
out="${OUT_DIR:-$root/out}"
"$root/scripts/build.sh"
mkdir -p "$out"
kiosk="$build/kiosk/volfocus-kiosk"

if [ -z "${VOLFOCUS_HEADLESS:-}" ] && [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  echo "Starting the kiosk fullscreen on the full CTA phantom."
  "$kiosk" --case phantom-full --state-dir "$out/kiosk-state"
else
  rm -rf "$out/kiosk-demo"
  SDL_VIDEODRIVER="${SDL_VIDEODRIVER:-offscreen}" "$kiosk" --windowed 960x540 --no-evdev \
    --state-dir "$out/kiosk-state" --play "$root/kiosk/demo/demo-session-full.txt" --frames-out "$out/kiosk-demo"
  echo "Kiosk demo on the full phantom: $(ls "$out/kiosk-demo" | wc -l) frames in $out/kiosk-demo/"
fi

render="$build/src/render/volfocus-render"
"$render" --phantom small --view quad --size 960x720 --out "$out/quad-plain.png"
"$render" --phantom small --view quad --size 960x720 --mapping bifocal --magnification 2 \
  --attenuation viewpoint --power 8 --highlight --reference --out "$out/quad-effects.png"
echo "Open $out/quad-plain.png and $out/quad-effects.png (after a headless run also $out/kiosk-demo/, whose last frame shows every effect)."
