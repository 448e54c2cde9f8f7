#!/usr/bin/python3
"""VolFocus against VTK 9 on the same scene (bench/vtk/README.md).

For every case, image size and step: volfocus-bench-vtk-scene writes the
scene, the CPU reference and our GPU image with its median time; then
vtk_render.py renders the same scene with vtkFixedPointVolumeRayCastMapper
and vtkOpenGLGPUVolumeRayCastMapper under xvfb-run; every image is compared
with the reference by the same measure (volfocus-bench-vtk-scene --compare).
Writes OUT/report.md and OUT/results.csv; the baseline of every ratio is
VTK's fixed-point mapper measured in the same run.

    bench/vtk/run_comparison.py [--build build] [--out bench-vtk]
        [--cases small,tilt,noisy,DIR...] [--sizes 640x480] [--steps 0.5,1,2] [--frames 5]
"""

import argparse
import csv
import json
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
TILT = ROOT.parent / "shared" / "data" / "dicom" / "phantom-tilt"


def run(command, attempts=1, **kwargs):
    for attempt in range(attempts):
        result = subprocess.run(command, capture_output=True, text=True, **kwargs)
        if result.returncode == 0:
            break
    if result.returncode != 0:
        sys.exit(f"run_comparison.py: {' '.join(map(str, command))} failed ({result.returncode}):\n"
                 f"{result.stderr}{result.stdout}")
    return result.stdout


def case_dir(name, build, out):
    """A phantom ('noisy': the full phantom on the couch with a CTA's noise)
    or 'tilt' is imported once into OUT/cases; anything else is the folder
    of a case."""
    target = out / "cases" / name
    if name in ("tiny", "small", "full", "noisy", "tilt"):
        if not (target / "case.json").exists():
            target.parent.mkdir(parents=True, exist_ok=True)
            source = ["--phantom", name] if name != "tilt" else [str(TILT)]
            run([build / "src/io/volfocus-import", "--force", *source, target])
        return target
    return pathlib.Path(name)


def compare(build, image, reference):
    return json.loads(run([build / "bench/vtk/volfocus-bench-vtk-scene", "--compare", image, reference]))


def equal_psnr_lines(rows):
    """The target read at equal or better PSNR: for every VTK image, the
    fastest image of our full-quality renderer (all pixels, with or without
    refinement, any step of the run) whose PSNR against the reference is at
    least VTK's. Equal steps alone compare images of different error."""
    lines = ["", "## At equal or better PSNR", "",
             "For every VTK image, the fastest VolFocus full-quality image (all pixels, with or without "
             "refinement, any step of this run) whose PSNR is at least VTK's; the ratio is its time over VTK's.", "",
             "| case | size | VTK mapper, step | VTK ms | VTK PSNR dB | VolFocus image, step | VolFocus ms "
             "| VolFocus PSNR dB | ratio |", "|---|---|---|---|---|---|---|---|---|"]
    for vtk in rows:
        if not vtk["renderer"].startswith("VTK"):
            continue
        ours = [r for r in rows if r["renderer"].startswith("VolFocus, full quality") and r["case"] == vtk["case"]
                and r["size"] == vtk["size"] and r["psnr_db"] >= vtk["psnr_db"]]
        mapper = f"{vtk['renderer'].removeprefix('VTK ')}, {vtk['step_voxels']}"
        if not ours:
            lines.append(f"| {vtk['case']} | {vtk['size']} | {mapper} | {vtk['median_ms']} | {vtk['psnr_db']} "
                         "| none of this run's steps | - | - | - |")
            continue
        best = min(ours, key=lambda r: r["median_ms"])
        lines.append(f"| {vtk['case']} | {vtk['size']} | {mapper} | {vtk['median_ms']} | {vtk['psnr_db']} "
                     f"| {best['renderer'].removeprefix('VolFocus, ')}, {best['step_voxels']} | {best['median_ms']} "
                     f"| {best['psnr_db']} | {best['median_ms'] / vtk['median_ms']:.2f} |")
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default="build")
    parser.add_argument("--out", default="bench-vtk")
    parser.add_argument("--cases", default="small,tilt,noisy")
    parser.add_argument("--sizes", default="640x480")
    parser.add_argument("--steps", default="0.5,1,2")
    parser.add_argument("--frames", type=int, default=5)
    parser.add_argument("--shading", action="store_true",
                        help="both renderers lit with the same terms (ambient 0.1, diffuse 0.9, specular 0.2, power 10)")
    args = parser.parse_args()
    build = pathlib.Path(args.build).resolve()
    out = pathlib.Path(args.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    load_before = os.getloadavg()[0]
    rows = []
    for name in args.cases.split(","):
        case = case_dir(name, build, out)
        for size in args.sizes.split(","):
            for step in args.steps.split(","):
                scene_dir = out / f"{pathlib.Path(name).name}-{size}-step{step}"
                print(f"{name} {size} step {step}", flush=True)
                scene = json.loads(run([build / "bench/vtk/volfocus-bench-vtk-scene", "--case", case, "--size", size,
                                        "--step", step, "--frames", str(args.frames), "--interactive-too",
                                        *(["--shading"] if args.shading else []), "--out", scene_dir]))
                # xvfb-run -a now and then hands VTK a display whose server is
                # not up yet ("bad X server connection"); a second start works.
                vtk = json.loads(run(["xvfb-run", "-a", "-s", "-screen 0 1920x1080x24",
                                      str(ROOT / "bench/vtk/vtk_render.py"), scene_dir, str(args.frames)],
                                     attempts=3))
                ours = scene["volfocus"]
                base_ms = vtk["fixed-point"]["median_ms"]
                moving = scene["volfocus_interactive"]
                unrefined = scene["volfocus_unrefined"]
                entries = [("VolFocus, full quality", ours["median_ms"], ours, "volfocus.png"),
                           ("VolFocus, full quality without refinement", unrefined["median_ms"], unrefined,
                            "volfocus-unrefined.png"),
                           (f"VolFocus, interaction level (1/{moving['pixel_divisor']} pixels, step "
                            f"{moving['step_voxels']})", moving["median_ms"], moving, "volfocus-interactive.png")]
                for mapper, title in (("fixed-point", "VTK vtkFixedPointVolumeRayCastMapper"),
                                      ("gpu", "VTK vtkOpenGLGPUVolumeRayCastMapper")):
                    error = compare(build, vtk[mapper]["png"], scene_dir / "reference.png")
                    entries.append((title, vtk[mapper]["median_ms"], error, f"vtk-{mapper}.png"))
                for title, ms, error, png in entries:
                    rows.append({"case": pathlib.Path(name).name, "size": size, "step_voxels": step,
                                 "renderer": title, "median_ms": round(ms, 1),
                                 "ratio_to_vtk_fixed_point": round(ms / base_ms, 2),
                                 "psnr_db": round(error["psnr"], 1), "rmse": round(error["rmse"], 5),
                                 "max": round(error["max"], 3), "image": f"{scene_dir.name}/{png}",
                                 "gl_renderer": scene["renderer"], "vtk": vtk["vtk_version"]})
    with open(out / "results.csv.tmp", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        writer.writeheader()
        writer.writerows(rows)
    os.replace(out / "results.csv.tmp", out / "results.csv")
    lines = ["# VolFocus against VTK 9 on the same scene", "",
             f"GL renderer: {rows[0]['gl_renderer']}; VTK {rows[0]['vtk']} under xvfb-run on the same Mesa. "
             f"Median of {args.frames} frames after one untimed frame, in the order of the rows; error against our CPU reference "
             "(double precision, 0.125-voxel step) over the 8-bit RGB image. The 1-minute load average was "
             f"{load_before:.1f} at the start and {os.getloadavg()[0]:.1f} at the end.", "",
             "| case | size | step (voxels) | renderer | median ms | x VTK fixed-point | PSNR dB | RMSE | max |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['case']} | {r['size']} | {r['step_voxels']} | {r['renderer']} | {r['median_ms']} | "
                     f"{r['ratio_to_vtk_fixed_point']} | {r['psnr_db']} | {r['rmse']} | {r['max']} |")
    lines += equal_psnr_lines(rows)
    (out / "report.md.tmp").write_text("\n".join(lines) + "\n")
    os.replace(out / "report.md.tmp", out / "report.md")
    print("\n".join(lines))


if __name__ == "__main__":
    main()
