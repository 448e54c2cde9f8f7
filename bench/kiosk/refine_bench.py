#!/usr/bin/python3
"""The picture follows the stick: the kiosk's 3D view with every effect on,
moving and refining (bench/kiosk/README.md, issue 24).

Runs the real volfocus-kiosk with --timing, the 3D pane maximised, on a
case with the volume lens at 2.5x, viewpoint attenuation, the highlight,
shading and the body mask on, and SDL's virtual joystick turning the head
the way a surgeon does: three times a turn of 2 s, a rest of 1 s, a nudge
of 0.1 s (which arrives while the picture refines), and a rest of 5 s; after
the last, a rest of 45 s, in which the full-quality picture finishes. Each
case runs twice in the same session: as the kiosk draws it (the
interaction level following the frame times, full quality refined in bands
between the frames) and with --one-shot (the fixed interactive level and
full quality in one frame, the kiosk before progressive refinement), the
baseline of the ratios.

Reports per case and way: input-to-swap median, p95 and max of the frames
with new input; the same for input that arrived while the picture refined;
frames per second while moving (from the median frame with new input); and
the time from rest to the finished full-quality picture.

    bench/kiosk/refine_bench.py [--build build] [--out bench-refine]
        [--cases phantom-tilt,phantom-noisy] [--size 1920x1080]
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

from latency_bench import TIMING as LATENCY_TIMING, write_report

# latency_bench's two lines, and the refinement line after them.
TIMING = re.compile(LATENCY_TIMING.pattern + r"\n"
    r"Refinement: (?P<refined>\d+) pictures refined to full quality, median (?P<refine_ms>[\d.]+) ms after the "
    r"scene came to rest, max (?P<refine_max>[\d.]+) ms; (?P<refining_frames>\d+) frames with input while "
    r"refining: median input-to-swap (?P<refining_latency>[\d.]+) ms, max (?P<refining_max>[\d.]+) ms")

SHARED = pathlib.Path(__file__).resolve().parents[2].parent / "shared" / "data" / "dicom"

# The case loads from the library and comes to rest before the first turn.
LOAD_SECONDS = 12.0
CYCLES = 3
TURN, REST, NUDGE, SETTLE = 2.0, 1.0, 0.1, 5.0
# After the last turn the head rests until the full-quality picture is
# finished (the one-shot frame of the noisy phantom with every effect takes
# 17 s on llvmpipe at 1920x1080).
FINAL_REST = 45.0


def joystick_script(path):
    lines = ["0 attach"]
    t = LOAD_SECONDS
    for _ in range(CYCLES):
        end = t + TURN
        i = 0
        while t < end:
            lines.append(f"{int(t * 1000)} axis 0 {20000 + 1500 * (i % 2)}")  # a hand's tremble
            t += 0.05
            i += 1
        lines.append(f"{int(t * 1000)} axis 0 0")
        t += REST
        lines.append(f"{int(t * 1000)} axis 0 12000")
        t += NUDGE
        lines.append(f"{int(t * 1000)} axis 0 0")
        t += SETTLE
    path.write_text("\n".join(lines) + "\n")
    return t - SETTLE + FINAL_REST


def import_case(build, library, name):
    case_id = f"bench-{name}"
    if (library / case_id / "case.json").exists():
        return case_id
    library.mkdir(parents=True, exist_ok=True)
    importer = str(build / "src/io/volfocus-import")
    if name == "phantom-tilt":
        command = [importer, "--force", str(SHARED / "phantom-tilt"), str(library / case_id)]
    else:
        command = [importer, "--force", "--phantom", name.removeprefix("phantom-"), str(library / case_id)]
    subprocess.run(command, check=True, capture_output=True)
    return case_id


def kiosk_env():
    env = dict(os.environ)
    env["SDL_VIDEODRIVER"] = "offscreen"
    return env


def effects_state(kiosk, library, case, size, state):
    """The case's own view as the kiosk opens it, then every effect on and
    the 3D pane maximised: the state the kiosk resumes."""
    path = state / "view-state.txt"
    process = subprocess.Popen([str(kiosk), "--windowed", size, "--no-evdev", "--allow-root", "--cases", str(library),
                                "--case", case, "--state-dir", str(state)], stdout=subprocess.DEVNULL,
                               stderr=subprocess.PIPE, env=kiosk_env())
    deadline = time.monotonic() + 120
    while not path.exists() and process.poll() is None and time.monotonic() < deadline:
        time.sleep(0.2)
    process.send_signal(signal.SIGTERM)
    _, err = process.communicate(timeout=120)
    if not path.exists():
        sys.exit(f"refine_bench.py: the kiosk saved no view of {case}:\n{err.decode()}")
    text = path.read_text()
    edits = [(r"^mapping \S+ \S+", "mapping lens 2.5"), (r"^attenuation \S+", "attenuation viewpoint"),
             (r"^highlight \S+", "highlight 1"), (r"^render .*$", "render shaded"),
             (r"^outside-body .*$", "outside-body hidden"), (r"^layout .*$", "layout 3 3")]
    for pattern, replacement in edits:
        text, n = re.subn(pattern, replacement, text, flags=re.M)
        if n != 1:
            sys.exit(f"refine_bench.py: {path} has no line matching {pattern!r}:\n{text}")
    path.write_text(text)
    return text


def run_kiosk(kiosk, library, case, size, state_text, one_shot, work):
    state = work / "state"
    state.mkdir()
    (state / "view-state.txt").write_text(state_text)
    script = work / "bench.joystick"
    seconds = joystick_script(script) + 1.0
    command = [str(kiosk), "--windowed", size, "--no-evdev", "--allow-root", "--timing", "--cases", str(library),
               "--state-dir", str(state), "--joystick-script", str(script)] + (["--one-shot"] if one_shot else [])
    with open(work / "out.txt", "w") as out, open(work / "err.txt", "w") as err:
        process = subprocess.Popen(command, stdout=out, stderr=err, env=kiosk_env())
        time.sleep(seconds)
        process.send_signal(signal.SIGTERM)
        process.wait(timeout=300)
    text = (work / "out.txt").read_text()
    (work.parent / f"{case}-{'one-shot' if one_shot else 'refined'}.txt").write_text(text)
    match = TIMING.search(text)
    if not match:
        sys.exit(f"refine_bench.py: the kiosk printed no timing lines for {case}:\n{text}\n"
                 f"{(work / 'err.txt').read_text()}")
    return match.groupdict()


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build")
    parser.add_argument("--out", default="bench-refine")
    parser.add_argument("--cases", default="phantom-tilt,phantom-noisy")
    parser.add_argument("--size", default="1920x1080")
    args = parser.parse_args()
    build = pathlib.Path(args.build).resolve()
    kiosk = build / "kiosk" / "volfocus-kiosk"
    out = pathlib.Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    library = out / "cases"
    load_before = os.getloadavg()[0]
    rows = []
    for name in args.cases.split(","):
        case = import_case(build, library, name)
        with tempfile.TemporaryDirectory() as work:
            state_text = effects_state(kiosk, library, case, args.size, pathlib.Path(work) / "state")
        for one_shot in (True, False):
            print(f"{name}, {'one shot' if one_shot else 'refined'}", flush=True)
            with tempfile.TemporaryDirectory(dir=out) as work:
                row = run_kiosk(kiosk, library, case, args.size, state_text, one_shot, pathlib.Path(work))
            row.update(case=name, way="one shot (baseline)" if one_shot else "refined")
            rows.append(row)
    lines = ["# The picture follows the stick: moving and refining with every effect on", "",
             f"volfocus-kiosk --timing at {args.size}, the 3D pane maximised, lens 2.5x, viewpoint attenuation, "
             f"highlight, shading, body mask; on {rows[0]['renderer']}. The virtual joystick turns the head "
             f"{CYCLES} times for {TURN:.0f} s, rests {REST:.0f} s, nudges {NUDGE:.1f} s (arriving while the "
             f"picture refines) and rests {SETTLE:.0f} s. Load average {load_before:.1f} at the start, "
             f"{os.getloadavg()[0]:.1f} at the end. Ratios: refined / one shot, same case, same run.", "",
             "| case | way | frames with input | input-to-swap median ms | p95 ms | max ms | moving fps | "
             "input while refining: frames | median ms | max ms | rest to full quality median ms | max ms |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        fps = 1000.0 / max(float(r["frame_ms"]), 1e-9)
        lines.append(f"| {r['case']} | {r['way']} | {r['input_frames']} | {r['latency_ms']} | {r['latency_p95']} | "
                     f"{r['latency_max']} | {fps:.1f} | {r['refining_frames']} | {r['refining_latency']} | "
                     f"{r['refining_max']} | {r['refine_ms']} | {r['refine_max']} |")
    lines += ["", "| case | max input-to-swap, refined / one shot | moving fps, refined / one shot | "
              "rest to full quality, refined / one shot |", "|---|---|---|---|"]
    for name in args.cases.split(","):
        base, new = [r for r in rows if r["case"] == name]
        ratio = lambda key: float(new[key]) / max(float(base[key]), 1e-9)
        lines.append(f"| {name} | {ratio('latency_max'):.2f} | {float(base['frame_ms']) / max(float(new['frame_ms']), 1e-9):.2f} | "
                     f"{ratio('refine_ms'):.2f} |")
    write_report(out, lines)


if __name__ == "__main__":
    main()
