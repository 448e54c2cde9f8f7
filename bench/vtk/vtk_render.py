#!/usr/bin/python3
"""VTK 9's side of the comparison (bench/vtk/README.md).

Rebuilds the scene that volfocus-bench-vtk-scene wrote (scene.json: the
volume, camera, transfer function ramps, opacity unit length and step) with
each of VTK's ray casting mappers, renders it FRAMES times after one untimed
frame, and writes vtk-<mapper>.png and the median milliseconds.

Run under xvfb-run: VTK's Debian build renders through X (Mesa's llvmpipe
with no GPU), the same rasteriser our EGL context uses.

    xvfb-run -a -s "-screen 0 1920x1080x24" bench/vtk/vtk_render.py SCENE_DIR [FRAMES]
"""

import json
import statistics
import sys
import time

import vtk


def load_volume(scene):
    nx, ny, nz = (int(n) for n in scene["dimensions"])
    with open(scene["volume_raw"], "rb") as f:
        raw = f.read()
    expected = nx * ny * nz * 2
    if len(raw) != expected:
        sys.exit(f"vtk_render.py: '{scene['volume_raw']}' has {len(raw)} bytes; "
                 f"{nx} x {ny} x {nz} int16 voxels need {expected}.")
    # volume.raw is int16 little endian, x fastest, as VTK's point order;
    # vtkImageImport reads native order, which is little endian on x86-64.
    if sys.byteorder != "little":
        sys.exit("vtk_render.py: volume.raw is little endian; this machine is not.")
    importer = vtk.vtkImageImport()
    importer.CopyImportVoidPointer(raw, len(raw))
    importer.SetDataScalarTypeToShort()
    importer.SetNumberOfScalarComponents(1)
    importer.SetWholeExtent(0, nx - 1, 0, ny - 1, 0, nz - 1)
    importer.SetDataExtentToWholeExtent()
    importer.SetDataSpacing(*scene["spacing_mm"])
    importer.SetDataOrigin(0.0, 0.0, 0.0)
    importer.Update()
    return importer


def user_matrix(scene):
    """voxel_to_lps with the spacing taken out of its columns: VTK's image
    data carries the spacing, the volume's matrix the rotation and origin."""
    m = scene["voxel_to_lps"]
    spacing = scene["spacing_mm"]
    matrix = vtk.vtkMatrix4x4()
    for r in range(4):
        for c in range(4):
            value = m[r][c]
            if c < 3 and r < 3:
                value /= spacing[c]
            matrix.SetElement(r, c, value)
    return matrix


def volume_property(scene):
    c0, g0, c1, g1 = scene["colour_knots"]
    o0, a0, o1, a1 = scene["opacity_knots"]
    colour = vtk.vtkColorTransferFunction()
    colour.AddRGBPoint(c0, g0, g0, g0)
    colour.AddRGBPoint(c1, g1, g1, g1)
    opacity = vtk.vtkPiecewiseFunction()
    opacity.AddPoint(o0, a0)
    opacity.AddPoint(o1, a1)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(colour)
    prop.SetScalarOpacity(opacity)
    prop.SetScalarOpacityUnitDistance(scene["opacity_unit_mm"])
    prop.SetInterpolationTypeToLinear()
    if "shading" in scene:
        # The same Blinn-Phong terms under the renderer's default headlight.
        ambient, diffuse, specular, power = scene["shading"]
        prop.ShadeOn()
        prop.SetAmbient(ambient)
        prop.SetDiffuse(diffuse)
        prop.SetSpecular(specular)
        prop.SetSpecularPower(power)
    else:
        prop.ShadeOff()
    return prop


def make_mapper(name, scene, image):
    if name == "gpu":
        mapper = vtk.vtkOpenGLGPUVolumeRayCastMapper()
        mapper.SetUseJittering(0)
    else:
        mapper = vtk.vtkFixedPointVolumeRayCastMapper()
        mapper.SetImageSampleDistance(1.0)
        mapper.SetMinimumImageSampleDistance(1.0)
        mapper.SetMaximumImageSampleDistance(1.0)
        mapper.SetInteractiveSampleDistance(scene["step_mm"])
    mapper.SetAutoAdjustSampleDistances(0)
    mapper.SetSampleDistance(scene["step_mm"])
    mapper.SetBlendModeToComposite()
    mapper.SetInputConnection(image.GetOutputPort())
    return mapper


def render(name, scene, image, frames, out_dir):
    width, height = (int(n) for n in scene["size"])
    volume = vtk.vtkVolume()
    volume.SetMapper(make_mapper(name, scene, image))
    volume.SetProperty(volume_property(scene))
    volume.SetUserMatrix(user_matrix(scene))
    renderer = vtk.vtkRenderer()
    renderer.SetBackground(0.0, 0.0, 0.0)
    renderer.AddVolume(volume)
    camera = renderer.GetActiveCamera()
    cam = scene["camera"]
    camera.SetPosition(*cam["eye"])
    camera.SetFocalPoint(*cam["target"])
    camera.SetViewUp(*cam["up"])
    camera.SetViewAngle(cam["field_of_view_y_degrees"])
    renderer.ResetCameraClippingRange()
    window = vtk.vtkRenderWindow()
    window.SetOffScreenRendering(1)
    window.SetMultiSamples(0)
    window.SetSize(width, height)
    window.AddRenderer(renderer)
    window.Render()  # uploads the volume and compiles the shaders; not timed
    times = []
    for _ in range(frames):
        start = time.perf_counter()
        window.Render()
        times.append((time.perf_counter() - start) * 1e3)
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    grab.SetInputBufferTypeToRGB()
    grab.ReadFrontBufferOff()
    grab.Update()
    path = f"{out_dir}/vtk-{name}.png"
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    gl = window.ReportCapabilities().splitlines()
    renderer_line = next((l.split(":", 1)[1].strip() for l in gl if "OpenGL renderer string" in l), "unknown")
    return {"median_ms": statistics.median(times), "frames": frames, "png": path, "renderer": renderer_line}


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    out_dir = sys.argv[1]
    frames = int(sys.argv[2]) if len(sys.argv) == 3 else 5
    with open(f"{out_dir}/scene.json") as f:
        scene = json.load(f)
    image = load_volume(scene)
    results = {"vtk_version": vtk.vtkVersion.GetVTKVersion()}
    for name in ("fixed-point", "gpu"):
        results[name] = render(name, scene, image, frames, out_dir)
    print(json.dumps(results, indent=2, sort_keys=True))


if __name__ == "__main__":
    main()
