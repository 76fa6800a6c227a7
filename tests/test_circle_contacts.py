# SPDX-License-Identifier: GPL-2.0-or-later
"""Circle contacts (cells that were not Laguerre neighbours): their width (circleWidth, and
platenWidth with a Brazilian platen), the platens' friction (platenFriction), the counter
Law2_VgcmGeom_VgcmPhys_CohesiveFrictional.circleContacts and the script parameters circle_width,
new_contacts, platen_width, platen_friction."""

import csv
import json

import pytest

import vgcm
from vgcm import boundary, config, lab

T = 0.08
R = 0.005


def _row():
    """Three 10 x 10 mm cells in a row (circles of radius 5 mm): Laguerre contacts 0-1 and 1-2 only."""
    return vgcm.from_circles(
        [[0.005, 0.005], [0.015, 0.005], [0.025, 0.005]],
        [R, R, R],
        [(0, 0), (0.03, 0), (0.03, 0.01), (0, 0.01)],
        thickness=T,
    )


@pytest.fixture(scope="module")
def row():
    return _row()


def _meet(asm, circle_width=2.0, approach=-1e-6, radius2=None):
    """Rigid cells 0 and 2 made to meet as circles (the middle cell taken away, cell 2 put 0.1 mm into
    cell 0's circle, then moving at `approach` m per step along x); returns (scene, the 0-2 interaction)."""
    from yade.wrapper import Omega

    O = Omega()
    mat = vgcm.material(**vgcm.TABLE1["rigid-brittle"])
    scene = vgcm.build(asm, mat, model="rigid", new_contacts=True, circle_width=circle_width)
    for b in O.bodies:
        b.dynamic = False
    O.bodies[0].dynamic = True  # the collider pairs a dynamic body
    if radius2 is not None:
        O.bodies[2].shape.radius = radius2
    O.bodies[1].state.pos = (0.015, 0.02, 0)  # the middle cell away
    r2 = O.bodies[2].shape.radius
    O.bodies[2].state.pos = (0.005 + R + r2 - 1e-4, 0.005, 0)
    O.bodies[2].state.vel = (approach, 0, 0)
    O.run(2, True)
    assert O.interactions.has(0, 2) and O.interactions[0, 2].isReal
    return scene, O.interactions[0, 2]


@pytest.mark.parametrize("w", [0.5, 1.0, 2.0, 3.0])
def test_circle_contact_stiffness_scales_with_circle_width(row, w):
    """k_n = K_n x circleWidth x min(R) x t (F27), the smaller radius being cell 2's 4 mm."""
    scene, I = _meet(row, circle_width=w, radius2=0.004)
    mat = scene.material
    assert scene.loop.geomDispatcher.functors[0].circleWidth == w
    assert not I.geom.laguerre and not I.phys.cohesive
    assert I.geom.width == w * 0.004
    assert I.geom.areas[0] == w * 0.004 * T
    assert I.phys.kn[0] == mat.kn * (w * 0.004 * T)
    assert I.phys.mu == mat.mu  # not a platen: the material's friction


def test_default_width_is_the_smaller_diameter(row):
    """The default (circleWidth = 2) is the width of the source-less choice before it was an option."""
    scene, I = _meet(row)
    assert I.geom.width == 2 * R and I.phys.kn[0] == scene.material.kn * (2 * R * T)


def test_counter_counts_circle_contacts_and_the_compressed_ones(row):
    """Approaching: one circle contact, in compression.  Separating from the start (it counts its
    displacements from the step after it was found, so it opens at once while the circles still
    overlap): one circle contact, not compressed.  The Laguerre contacts never count."""
    scene, I = _meet(row, approach=-1e-6)
    assert I.phys.fn[0] > 0
    assert scene.law.circleContacts() == (1, 1)
    scene, I = _meet(row, approach=+1e-6)
    assert I.phys.fn[0] == 0 and I.geom.overlap > 0
    assert scene.law.circleContacts() == (1, 0)
    vgcm.build(row, vgcm.material(), model="rigid")
    from yade.wrapper import Omega

    assert len([i for i in Omega().interactions if i.isReal]) == 2
    assert scene.law.circleContacts() == (0, 0)


def _pressed_and_slid(asm, width, friction, press=20, slide=300):
    """Rigid cells held in place, the top platen pressed down by 1e-7 m per step for `press` steps, then
    slid along x by 1e-7 m per step for `slide` steps (the sliding limit mu F^N / k_s is ~1e-6 m);
    returns (scene, top platen id, its contacts)."""
    from yade.wrapper import Omega

    O = Omega()
    mat = vgcm.material(**vgcm.TABLE1["rigid-brittle"])
    scene = vgcm.build(asm, mat, model="rigid")
    for c in range(len(asm.cells)):
        O.bodies[c].state.blockedDOFs = "xyzXYZ"
    top, bottom = boundary.add_platens(scene, width=width, friction=friction, law="frictional")
    assert O.bodies[top].shape.platen and not O.bodies[0].shape.platen
    O.bodies[top].state.vel = (0, -1e-7, 0)
    O.run(press, True)
    O.bodies[top].state.vel = (1e-7, 0, 0)
    O.run(slide, True)
    on = [i for i in O.interactions if i.isReal and top in (i.id1, i.id2)]
    return scene, top, on


@pytest.mark.parametrize("friction", [0.0, 0.3])
def test_platen_contacts_take_the_platen_width_and_friction(row, friction):
    """Each of the three cells touches the top platen: width = platenWidth x the cell's radius (not the
    platen's 100 m), k_n = K_n x width x t; while sliding |F^S| = platenFriction x F^N exactly (0: none);
    the counter leaves platen contacts out."""
    scene, top, on = _pressed_and_slid(row, width=1.0, friction=friction)
    mat = scene.material
    assert scene.loop.physDispatcher.functors[0].platenFriction == friction
    assert len(on) == 3
    for I in on:
        assert not I.geom.laguerre and I.geom.width == 1.0 * R
        assert I.phys.kn[0] == mat.kn * (R * T) and I.phys.mu == friction != mat.mu
        # pressed: F^N = k_n (overlap - overlap at the contact's first step), at most k_n x overlap
        assert 0 < I.phys.fn[0] < I.phys.kn[0] * I.geom.overlap
        assert abs(I.phys.fs[0]) == friction * I.phys.fn[0]
    assert scene.law.circleContacts() == (0, 0)


def test_platen_defaults_are_the_diameter_and_the_material_friction(row):
    scene, top, on = _pressed_and_slid(row, width=2.0, friction=None, slide=20)
    assert scene.loop.physDispatcher.functors[0].platenFriction == -1
    for I in on:
        assert I.geom.width == 2 * R and I.phys.mu == scene.material.mu


@pytest.mark.parametrize(
    "make, name",
    [
        (lambda W: W.Ig2_VgcmCell_VgcmCell_VgcmGeom(circleWidth=0), "circleWidth must be > 0"),
        (lambda W: W.Ig2_VgcmCell_VgcmCell_VgcmGeom(platenWidth=-1), "platenWidth must be > 0"),
        (lambda W: W.Ig2_VgcmCell_VgcmCell_VgcmGeom(circleWidth=float("nan")), "circleWidth must be > 0"),
        (lambda W: W.Ip2_VgcmMat_VgcmMat_VgcmPhys(platenFriction=-0.1), "platenFriction must be -1"),
        (lambda W: setattr(W.Ig2_VgcmCell_VgcmCell_VgcmGeom(), "circleWidth", -2.0), "circleWidth must be > 0"),
    ],
)
def test_functors_refuse_bad_attributes(make, name):
    from yade import wrapper

    with pytest.raises(ValueError, match=name):
        make(wrapper)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(circle_width=0), "circle_width"),
        (dict(circle_width="a"), "circle_width"),
        (dict(circle_width=True), "circle_width"),
        (dict(new_contacts="yes"), "new_contacts"),
    ],
)
def test_build_refuses_bad_contact_options_before_resetting_the_scene(row, kwargs, name):
    from yade.wrapper import Omega

    O = Omega()
    vgcm.build(row, vgcm.material(), model="rigid")
    O.run(3, True)
    with pytest.raises(ValueError, match=name):
        vgcm.build(row, vgcm.material(), model="rigid", **kwargs)
    assert O.iter == 3 and len(O.bodies) == 3  # the scene before is untouched


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(width=0.0), "width must be"),
        (dict(width=-1), "width must be"),
        (dict(friction=-0.1), "friction must be"),
        (dict(friction="a"), "friction must be"),
    ],
)
def test_add_platens_refuses_bad_options(row, kwargs, name):
    from yade.wrapper import Omega

    scene = vgcm.build(row, vgcm.material(), model="rigid")
    with pytest.raises(ValueError, match=name):
        boundary.add_platens(scene, **kwargs)
    assert len(Omega().bodies) == 3 and scene.platens is None


def test_add_platens_needs_new_contacts(row):
    scene = vgcm.build(row, vgcm.material(), model="rigid", new_contacts=False)
    with pytest.raises(ValueError, match="new_contacts=False"):
        boundary.add_platens(scene)


@pytest.mark.parametrize(
    "test, argv, name",
    [
        ("biaxial", ["circle_width=0"], "circle_width"),
        ("uniaxial", ["circle_width=a"], "circle_width"),
        ("biaxial", ["new_contacts=1"], "new_contacts"),
        ("brazilian", ["platen_width=-1"], "platen_width"),
        ("brazilian", ["platen_width=0"], "platen_width"),
        ("brazilian", ["platen_friction=-0.1"], "platen_friction"),
        ("brazilian", ["platen_friction='mu'"], "platen_friction"),
        ("brazilian", ["new_contacts=False"], "new_contacts=False"),
    ],
)
@pytest.mark.filterwarnings("ignore:Overwriting yade.params.table")
def test_lab_refuses_bad_contact_parameters_before_any_work(tmp_path, no_specimen, test, argv, name):
    p = config.parameters(test, argv + [f"OUT={tmp_path}/x"])
    with pytest.raises(ValueError, match=name):
        lab.run(test, p)


def test_parameters_and_their_defaults():
    for test in lab.TESTS:
        d = config.defaults(test)
        assert d["circle_width"] == 2.0 and d["new_contacts"] is True
    b = config.defaults("brazilian")
    assert b["platen_width"] == 2.0 and b["platen_friction"] is None
    assert "platen_width" not in config.defaults("biaxial")


SMALL = dict(
    width=0.02,
    height=0.04,
    diameter=0.02,
    progress=0,
    plots=False,
    vtk=False,
    rate=3.90625e-8,
    ramp_steps=200,
    sample_every=5,
    seed=4,
)


def _lab(tmp_path, test, **kw):
    p = dict(config.defaults(test), **SMALL, OUT=str(tmp_path / test), **kw)
    data = lab.run(test, p)
    with open(tmp_path / test / f"{test}.csv") as f:
        rows = list(csv.DictReader(f))
    return data, rows, json.loads((tmp_path / test / f"{test}.json").read_text())


def test_brazilian_records_the_platen_options_and_the_circle_contacts_at_the_peak(tmp_path):
    """A short Brazilian run (stopped by max_steps before its peak: the peak is the largest load) with
    frictionless platens of width 1: the JSON records the options and the counter's value in the CSV row
    of the peak; the platen contacts are the options' (k_n = K_n x R x t, mu = 0)."""
    from yade.wrapper import Omega

    data, rows, js = _lab(
        tmp_path, "brazilian", platen_width=1.0, platen_friction=0.0, platen_law="frictional", max_steps=3000
    )
    assert js["params"]["platen_width"] == 1.0 and js["params"]["platen_friction"] == 0.0
    assert js["params"]["circle_width"] == 2.0 and js["params"]["new_contacts"] is True
    peak = max(range(len(rows)), key=lambda i: float(rows[i]["sigma_t"]))
    assert js["circle_contacts_at_peak"] == int(rows[peak]["circle_contacts"])
    assert js["circle_contacts_compressed_at_peak"] == int(rows[peak]["circle_contacts_compressed"])
    assert all(int(r["circle_contacts_compressed"]) <= int(r["circle_contacts"]) for r in rows)
    O = Omega()
    top, bottom = len(O.bodies) - 2, len(O.bodies) - 1
    on = [i for i in O.interactions if i.isReal and {top, bottom} & {i.id1, i.id2}]
    assert len(on) >= 2
    for I in on:
        cell = O.bodies[I.id1 if I.id2 in (top, bottom) else I.id2]
        assert I.geom.width == cell.shape.radius and I.phys.mu == 0.0 and all(f == 0 for f in I.phys.fs)
    # the counter against a count from Python: platen contacts out, only the non-Laguerre ones
    inner = [i for i in O.interactions if i.isReal and not i.geom.laguerre and not {top, bottom} & {i.id1, i.id2}]
    law = vgcm.scene.Scene._engine(vgcm.scene.LABELS["loop"]).lawDispatcher.functors[0]
    assert law.circleContacts() == (len(inner), sum(sum(i.phys.fn) > 0 for i in inner))


def test_compression_without_new_contacts_counts_none(tmp_path):
    """new_contacts=False runs no collider: the column is 0 in every row and at the peak."""
    data, rows, js = _lab(tmp_path, "uniaxial", new_contacts=False, circle_width=1.0, max_steps=2000)
    assert js["params"]["new_contacts"] is False and js["params"]["circle_width"] == 1.0
    assert rows and all(r["circle_contacts"] == "0" for r in rows)
    assert js["circle_contacts_at_peak"] == 0 and js["circle_contacts_compressed_at_peak"] == 0
    assert vgcm.scene.Scene._engine(vgcm.scene.LABELS["collider"]) is None
