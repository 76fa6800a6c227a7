# SPDX-License-Identifier: GPL-2.0-or-later
"""The law of the Brazilian platen contacts (formulation §8): Ip2_VgcmMat_VgcmMat_VgcmPhys.platenLaw,
vgcm.boundary.add_platens(law=...), the script parameter platen_law.  'material' (the default): one point with the
material's own law, bonded when it forms; 'frictional': cohesionless.

Three rigid cells held in place under the top platen, the platen moved by a prescribed displacement each step: the
middle cell sits right under the platen's centre, so its contact normal is (0, 1) and the relative displacement of
its point each step is the platen's, exactly."""

import csv
import json

import pytest
from test_circle_contacts import R, T, _row  # the row of three cells: the middle one under the platens' centre

import vgcm
from vgcm import boundary, config, lab, summary

PRESS = 1e-7  # platen displacement per step while pressing [m] (O.dt = 1 with mass scaling)
PULL = 1e-8  # across the strength: the largest tension is within k_n x PULL of it


@pytest.fixture(scope="module")
def row():
    return _row()


def _platens(asm, table1, law):
    """The row with its cells held, the platens added with `law`; returns (scene, top platen id)."""
    from yade.wrapper import Omega

    O = Omega()
    scene = vgcm.build(asm, vgcm.material(**vgcm.TABLE1[table1]), model="rigid")
    for c in range(len(asm.cells)):
        O.bodies[c].state.blockedDOFs = "xyzXYZ"
    top, _ = boundary.add_platens(scene, law=law)
    return scene, top


def _drive(top, moves, until=None):
    """Move the top platen by each (dx, dy) of `moves`, one a step (the law of that step sees it); returns, per
    step, {cell: (fn, fs, broken, gap) of its contact with the top platen, or None}.  until(now): stop after it."""
    from yade.wrapper import Omega

    O = Omega()
    out = []
    for dx, dy in moves:
        O.bodies[top].state.vel = (dx, dy, 0)
        O.run(1, True)
        now = {}
        for c in (0, 1, 2):
            I = O.interactions[c, top] if O.interactions.has(c, top) else None
            now[c] = (
                (I.phys.fn[0], I.phys.fs[0], I.phys.broken[0], I.phys.gap[0]) if I is not None and I.isReal else None
            )
        out.append((dx, dy, now))
        if until is not None and until(now):
            break
    return out


def _press_and_pull():
    """The moves that press the top platen by 19 x PRESS, pull it back by 27 x PRESS (into tension, below both sets'
    strengths), on by PULL for 60 steps (across the tensile strength) and then by PRESS a step (the softening)."""
    return [(0, -PRESS)] * 20 + [(0, PRESS)] * 27 + [(0, PULL)] * 60 + [(0, PRESS)] * 300


def _middle_path(steps):
    """The middle cell's (dxn, dxs) at each step of its contact (the first: 0, the step that found it) and its fn."""
    k0 = next(k for k, (_, _, now) in enumerate(steps) if now[1] is not None)
    dxn = [0.0] + [dy for _, dy, _ in steps[k0 + 1 :]]  # n = (0, 1): B (the platen) minus A, opening > 0
    dxs = [0.0] + [-dx for dx, _, _ in steps[k0 + 1 :]]  # t = (-n_y, n_x) = (-1, 0)
    return dxn, dxs, [now[1][0] for _, _, now in steps[k0:]]


@pytest.mark.parametrize("table1", ["rigid-brittle", "rigid-bilinear"])
def test_material_platen_contact_breaks_in_tension_at_its_strength(row, table1):
    """Pressed, then pulled: the middle contact's normal force is, step by step, the one-point law of the material
    with the platen contact's area (VgcmPointLaw.path: the law's own check, softening included), bonded at
    creation; its largest tension is sigma_n,t x A (A = platenWidth x R x t) to within one step of k_n x PULL;
    it ends as a tensile crack logged on the platen contact."""
    from yade.wrapper import Omega, VgcmPointLaw

    O = Omega()
    scene, top = _platens(row, table1, "material")
    mat = scene.material
    steps = _drive(top, _press_and_pull(), until=lambda now: now[1] is not None and now[1][2])
    I = O.interactions[1, top]
    area = 2 * R * T
    assert not I.geom.laguerre and I.phys.cohesive and I.geom.areas == [area] and I.phys.kn == [mat.kn * area]
    assert I.phys.broken == [1]
    dxn, dxs, fn = _middle_path(steps)
    want = VgcmPointLaw.path(mat, area, dxn, dxs)
    assert fn == want["fn"]
    strength = mat.sigmaT * area
    assert strength - mat.kn * area * PULL < -min(fn) <= strength
    assert max(fn) > 0.5 * strength  # it was pressed first
    cracks = [c for c in scene.law.cracks if (c["id1"], c["id2"]) == (1, top)]
    assert len(cracks) == 1 and cracks[0]["type"] == "tensile"


def test_material_platen_contact_keeps_friction_after_breaking(row):
    """Broken in tension and pulled on: the contact stays (bonded contacts are never erased), without force, its
    crack opening growing; pushed back it carries compression once the opening has closed, and slid it carries
    mu_c F^N exactly: friction after the bond.  It does not bond again (no second crack, still broken)."""
    from yade.wrapper import Omega

    O = Omega()
    scene, top = _platens(row, "rigid-brittle", "material")
    _drive(top, _press_and_pull(), until=lambda now: now[1] is not None and now[1][2])
    opened = _drive(top, [(0, 1e-7)] * 30)
    assert all(now[1] is not None and now[1][0] == 0 and now[1][2] == 1 for _, _, now in opened)
    gaps = [now[1][3] for _, _, now in opened]
    assert gaps[-1] > gaps[0] > 0 and O.interactions[1, top].geom.overlap < 0  # the circles apart, the contact kept
    closed = _drive(top, [(0, -1e-7)] * 60)
    fn = [now[1][0] for _, _, now in closed]
    assert fn[0] == 0 and fn[-1] > 0
    slid = _drive(top, [(1e-7, 0)] * 100)  # the sliding limit mu_c F^N / k_s is ~2.5e-6 m
    mu = scene.material.mu
    assert all(abs(now[1][1]) == mu * now[1][0] > 0 for _, _, now in slid[50:])
    assert O.interactions[1, top].phys.broken == [1]
    assert len([c for c in scene.law.cracks if (c["id1"], c["id2"]) == (1, top)]) == 1


def test_frictional_platen_contact_carries_no_tension_and_ends(row):
    """The cohesionless law: the same path never pulls (F^N >= 0), no crack is logged, and the contact ends once the
    circles part."""
    scene, top = _platens(row, "rigid-brittle", "frictional")
    steps = _drive(top, [(0, -PRESS)] * 20 + [(0, 1e-7)] * 40)
    fn = [now[1][0] for _, _, now in steps if now[1] is not None]
    assert min(fn) == 0 and max(fn) > 0
    assert steps[-1][2][1] is None  # no real contact left
    assert scene.law.cracks == []


def test_without_platen_tension_the_two_laws_agree(row):
    """Pressed only (no tension, no slip at any platen contact): both laws give the same forces, to round-off (the
    frictional contact tracks its overlap as a broken point does, F^N = k_n max(0, U))."""
    from yade.wrapper import Omega

    O = Omega()
    got = {}
    for law in ("frictional", "material"):
        scene, top = _platens(row, "rigid-brittle", law)
        steps = _drive(top, [(0, -PRESS)] * 30 + [(1e-9, -PRESS)] * 10)
        got[law] = ([now for _, _, now in steps], O.forces.f(top), scene.law.cracks)
    (a, fa, ca), (b, fb, cb) = got["frictional"], got["material"]
    assert ca == cb == []
    assert fa[1] > 0 and fb[1] == pytest.approx(fa[1], rel=1e-12) and fb[0] == pytest.approx(fa[0], rel=1e-9)
    for sa, sb in zip(a, b):
        for c in (0, 1, 2):
            assert (sa[c] is None) == (sb[c] is None)
            if sa[c] is not None:
                assert sb[c][0] == pytest.approx(sa[c][0], rel=1e-12, abs=1e-9)
                assert sb[c][1] == pytest.approx(sa[c][1], rel=1e-9, abs=1e-12)


def test_crack_start_from_the_crack_sites():
    """summary.crack_start: platen contacts counted apart (at the end and up to the peak's step), the disc's first
    ten cracks and the median of their |y|/R."""
    sites = [(5, 0.0, 0.98, "shear", True)]
    sites += [(10 + k, 0.1, (-1) ** k * 0.05 * k, "tensile", False) for k in range(12)]
    sites += [(40, 0.0, -0.99, "tensile", True)]
    s = summary.crack_start(sites, peak_step=30)
    assert s["platen_cracks"] == 2 and s["platen_cracks_at_peak"] == 1
    assert [f[0] for f in s["first_cracks"]] == list(range(10, 20))
    # |y|/R of the first ten: 0, 0.05, ..., 0.45; by the peak (step 30) all twelve: 0 ... 0.55
    assert s["crack_start"] == {"depth": pytest.approx(0.225), "where": "centre", "depth_at_peak": pytest.approx(0.275)}
    deep = summary.crack_start([(k, 0.0, 0.6 + 0.01 * k, "shear", False) for k in range(3)], peak_step=None)
    assert deep["crack_start"] == {"depth": pytest.approx(0.61), "where": "platen", "depth_at_peak": None}
    assert deep["platen_cracks_at_peak"] is None
    assert summary.crack_start([], 3)["crack_start"] is None


@pytest.mark.parametrize(
    "make, name",
    [
        (lambda W: W.Ip2_VgcmMat_VgcmMat_VgcmPhys(platenLaw="cohesive"), "platenLaw must be 'frictional'"),
        (lambda W: setattr(W.Ip2_VgcmMat_VgcmMat_VgcmPhys(), "platenLaw", ""), "platenLaw must be 'frictional'"),
        (
            lambda W: W.Ip2_VgcmMat_VgcmMat_VgcmPhys(platenFriction=0.3, platenLaw="material"),
            "platenFriction must be -1 with platenLaw='material'",
        ),
    ],
)
def test_ip2_refuses_bad_platen_laws(make, name):
    from yade import wrapper

    with pytest.raises(ValueError, match=name):
        make(wrapper)
    assert wrapper.Ip2_VgcmMat_VgcmMat_VgcmPhys().platenLaw == "material"


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(law="bonded"), "platen_law must be one of 'frictional', 'material'"),
        (dict(law=1), "platen_law must be one of 'frictional', 'material'"),
        (dict(law="material", friction=0.3), "platen_friction must be None with platen_law='material'"),
    ],
)
def test_add_platens_refuses_bad_laws(row, kwargs, name):
    from yade.wrapper import Omega

    scene = vgcm.build(row, vgcm.material(), model="rigid")
    with pytest.raises(ValueError, match=name):
        boundary.add_platens(scene, **kwargs)
    assert len(Omega().bodies) == 3 and scene.platens is None


@pytest.mark.parametrize(
    "argv, name",
    [
        (["platen_law='bonded'"], "platen_law must be one of 'frictional', 'material'"),
        (["platen_law=1"], "platen_law must be one of 'frictional', 'material'"),
        (["platen_law='material'", "platen_friction=0.3"], "platen_friction must be None with platen_law='material'"),
        (["platen_friction=0.3"], "platen_law='frictional' takes a platen friction"),
    ],
)
@pytest.mark.filterwarnings("ignore:Overwriting yade.params.table")
def test_lab_refuses_bad_platen_laws_before_any_work(tmp_path, no_specimen, argv, name):
    p = config.parameters("brazilian", argv + [f"OUT={tmp_path}/x"])
    with pytest.raises(ValueError, match=name):
        lab.run("brazilian", p)


def test_the_default_is_the_material_s_law():
    """The source's reading (formulation §8), one default for the plugin and the scripts."""
    assert config.defaults("brazilian")["platen_law"] == "material"
    assert "platen_law" not in config.defaults("uniaxial")


SMALL = dict(diameter=0.02, progress=0, plots=False, vtk=False, rate=3.90625e-8, ramp_steps=200, sample_every=5, seed=4)


def test_brazilian_with_material_platens_records_them(tmp_path):
    """A short Brazilian run with platen_law='material' (stopped by max_steps): the JSON records the law and where
    the cracks are; every platen contact is bonded, of the platen width's area, its points intact or logged."""
    from yade.wrapper import Omega

    p = dict(config.defaults("brazilian"), **SMALL, OUT=str(tmp_path / "b"), platen_law="material", max_steps=4000)
    lab.run("brazilian", p)
    js = json.loads((tmp_path / "b" / "brazilian.json").read_text())
    with open(tmp_path / "b" / "brazilian.csv") as f:
        assert list(csv.DictReader(f))
    assert js["params"]["platen_law"] == "material" and js["params"]["platen_friction"] is None
    assert {"platen_cracks", "platen_cracks_at_peak", "first_cracks", "crack_start"} <= set(js)
    O = Omega()
    top, bottom = len(O.bodies) - 2, len(O.bodies) - 1
    on = [i for i in O.interactions if i.isReal and {top, bottom} & {i.id1, i.id2}]
    assert len(on) >= 2
    law = vgcm.scene.Scene._engine(vgcm.scene.LABELS["loop"]).lawDispatcher.functors[0]
    logged = {(c["id1"], c["id2"]) for c in law.cracks if {top, bottom} & {c["id1"], c["id2"]}}
    for I in on:
        cell = O.bodies[I.id1 if I.id2 in (top, bottom) else I.id2]
        assert I.phys.cohesive and I.geom.areas == [2 * cell.shape.radius * cell.material.thickness]
        assert I.phys.mu == cell.material.mu
        assert bool(I.phys.broken[0]) == ((I.id1, I.id2) in logged)
    assert js["platen_cracks"] == sum(1 for c in law.cracks if {top, bottom} & {c["id1"], c["id2"]})
