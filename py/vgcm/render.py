# SPDX-License-Identifier: GPL-2.0-or-later
"""Pictures of a VTK time series (vgcm.series) by VTK's own renderer, off screen: a PNG per frame, a strip of
frames side by side, and an MP4 where ffmpeg is installed.

    frames("out/uniaxial.pvd")                      [(time, {part: file})] from the .pvd
    render_frames(pvd, folder)                      folder/frame_00000.png, ... ; returns their paths
    render_strip(pvd, png, n=4)                     n frames, first to last (or chosen ones), side by side in one PNG
    to_mp4(folder, mp4)                             the PNGs as an MP4 (None without ffmpeg)
    scripts/render_series.py                        all of it from the command line (plain python3)

Each picture: the Laguerre cells at their current positions (light grey, cell edges drawn), optionally
shaded (white to dark grey) by the triangles' von Mises stress (`field='von_mises'`) or the displacement
magnitude (`field='displacement'`), the cracks so far as dots (tensile red, shear blue: vgcm.plots' colours), and a
line with the frame's step, strain, load and crack counts.  `warp` scales the displacement from the
reference configuration (1: as it is).  The camera and the colour range stay fixed over the frames.

Needs VTK's Python package (python3-vtk9) and, since Debian's VTK renders through X, a display: without
DISPLAY, `display()` starts a virtual X server (Xvfb -nolisten tcp, tools/install-deps.sh) for the
process and stops it at the end.  numpy, VTK and the standard library only: no YADE."""

import contextlib
import os
import shutil
import subprocess

import numpy as np

#: crack colours (matplotlib's tab:red, tab:blue, as vgcm.plots.CRACK_COLOURS)
CRACK_RGB = {1: (0.839, 0.153, 0.157), 2: (0.122, 0.467, 0.706)}


def frames(pvd):
    """The frames of a .pvd (vgcm.outputs.read_pvd) grouped by time: [(time, {part name: file})], in time order."""
    from .outputs import read_pvd

    out = {}
    for d in read_pvd(pvd):
        out.setdefault(d["time"], {})[d["name"]] = d["file"]
    return sorted(out.items())


@contextlib.contextmanager
def display():
    """A display for VTK's X renderer: DISPLAY if set, else a private Xvfb (no TCP) for the block's duration."""
    if os.environ.get("DISPLAY"):
        yield os.environ["DISPLAY"]
        return
    xvfb = shutil.which("Xvfb")
    if xvfb is None:
        raise RuntimeError("no DISPLAY and no Xvfb: install xvfb (tools/install-deps.sh) or run under a display")
    r, w = os.pipe()
    proc = subprocess.Popen(
        [xvfb, "-displayfd", str(w), "-screen", "0", "1920x1080x24", "-nolisten", "tcp"],
        pass_fds=(w,),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    os.close(w)
    with os.fdopen(r) as f:
        number = f.readline().strip()
    if not number:
        proc.kill()
        raise RuntimeError("Xvfb did not start")
    os.environ["DISPLAY"] = ":" + number
    try:
        yield os.environ["DISPLAY"]
    finally:
        del os.environ["DISPLAY"]
        proc.terminate()
        proc.wait()


def _read(path):
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    return r.GetOutput()


def _field(grid, name, default=0.0):
    a = grid.GetFieldData().GetArray(name)
    return a.GetTuple1(0) if a is not None else default


def _warped(grid, warp):
    """grid with its points at reference + warp x displacement (warp 1: unchanged)."""
    if warp == 1 or grid.GetPointData().GetArray("displacement") is None:
        return grid
    from vtkmodules.vtkFiltersGeneral import vtkWarpVector

    grid.GetPointData().SetActiveVectors("displacement")
    f = vtkWarpVector()
    f.SetInputData(grid)
    f.SetScaleFactor(warp - 1.0)
    f.Update()
    return f.GetOutput()


def _ranges(frame_list, field):
    """The fixed colour range of `field` over the frames: (0, 99th percentile of the last frame's values)."""
    from vtkmodules.util.numpy_support import vtk_to_numpy

    if field is None:
        return None
    _, files = frame_list[-1]
    if field == "von_mises":
        v = vtk_to_numpy(_read(files["triangles"]).GetCellData().GetArray("von_mises"))
    else:
        v = np.linalg.norm(vtk_to_numpy(_read(files["cells"]).GetPointData().GetArray("displacement")), axis=1)
    top = float(np.percentile(v, 99)) if len(v) else 1.0
    return (0.0, top if top > 0 else 1.0)


def _renderer(files, warp, field, scalar_range, viewport=(0, 0, 1, 1), height=900):
    """A vtkRenderer of one frame: cells, the optional field, the cracks, the caption."""
    import vtkmodules.vtkRenderingFreeType  # noqa: F401  (text)
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401  (the OpenGL back end)
    from vtkmodules.vtkCommonCore import vtkLookupTable
    from vtkmodules.vtkRenderingCore import vtkDataSetMapper, vtkRenderer, vtkTextActor

    ren = vtkRenderer()
    ren.SetViewport(*viewport)
    ren.SetBackground(1, 1, 1)
    cells = _read(files["cells"])
    if field == "von_mises":
        tri = _warped(_read(files["triangles"]), warp)
        m = vtkDataSetMapper()
        m.SetInputData(tri)
        m.SetScalarModeToUseCellFieldData()
        m.SelectColorArray("von_mises")
        m.SetScalarRange(*scalar_range)
        m.SetLookupTable(_greys(scalar_range))
        m.UseLookupTableScalarRangeOn()
        ren.AddActor(_actor(m))
    outline = _warped(cells, warp)
    m = vtkDataSetMapper()
    m.SetInputData(outline)
    if field == "displacement":
        from vtkmodules.vtkFiltersCore import vtkArrayCalculator

        calc = vtkArrayCalculator()
        calc.SetInputData(outline)
        calc.AddVectorArrayName("displacement")
        calc.SetFunction("mag(displacement)")
        calc.SetResultArrayName("u")
        calc.Update()
        m.SetInputData(calc.GetOutput())
        m.SetScalarModeToUsePointFieldData()
        m.SelectColorArray("u")
        m.SetLookupTable(_greys(scalar_range))
        m.UseLookupTableScalarRangeOn()
    else:
        m.ScalarVisibilityOff()
    a = _actor(m)
    p = a.GetProperty()
    p.EdgeVisibilityOn()
    p.SetEdgeColor(0.7, 0.7, 0.7)
    p.SetLineWidth(0.5)
    if field == "von_mises":
        p.SetRepresentationToWireframe()
        p.SetColor(0.55, 0.55, 0.55)
    elif field is None:
        p.SetColor(0.93, 0.93, 0.93)
    ren.AddActor(a)
    cracks = _read(files["cracks"])
    if cracks.GetNumberOfPoints():
        lut = vtkLookupTable()
        lut.SetNumberOfTableValues(3)
        lut.SetTableRange(0, 2)
        lut.SetTableValue(0, 0.3, 0.3, 0.3, 1)
        for code, rgb in CRACK_RGB.items():
            lut.SetTableValue(code, *rgb, 1)
        lut.Build()
        m = vtkDataSetMapper()
        m.SetInputData(cracks)
        m.SetScalarModeToUsePointFieldData()
        m.SelectColorArray("crack_type")
        m.SetColorModeToMapScalars()  # bytes are colours to VTK otherwise
        m.SetLookupTable(lut)
        m.UseLookupTableScalarRangeOn()
        a = _actor(m)
        a.GetProperty().SetPointSize(max(2.0, height / 250))
        a.GetProperty().SetRenderPointsAsSpheres(True)
        ren.AddActor(a)
    t = vtkTextActor()
    t.SetInput(
        f"step {int(_field(cells, 'step'))}   strain {100 * _field(cells, 'strain'):.3f} %\n"
        f"load {_field(cells, 'load') / 1e6:.1f} MPa   cracks {int(_field(cells, 'cracks_tensile'))} tensile, "
        f"{int(_field(cells, 'cracks_shear'))} shear" + (f"\ngrey: {_LEGEND[field](scalar_range[1])}" if field else "")
    )
    tp = t.GetTextProperty()
    tp.SetFontSize(_font(height))
    tp.SetColor(0, 0, 0)
    t.GetPositionCoordinate().SetCoordinateSystemToNormalizedViewport()
    t.GetPositionCoordinate().SetValue(0.03, 0.01)
    ren.AddActor2D(t)
    return ren


#: the caption of a field's grey scale, from its top
_LEGEND = {
    "von_mises": lambda top: f"von Mises stress 0 (white) - {top / 1e6:.0f} MPa",
    "displacement": lambda top: f"displacement 0 (white) - {top * 1e3:.3g} mm",
}


def _actor(mapper):
    from vtkmodules.vtkRenderingCore import vtkActor

    a = vtkActor()
    a.SetMapper(mapper)
    return a


def _greys(scalar_range):
    """White (0) to dark grey (the range's top): a field under the red and blue cracks."""
    from vtkmodules.vtkCommonCore import vtkLookupTable

    lut = vtkLookupTable()
    lut.SetTableRange(*scalar_range)
    lut.SetHueRange(0.0, 0.0)
    lut.SetSaturationRange(0.0, 0.0)
    lut.SetValueRange(1.0, 0.35)
    lut.Build()
    return lut


def _camera(ren, bounds):
    """A parallel projection of the xy plane fitted to bounds (xmin, xmax, ymin, ymax), with room for the caption."""
    cam = ren.GetActiveCamera()
    cx, cy = 0.5 * (bounds[0] + bounds[1]), 0.5 * (bounds[2] + bounds[3])
    cam.ParallelProjectionOn()
    cam.SetFocalPoint(cx, cy, 0)
    cam.SetPosition(cx, cy, 1)
    cam.SetViewUp(0, 1, 0)
    h = bounds[3] - bounds[2]
    cam.SetParallelScale(0.5 * h * 1.14)
    cam.SetFocalPoint(cx, cy - 0.06 * h, 0)
    cam.SetPosition(cx, cy - 0.06 * h, 1)
    ren.ResetCameraClippingRange()


def _bounds(frame_list, warp):
    b = np.array([np.inf, -np.inf, np.inf, -np.inf])
    for _, files in (frame_list[0], frame_list[-1]):
        g = _warped(_read(files["cells"]), warp).GetBounds()
        b = np.array([min(b[0], g[0]), max(b[1], g[1]), min(b[2], g[2]), max(b[3], g[3])])
    return b


def _width(bounds, height):
    """The picture's width [px] for `height`: the specimen's width with a margin (the camera shows 1.14 x its
    height), at least the caption's, even (for the MP4's encoder)."""
    w = height * 1.08 * (bounds[1] - bounds[0]) / (1.14 * (bounds[3] - bounds[2]))
    return 2 * int(max(w, 25 * _font(height)) / 2 + 0.5)


def _font(height):
    """The caption's font size [px] in a picture `height` pixels high."""
    return max(9, round(height / 55))


def _window(width, height):
    import vtkmodules.vtkRenderingOpenGL2  # noqa: F401
    from vtkmodules.vtkRenderingCore import vtkRenderWindow

    win = vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(int(width), int(height))
    return win


def _png(win, path):
    from vtkmodules.vtkIOImage import vtkPNGWriter
    from vtkmodules.vtkRenderingCore import vtkWindowToImageFilter

    win.Render()
    grab = vtkWindowToImageFilter()
    grab.SetInput(win)
    grab.ReadFrontBufferOff()
    grab.Update()
    w = vtkPNGWriter()
    w.SetCompressionLevel(9)
    w.SetFileName(path)
    w.SetInputConnection(grab.GetOutputPort())
    w.Write()
    return path


def render_frames(pvd, folder, height=900, warp=1.0, field=None):
    """One PNG per frame of `pvd`, folder/frame_<k>.png (k = 0, 1, ...; `height` pixels, the width from the
    specimen's aspect); returns their paths."""
    fl = frames(pvd)
    if not fl:
        raise ValueError(f"{pvd} lists no frame")
    os.makedirs(folder, exist_ok=True)
    bounds, rng = _bounds(fl, warp), _ranges(fl, field)
    width = _width(bounds, height)
    out = []
    with display():
        win = _window(width, height)
        for k, (_, files) in enumerate(fl):
            ren = _renderer(files, warp, field, rng, height=height)
            _camera(ren, bounds)
            win.AddRenderer(ren)
            out.append(_png(win, os.path.join(folder, f"frame_{k:05d}.png")))
            win.RemoveRenderer(ren)
        win.Finalize()
    return out


def render_strip(pvd, png, n=4, height=700, warp=1.0, field=None, picks=None):
    """n frames of `pvd` (first to last, evenly spread; or the frame numbers `picks`, negative from the end) side
    by side in one PNG; returns its path."""
    fl = frames(pvd)
    if not fl:
        raise ValueError(f"{pvd} lists no frame")
    if picks is None:
        picks = sorted({int(round(i)) for i in np.linspace(0, len(fl) - 1, min(n, len(fl)))})
    bad = [k for k in picks if not -len(fl) <= k < len(fl)]
    if bad:
        raise ValueError(f"frames {bad} out of range: {pvd} has {len(fl)} frames (0 to {len(fl) - 1})")
    bounds, rng = _bounds(fl, warp), _ranges(fl, field)
    each = _width(bounds, height)
    with display():
        win = _window(each * len(picks), height)
        for j, k in enumerate(picks):
            ren = _renderer(
                fl[k][1], warp, field, rng, viewport=(j / len(picks), 0, (j + 1) / len(picks), 1), height=height
            )
            _camera(ren, bounds)
            win.AddRenderer(ren)
        _png(win, png)
        win.Finalize()
    return png


def to_mp4(folder, mp4, fps=8):
    """folder/frame_%05d.png as an H.264 MP4 by ffmpeg; returns mp4, or None when ffmpeg is not installed."""
    ffmpeg = shutil.which("ffmpeg")
    if ffmpeg is None:
        return None
    subprocess.run(
        [
            ffmpeg,
            "-y",
            "-loglevel",
            "error",
            "-framerate",
            str(fps),
            "-i",
            os.path.join(folder, "frame_%05d.png"),
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
            "-c:v",
            "libx264",
            "-pix_fmt",
            "yuv420p",
            mp4,
        ],
        check=True,
        stdin=subprocess.DEVNULL,
    )
    return mp4
