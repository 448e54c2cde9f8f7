#!/usr/bin/python3
"""Input-to-frame latency and frame pacing of the kiosk (bench/kiosk/README.md).

Runs the real volfocus-kiosk with --timing on a case for each input device,
driving it the way a user does while turning the head in the 3D view:

  mouse     a drag across the 3D pane, by xdotool on an Xvfb display (SDL's
            X11 driver, so the events come through the X server like a desk's)
  joystick  SDL's virtual joystick (--joystick-script), the stick pushed and
            trembling as a bagged joystick in a hand does, a new value every
            50 ms
  3dmouse   a recorded-format 3D-mouse stream (--evdev-replay), the puck
            twisted with a new report every 16 ms, as the device sends them

and reports, per device, the kiosk's own measurements (monotonic clock):
input-to-swap latency (from the moment the event is taken, or from the
kernel's timestamp for evdev, to glFinish after the buffer swap) and the
frame time of the frames with new input (the pacing a moving user sees),
as median, 95th percentile and maximum. The baseline
of each ratio is the same device on the small phantom in the same run.

    bench/kiosk/latency_bench.py [--build build] [--out bench-kiosk]
        [--cases phantom-full,phantom-small] [--size 1920x1080] [--seconds 20] [--devices mouse,joystick,3dmouse]
"""

import argparse
import os
import pathlib
import re
import signal
import subprocess
import sys
import tempfile
import time

TIMING = re.compile(
    r"(?P<frames>\d+) frames showing the case at (?P<size>\d+x\d+) on (?P<renderer>.+?): "
    r"median frame (?P<all_frame_ms>[\d.]+) ms; "
    r"(?P<input_frames>\d+) frames with new input: median input-to-swap (?P<latency_ms>[\d.]+) ms, "
    r"p95 (?P<latency_p95>[\d.]+) ms, max (?P<latency_max>[\d.]+) ms\n"
    r"Frame pacing with new input: median frame (?P<frame_ms>[\d.]+) ms, p95 (?P<frame_p95>[\d.]+) ms, "
    r"max (?P<frame_max>[\d.]+) ms")

# The case loads from the library first and its first frame is drawn at
# full quality (seconds at 1920x1080 on llvmpipe); input starts after this
# and lasts until the end of the run.
LOAD_SECONDS = 10.0


def joystick_script(path, seconds):
    lines = ["0 attach"]
    t = int(LOAD_SECONDS * 1000)
    i = 0
    while t < seconds * 1000:
        lines.append(f"{t} axis 0 {20000 + 1500 * (i % 2)}")
        t += 50
        i += 1
    lines.append(f"{t} axis 0 0")
    path.write_text("\n".join(lines) + "\n")


def spacemouse_stream(path, seconds):
    lines = ["volfocus-evdev 1", "name 3Dconnexion SpaceMouse Compact", "id 256f c635"]
    lines += [f"axis {a} -350 350" for a in ("ABS_X", "ABS_Y", "ABS_Z", "ABS_RX", "ABS_RY", "ABS_RZ")]
    lines += ["button BTN_0", "button BTN_1"]
    t = int(LOAD_SECONDS * 1e6)
    i = 0
    while t < seconds * 1e6:
        lines.append(f"event {t} EV_ABS ABS_RZ {200 + 10 * (i % 2)}")
        lines.append(f"event {t} EV_SYN SYN_REPORT 0")
        t += 16000
        i += 1
    lines.append(f"event {t} EV_ABS ABS_RZ 0")
    lines.append(f"event {t} EV_SYN SYN_REPORT 0")
    path.write_text("\n".join(lines) + "\n")


def import_case(build, library, name):
    """phantom-full and phantom-small are imported once into the bench's
    library, so the kiosk loads them as a hospital's case, not generates them."""
    size = name.removeprefix("phantom-")
    case_id = f"bench-{name}"  # not the kiosk's built-in name, which it would generate
    if not (library / case_id / "case.json").exists():
        library.mkdir(parents=True, exist_ok=True)
        subprocess.run([str(build / "src/io/volfocus-import"), "--force", "--phantom", size, str(library / case_id)],
                       check=True, capture_output=True)
    return case_id


def run_kiosk(kiosk, library, case, size, seconds, device, work):
    width, height = size.split("x")
    command = [str(kiosk), "--windowed", size, "--no-evdev", "--allow-root", "--timing", "--cases", str(library),
               "--case", case, "--state-dir", str(work / "state")]
    env = dict(os.environ)
    if device == "joystick":
        script = work / "bench.joystick"
        joystick_script(script, seconds)
        command += ["--joystick-script", str(script)]
    if device == "3dmouse":
        stream = work / "bench.evdev"
        spacemouse_stream(stream, seconds)
        command += ["--evdev-replay", str(stream)]
    if device == "mouse":
        # The kiosk and xdotool share one Xvfb display; the drag starts in
        # the 3D pane (top right of the four) left of the focus region and
        # creeps right, three pixels on and two back, as a hand trembles.
        x0, y = int(width) * 9 // 16, int(height) * 5 // 16
        drag = (f"sleep {LOAD_SECONDS}; w=$(xdotool search --name VolFocus | head -1); "
                f"xdotool mousemove --window $w {x0} {y} mousedown 1; "
                f"end=$(( $(date +%s) + {int(seconds - LOAD_SECONDS)} )); "
                "while [ $(date +%s) -lt $end ]; do xdotool mousemove_relative -- 3 0; sleep 0.016; "
                "xdotool mousemove_relative -- -2 0; sleep 0.016; done; xdotool mouseup 1")
        shell = (f"{' '.join(map(str, command))} > {work}/out.txt 2> {work}/err.txt & k=$!; ({drag}) & d=$!; "
                 f"sleep {seconds}; kill -TERM $k; wait $k; kill $d 2>/dev/null; true")
        env["SDL_VIDEODRIVER"] = "x11"
        subprocess.run(["xvfb-run", "-a", "-s", f"-screen 0 {width}x{height}x24", "bash", "-c", shell], env=env,
                       check=True, timeout=seconds + 60)
    else:
        env["SDL_VIDEODRIVER"] = "offscreen"
        with open(work / "out.txt", "w") as out, open(work / "err.txt", "w") as err:
            process = subprocess.Popen(command, stdout=out, stderr=err, env=env)
            time.sleep(seconds)
            process.send_signal(signal.SIGTERM)
            process.wait(timeout=120)
    text = (work / "out.txt").read_text()
    match = TIMING.search(text)
    if not match:
        sys.exit(f"latency_bench.py: the kiosk printed no timing line for {device} on {case}:\n{text}\n"
                 f"{(work / 'err.txt').read_text()}")
    row = match.groupdict()
    if int(row["input_frames"]) < 10:
        sys.exit(f"latency_bench.py: only {row['input_frames']} frames had new input for {device} on {case}; "
                 f"the case loaded late or the input did not arrive (raise --seconds).\n{text}")
    return row


def write_report(out, lines):
    """out/report.md, written to a temporary name and renamed; and printed."""
    (out / "report.md.tmp").write_text("\n".join(lines) + "\n")
    os.replace(out / "report.md.tmp", out / "report.md")
    print("\n".join(lines))


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build")
    parser.add_argument("--out", default="bench-kiosk")
    parser.add_argument("--cases", default="phantom-full,phantom-small")
    parser.add_argument("--size", default="1920x1080")
    parser.add_argument("--seconds", type=float, default=20.0)
    parser.add_argument("--devices", default="mouse,joystick,3dmouse")
    args = parser.parse_args()
    build = pathlib.Path(args.build).resolve()
    kiosk = build / "kiosk" / "volfocus-kiosk"
    out = pathlib.Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    cases = args.cases.split(",")
    library = out / "cases"
    case_ids = {case: import_case(build, library, case) for case in cases}
    load_before = os.getloadavg()[0]
    rows = []
    # Devices round robin over the cases, so that load hits all alike.
    for device in args.devices.split(","):
        for case in cases:
            print(f"{device} on {case}", flush=True)
            with tempfile.TemporaryDirectory() as work:
                row = run_kiosk(kiosk, library, case_ids[case], args.size, args.seconds, device, pathlib.Path(work))
            row.update(device=device, case=case)
            rows.append(row)
    baseline = {r["device"]: r for r in rows if r["case"] == cases[-1]}
    lines = ["# Kiosk input-to-frame latency and frame pacing", "",
             f"volfocus-kiosk --timing at {args.size} (quad layout; the 3D pane drops to the interaction level "
             f"while moving) on {rows[0]['renderer']}, {args.seconds:.0f} s per run with input after "
             f"{LOAD_SECONDS:.0f} s; ratios against {cases[-1]} with the same device in this run. "
             f"Load average {load_before:.1f} at the start, {os.getloadavg()[0]:.1f} at the end.", "",
             "| device | case | frames with input | input-to-swap median ms | p95 ms | max ms | x baseline | "
             "frame median ms | frame p95 ms | frame max ms |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ratio = float(r["latency_ms"]) / max(float(baseline[r["device"]]["latency_ms"]), 1e-9)
        lines.append(f"| {r['device']} | {r['case']} | {r['input_frames']} | {r['latency_ms']} | "
                     f"{r['latency_p95']} | {r['latency_max']} | {ratio:.2f} | {r['frame_ms']} | {r['frame_p95']} | "
                     f"{r['frame_max']} |")
    write_report(out, lines)


if __name__ == "__main__":
    main()
