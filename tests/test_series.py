# SPDX-License-Identifier: GPL-2.0-or-later
"""The VTK time series (vgcm.series, vgcm.outputs.write_vtu / write_pvd): every file read back by VTK's own reader
(vtkXMLUnstructuredGridReader), on small specimens.

The frames must carry every array at the right length, at strictly increasing times that are the kept curves'
steps; the last frame must be the run's final state; the held bottom face must not move; a control that rewinds
the scene must leave no frame of the rows it dropped; the series must change no number of the run; and the
render script must draw the frames without a display."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = Path(os.environ.get("VGCM_BUILD_DIR", ROOT / "build"))
sys.path.insert(0, str(ROOT / "tests"))
from test_pins import SMALL, check, pinned  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:Overwriting yade.params")  # config.parameters in this process
pytest.importorskip("vtkmodules.vtkIOXML", reason="VTK's Python package (python3-vtk9, tools/install-deps.sh)")


def run_small(tmp_path, every, *args):
    """A small uniaxial test in this process with a Series every `every` samples: (scene, result, series, anchor
    node, bottom-face nodes)."""
    from vgcm import boundary, config, protocols
    from vgcm.series import Series

    p = config.parameters("uniaxial", SMALL + list(args))
    asm = config.make_specimen(p)
    mat, _ = config.make_material(p)
    scene = config.make_scene(asm, mat, p)
    faces = boundary.Faces(asm, mat.thickness)
    ((c, k),) = boundary.bottom_anchor(faces)  # as vgcm.boundary.specimen_faces picks it
    bottom = sorted({int(asm.cells["first_node"][c]) + k for c, k in faces.vertices[boundary.BOTTOM]})
    series = Series(str(tmp_path), "uniaxial", every)
    res = protocols.compression(scene, load=config.make_loading(p), observers=[series])
    return scene, res, series, int(asm.cells["first_node"][c]) + k, bottom


def frames_of(pvd):
    from vgcm import outputs, render

    return [(t, {part: outputs.read_vtu(f) for part, f in files.items()}) for t, files in render.frames(pvd)]


def test_writer_takes_2d_and_3d_cells(tmp_path):
    """Polygons, vertices, tetrahedra and polyhedra come back with their types, points and data."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkFiltersVerdict import vtkCellSizeFilter
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

    from vgcm import outputs

    pts = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, 0, 1], [0, 1, 1], [1, 1, 1]], float) + 2
    cube = [[[2, 4, 1, 0], [3, 5, 7, 6], [0, 1, 5, 3], [1, 4, 7, 5], [4, 2, 6, 7], [2, 0, 3, 6]]]
    path = outputs.write_vtu(
        tmp_path / "mixed.vtu",
        pts,
        [
            ("tetra", np.array([[0, 1, 2, 3]])),
            ("polyhedron", cube),
            ("polygon", [[0, 1, 4, 2], [3, 5, 6]]),
            ("vertex", np.array([[7]])),
        ],
        point_data={"u": np.ones((8, 2))},
        cell_data={"id": np.arange(5)},
        field_data={"step": 7},
    )
    d = outputs.read_vtu(path)
    assert list(d["types"]) == [10, 42, 7, 7, 1]
    assert list(np.diff(d["offsets"])) == [4, 8, 4, 3, 1]
    assert d["point_data"]["u"].shape == (8, 3) and np.all(d["point_data"]["u"][:, 2] == 0)  # 2D vectors get z = 0
    assert list(d["cell_data"]["id"]) == list(range(5)) and d["field_data"]["step"][0] == 7
    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    size = vtkCellSizeFilter()
    size.SetInputData(r.GetOutput())
    size.Update()
    vol = vtk_to_numpy(size.GetOutput().GetCellData().GetArray("Volume"))
    assert vol[:2] == pytest.approx([1 / 6, 1.0])  # the tetrahedron and the cube, faces and all
    empty = outputs.read_vtu(
        outputs.write_vtu(
            tmp_path / "empty.vtu", np.zeros((0, 2)), [("vertex", np.zeros((0, 1), int))], point_data={"a": np.zeros(0)}
        )
    )
    assert len(empty["points"]) == 0 and len(empty["point_data"]["a"]) == 0


@pytest.mark.parametrize(
    "args",
    [["control='constant'"], ["model='rigid'", "law='bilinear'", "control='constant'"]],
    ids=["flexible-brittle", "rigid-bilinear"],
)
def test_series_of_a_uniaxial_test(tmp_path, args):
    """Arrays and lengths, times = the curves' steps at every 20th row and the end, last frame = final state,
    the bottom face held (y of all its nodes, x of its anchor), the cracks' records consistent."""
    every = 20
    scene, res, series, anchor, bottom = run_small(tmp_path, every, *args)
    asm, c = scene.assembly, res.curves
    frames = frames_of(series.pvd)
    times = [t for t, _ in frames]
    rows = len(c["step"])
    want = list(c["step"][::every]) + ([res.steps] if (rows - 1) % every else [])
    assert times == [float(t) for t in want] and np.all(np.diff(times) > 0)
    assert len(frames) > 5 and times[-1] == res.steps
    assert sorted(os.listdir(series.dir)) == sorted(os.path.basename(p) for _, ps in series.frames for p in ps.values())
    nn, nc, nt = len(asm.nodes), len(asm.cells), len(asm.triangles)
    for t, f in frames:
        cells, tri, pts, cr = f["cells"], f["triangles"], f["points"], f["cracks"]
        assert cells["points"].shape == (nn, 3) and len(cells["types"]) == nc and set(cells["types"]) == {7}
        assert tri["points"].shape == (nn, 3) and len(tri["types"]) == nt and set(tri["types"]) == {5}
        for g in (cells, tri):
            assert g["point_data"]["displacement"].shape == (nn, 3) and g["point_data"]["velocity"].shape == (nn, 3)
            np.testing.assert_allclose(
                g["points"][:, :2] - g["point_data"]["displacement"][:, :2], asm.nodes, atol=1e-7
            )
            u = g["point_data"]["displacement"]
            assert np.abs(u[bottom, 1]).max() <= 1e-12 and np.abs(u[anchor]).max() <= 1e-12  # the held face
        assert (
            list(cells["cell_data"]["cell"]) == list(range(nc))
            and cells["cell_data"]["flexible"].sum() == scene.flexible_cells
        )
        assert list(tri["cell_data"]["cell"]) == list(asm.node_cell[asm.triangles[:, 0]])
        s = tri["cell_data"]["stress"]
        assert s.shape == (nt, 6) and np.all(s[:, [2, 4, 5]] == 0)
        vm = np.sqrt(s[:, 0] ** 2 - s[:, 0] * s[:, 1] + s[:, 1] ** 2 + 3 * s[:, 3] ** 2)
        np.testing.assert_allclose(tri["cell_data"]["von_mises"], vm, rtol=1e-5, atol=1e-3)
        n = len(pts["points"])
        assert n > 0
        assert all(len(pts["point_data"][k]) == n for k in ("damage", "broken", "crack_type", "cohesive", "fn", "fs"))
        fd = cells["field_data"]
        ncr = int(fd["cracks_tensile"][0] + fd["cracks_shear"][0])
        cohesive_broken = int(((pts["point_data"]["broken"] == 1) & (pts["point_data"]["cohesive"] == 1)).sum())
        assert len(cr["points"]) == ncr >= cohesive_broken  # (a contact that separates takes its points along)
        assert np.all(cr["point_data"]["step"] <= t) and set(cr["point_data"]["crack_type"]) <= {1, 2}
        assert int(fd["step"][0]) == t
    last = frames[-1][1]
    cp = scene.contact_points()
    np.testing.assert_array_equal(last["points"]["point_data"]["damage"], cp["damage"].astype(np.float32))
    np.testing.assert_array_equal(last["points"]["point_data"]["crack_type"], cp["crack_type"])
    np.testing.assert_array_equal(last["cells"]["points"][:, :2], scene.node_positions().astype(np.float32))
    np.testing.assert_array_equal(
        last["cells"]["point_data"]["velocity"][:, :2], scene.node_velocities().astype(np.float32)
    )
    if not scene.flexible_cells:  # rigid cells carry no stress
        assert (
            not last["triangles"]["cell_data"]["stress"].any() and not last["triangles"]["cell_data"]["von_mises"].any()
        )
    else:
        assert last["triangles"]["cell_data"]["von_mises"].max() > 1e6
    cr = last["cracks"]["point_data"]
    assert int((cr["crack_type"] == 1).sum()) == c["cracks_tensile"][-1]
    assert int((cr["crack_type"] == 2).sum()) == c["cracks_shear"][-1]
    assert ((cr["strain"] >= 0) & (cr["strain"] <= c["eps_a"].max() + 1e-9)).all() and cr["strain"].max() > 0
    assert last["cells"]["field_data"]["strain"][0] == pytest.approx(c["eps_a"][-1])


@pytest.mark.parametrize(
    "args, rewound",
    [
        (["control='adaptive'"], lambda record: record["discarded_steps"] > 0),
        (["control='bracket'", "levels=(2.4e-3,)", "hold_max=4000"], lambda record: record["hold_steps"] > 0),
    ],
    ids=["adaptive", "bracket"],
)
def test_frames_follow_the_kept_curves_of_a_rewinding_control(tmp_path, args, rewound):
    """'adaptive' and 'bracket' rewind the scene (O.loadTmp): the frames left are those of the final curves' rows,
    at their steps, with no file of a dropped row (the adaptive probe's and rewound rows, the bracket's holds)."""
    every = 10
    scene, res, series, anchor, bottom = run_small(tmp_path, every, *args)
    c = res.curves
    assert rewound(res.extra["control"])  # it did rewind
    times = [t for t, _ in frames_of(series.pvd)]
    rows = len(c["step"])
    want = list(c["step"][::every]) + ([c["step"][-1]] if (rows - 1) % every else [])
    assert times[:-1] == [float(t) for t in want[:-1]] and np.all(np.diff(times) > 0)
    assert len(os.listdir(series.dir)) == 4 * len(times)
    last = frames_of(series.pvd)[-1][1]
    np.testing.assert_array_equal(
        last["points"]["point_data"]["damage"], scene.contact_points()["damage"].astype(np.float32)
    )


def test_series_changes_no_number_and_the_script_writes_it(tmp_path):
    """scripts/uniaxial.py with vtk_every=50 gives the pinned figures and curves of small-uniaxial, and the series."""
    import json

    r = subprocess.run(
        [str(BUILD / "bin" / "yade"), "-j", "1", "-n", "-x", str(ROOT / "scripts" / "uniaxial.py")]
        + SMALL
        + ["vtk_every=50", f"OUT={tmp_path}/o"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
        stdin=subprocess.DEVNULL,
    )
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    check("small-uniaxial", pinned(tmp_path / "o", "uniaxial"))
    s = json.loads((tmp_path / "o" / "uniaxial.json").read_text())["series"]
    assert s["pvd"] == "uniaxial.pvd" and s["every"] == 50 and s["frames"] >= 3 and s["bytes"] > 0
    assert len(os.listdir(tmp_path / "o" / "uniaxial_series")) == 4 * s["frames"]


@pytest.mark.parametrize("value", [-1, 2.5, True, "10"])
def test_vtk_every_is_checked(value):
    from vgcm import config

    p = config.defaults("uniaxial")
    p["vtk_every"] = value
    with pytest.raises(ValueError, match="vtk_every must be >= 0 \\(an integer\\)"):
        config.check(p)


def test_render_script_draws_the_frames_headless(tmp_path):
    """scripts/render_series.py under plain python3 without DISPLAY: one PNG per frame, and a strip."""
    if not shutil.which("Xvfb"):
        pytest.skip("no Xvfb (tools/install-deps.sh installs xvfb)")
    scene, res, series, *_ = run_small(tmp_path, 200)
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    script = str(ROOT / "scripts" / "render_series.py")
    run = lambda *args: subprocess.run(
        ["/usr/bin/python3", script, series.pvd, "--height", "300", *args],
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        stdin=subprocess.DEVNULL,
    )
    r = run("--out", str(tmp_path / "png"), "--field", "von_mises")
    assert r.returncode == 0, r.stdout + r.stderr
    pngs = sorted((tmp_path / "png").glob("frame_*.png"))
    assert len(pngs) == len(series.frames) >= 2
    mp4 = tmp_path / "uniaxial.mp4"  # beside the .pvd, where ffmpeg is installed
    assert mp4.exists() == bool(shutil.which("ffmpeg")) and (not mp4.exists() or mp4.stat().st_size > 1000)
    r = run("--strip", "3", "--png", str(tmp_path / "strip.png"))
    assert r.returncode == 0, r.stdout + r.stderr
    from vtkmodules.vtkIOImage import vtkPNGReader

    for png, width in ((pngs[-1], None), (tmp_path / "strip.png", 3)):
        rd = vtkPNGReader()
        rd.SetFileName(str(png))
        rd.Update()
        x0, x1, y0, y1, _, _ = rd.GetOutput().GetExtent()
        assert y1 + 1 == 300 and (width is None or x1 + 1 >= 3 * 300 * 0.5 * 0.9)
        from vtkmodules.util.numpy_support import vtk_to_numpy

        px = vtk_to_numpy(rd.GetOutput().GetPointData().GetScalars())
        assert len(np.unique(px[:, 0])) > 10  # a picture, not a blank window
