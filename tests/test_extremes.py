# SPDX-License-Identifier: GPL-2.0-or-later
"""Extreme inputs: material parameters over 6 decades, Dmax/Dmin = 10, slivers, 200 MPa, fast and
slow loading, unstable time steps, NaN, stiffness jumps and 10^6 resting steps; each case either
passes a stated physical check or is refused / stopped with an error naming the cause."""

import math

import numpy as np
import pytest

import vgcm
from vgcm import loading, macro, protocols, stops
from vgcm.boundary import BOTTOM, LEFT, RIGHT, TOP, Faces

UNBREAKABLE = dict(sigma_t=1e12, tau=1e12)
KN, EFE = vgcm.TABLE1["flexible-brittle"]["kn"], 51.6e9
MM = 1e-3


def omega():
    from yade.wrapper import Omega

    return Omega()


@pytest.fixture(scope="module")
def block():
    """10 x 20 mm, 25 cells."""
    return vgcm.generate(width=0.01, height=0.02, seed=3)


def reuss(asm, mat):
    """Lower bound of the uniaxial modulus (minimum complementary energy): a uniform stress
    sigma_yy is statically admissible (the 3 Lobatto points carry A_c/2 to each edge node), so
    1/E <= 1/E_fe + sum_edges L (n_y^4 + n_x^2 n_y^2 / eta) / (A K_n).  The upper bound is E_fe
    (an affine field loads no contact).  eta = 0: no lower bound (0)."""
    if mat.eta == 0:
        return 0.0
    e = asm.edges
    nx, ny = e["normal"][:, 0], e["normal"][:, 1]
    s = (e["length"] * (ny**4 + (nx * ny) ** 2 / mat.eta)).sum() / asm.area()
    return 1 / (1 / mat.feYoung + s / mat.kn)


def faces_state(asm, faces, r, t):
    """(axial stress from the mean reaction, axial strain, lateral strain) of a held specimen."""
    w = faces.mean(RIGHT, "x") - faces.mean(LEFT, "x")
    height = faces.mean(TOP, "y") - faces.mean(BOTTOM, "y")
    s = 0.5 * (faces.reaction(TOP)[1] - faces.reaction(BOTTOM)[1]) / (w * t)
    return s, (r.extra["height0"] - height) / r.extra["height0"], (r.extra["width0"] - w) / r.extra["width0"]


def static_uniaxial(asm, mat, strain=3e-4, settle=10000, tail=0, **build):
    """The uniaxial protocol (default rate) up to `strain`, then both faces held for `settle` steps:
    the secant modulus at rest, nu, the mean mesh stress and the residual kinetic energy (with
    tail > 0 also kinetic_max: the largest kinetic energy over the last `tail` steps, sampled every
    10 steps — a slow mode's energy at one step depends on its phase)."""
    scene = vgcm.build(asm, mat, **build)
    r = protocols.compression(
        scene, load=loading.Loading(progress=0, max_strain=strain, ramp_steps=200, peak_drop=0.5, sample_every=10)
    )
    f = Faces(asm, mat.thickness)
    f.prescribe(TOP, "y", 0.0)
    f.prescribe(BOTTOM, "y", 0.0)
    omega().run(settle - tail, True)
    kmax = 0.0
    for _ in range(tail // 10):
        omega().run(10, True)
        kmax = max(kmax, scene.integrator.kinetic)
    s, ea, el = faces_state(asm, f, r, mat.thickness)
    return dict(
        E=s / ea,
        nu=-el / ea,
        sigma=s,
        mean=macro.mean_triangle_stress(asm),
        kinetic=scene.integrator.kinetic,
        kinetic_max=kmax,
        work=0.5 * s * ea * asm.area() * mat.thickness,
        critical=scene.integrator.criticalDt,
        reuss=reuss(asm, mat),
        efe=mat.feYoung,
    )


# --- material parameters: eta, nu_fe, K_n, E_fe ------------------------------------------------
VARIANTS = {
    "table1": {},
    "eta=0": dict(eta=0.0),
    "eta=1e-3": dict(eta=1e-3),
    "eta=1": dict(eta=1.0),
    "nu_fe=0": dict(fe_poisson=0.0),
    "nu_fe=0.49": dict(fe_poisson=0.49),
    "kn/1e3": dict(kn=KN * 1e-3),
    "kn*1e3": dict(kn=KN * 1e3),
    "E_fe/1e3": dict(fe_young=EFE * 1e-3),
    "E_fe*1e3": dict(fe_young=EFE * 1e3),
}
_STATIC = {}


def variant(block, name):
    if name not in _STATIC:
        _STATIC[name] = static_uniaxial(block, vgcm.material(**UNBREAKABLE, **VARIANTS[name]))
    return _STATIC[name]


@pytest.mark.parametrize("name", sorted(VARIANTS))
def test_elastic_modulus_within_bounds(block, name):
    """Unbreakable contacts, 3e-4 strain, settled: Reuss bound <= E <= E_fe (measured E/E_fe from
    1.2e-3 (kn/1e3, E_fe*1e3) to 0.999 (kn*1e3, E_fe/1e3); E/Reuss 1.0001 to 1.27), at rest
    (kinetic < 1e-4 x the elastic work; measured <= 1.5e-6), and the mean mesh stress is the
    boundary stress (patch: -syy = sigma_a within 1 %, measured 0.03 %; sxx = 0)."""
    v = variant(block, name)
    assert np.isfinite(v["E"]) and v["E"] > 0
    assert 0.995 * v["reuss"] <= v["E"] <= 1.005 * v["efe"]
    assert v["kinetic"] < 1e-4 * v["work"]
    assert v["critical"] == pytest.approx(1 / 0.9, rel=1e-12)  # every node mass-scaled (s = 0.9)
    assert -v["mean"][1] == pytest.approx(v["sigma"], rel=0.01)
    assert abs(v["mean"][0]) < 0.01 * v["sigma"]


def test_elastic_modulus_trends(block):
    E = {n: variant(block, n)["E"] for n in VARIANTS}
    nu = {n: variant(block, n)["nu"] for n in VARIANTS}
    # stiffer shear springs, stiffer specimen (measured 22.9, 22.9, 27.7, 30.8 GPa)
    assert E["eta=0"] < E["eta=1e-3"] < E["table1"] < E["eta=1"]
    # E does not depend on nu_fe (formulation §10; measured within 0.1 %), nu follows it
    for n in ("nu_fe=0", "nu_fe=0.49"):
        assert E[n] == pytest.approx(E["table1"], rel=0.01)
    assert nu["nu_fe=0"] < nu["table1"] < nu["nu_fe=0.49"]
    assert E["kn/1e3"] < E["table1"] < E["kn*1e3"] and E["E_fe/1e3"] < E["table1"] < E["E_fe*1e3"]
    # with mass scaling and dt = 1 only E_fe / K_n matters: a scaled copy gives a scaled E
    # (to the settling error: measured 5.6e-7 and 3.3e-5)
    assert E["kn*1e3"] / E["E_fe/1e3"] == pytest.approx(1e3, rel=2e-4)
    assert E["E_fe*1e3"] / E["kn/1e3"] == pytest.approx(1e3, rel=2e-4)
    assert E["kn*1e3"] == pytest.approx(EFE, rel=0.005)  # rigid contacts: the mesh


@pytest.mark.parametrize(
    "kwargs, pattern",
    [
        (dict(eta=-1e-3), r"eta.*>= 0"),
        (dict(eta=float("inf")), r"eta.*>= 0"),
        (dict(fe_poisson=0.5), r"fe_poisson.*\[0, 0\.5\)"),
        (dict(fe_poisson=-0.01), r"fe_poisson.*\[0, 0\.5\)"),
        (dict(kn=0.0), r"kn.*> 0"),
        (dict(kn=-KN), r"kn.*> 0"),
        (dict(kn="stiff"), r"kn.*> 0"),
        (dict(kn=True), r"kn.*> 0"),
        (dict(fe_young=0.0), r"fe_young.*> 0"),
        (dict(fe_young=-EFE), r"fe_young.*> 0"),
        (dict(fe_young=float("nan")), r"fe_young.*> 0"),
        (dict(fe_young="51.6e9"), r"fe_young.*> 0"),  # a text (None is the default)
    ],
)
def test_out_of_range_material_is_refused(kwargs, pattern):
    with pytest.raises(ValueError, match=pattern):
        vgcm.material(**kwargs)


@pytest.mark.parametrize(
    "args, kwargs, pattern",
    [
        (([[0.005, 0.005], [0.015, 0.005]], [0.0055, -0.001]), {}, r"radii.*> 0"),
        (([[0.005, 0.005], [0.015, 0.005]], [0.0055, 0.0]), {}, r"radii.*> 0"),
        (([[0.005, float("nan")], [0.015, 0.005]], [0.0055, 0.0055]), {}, r"centers.*finite"),
        (([[0.005, 0.005], [0.015, 0.005]], [0.0055]), {}, r"radii.*shape"),
        ((np.zeros((0, 2)), []), {}, r"centers.*N >= 1"),
        (([[0.005, 0.005], [0.015, 0.005]], [0.0055, 0.0055]), dict(thickness=0.0), r"thickness.*> 0"),
        (([[0.005, 0.005], [0.015, 0.005]], [0.0055, 0.0055]), dict(inner_margin=0.7), r"inner_margin.*\(0, 0\.5\)"),
        (([[0.005, 0.005], [0.015, 0.005]], [0.0055, 0.0055]), dict(snap=-1.0), r"snap.*>= 0"),
    ],
)
def test_bad_circles_are_refused(args, kwargs, pattern):
    with pytest.raises(ValueError, match=pattern):
        vgcm.from_circles(*args, [(0, 0), (0.02, 0), (0.02, 0.01), (0, 0.01)], **kwargs)


# --- geometry: Dmax/Dmin = 10, slivers, degenerate junctions ----------------------------------
def check_cells(asm):
    """Every cell valid: >= 3 vertices, CCW fan triangles of positive area (so the inner node is
    strictly inside) summing to the cell area, cell areas summing to the outline area.  Returns the
    triangle areas and qualities 2A/L_max^2."""
    p = asm.nodes[asm.triangles]
    area = 0.5 * (
        (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0])
    )
    assert np.all(asm.cells["n_vertices"] >= 3) and np.all(area > 0)
    np.testing.assert_allclose(np.add.reduceat(area, asm.cells["first_triangle"]), asm.cells["area"], rtol=1e-9)
    assert asm.area() == pytest.approx(asm.outline_area(), rel=1e-12)
    return area, area * 2 / np.max([np.sum((p[:, i] - p[:, (i + 1) % 3]) ** 2, axis=1) for i in range(3)], axis=0)


def test_dmax_dmin_10(block):
    """D 0.5-5 mm on 20 x 20 mm: every cell valid (shortest edge 0.15 Dmin, worst triangle 2A/L^2 =
    0.035), the elastic run settles in the bounds (measured E = 1.126 x Reuss = 0.53 E_fe)."""
    asm = vgcm.generate(width=0.02, height=0.02, dmin=0.0005, dmax=0.005, seed=3)
    r = asm.circles[:, 2]
    assert r.max() / r.min() > 9 and len(asm.cells) == len(r) - len(asm.info["hidden"])  # measured 9.6; 61 cells
    check_cells(asm)
    assert asm.info["min_edge"] > 1e-9 * 0.0005  # generate merges only below snap * dmin
    v = static_uniaxial(asm, vgcm.material(**UNBREAKABLE))
    assert 0.995 * v["reuss"] <= v["E"] <= v["efe"]
    assert -v["mean"][1] == pytest.approx(v["sigma"], rel=0.01) and v["kinetic"] < 1e-4 * v["work"]


def grid(radii=2.6 * MM, strip=None, grow=None, snap=0.0):
    """4 x 2 square cells of 5 mm (20 x 10 mm).  grow: radius factor of cell 1, which splits the
    4-junctions at (5, 5) and (10, 5) into two edges of ~1e-3 x grow-1 x R; strip: width [m] of
    a thin cell between cells 2 and 3 (a small circle at (15, 2.5) mm)."""
    c = [[(2.5 + 5 * i) * MM, (2.5 + 5 * j) * MM] for j in range(2) for i in range(4)]
    r = [radii] * 8
    if grow:
        r[1] *= grow
    if strip:
        c.append([15 * MM, 2.5 * MM])
        r.append(math.sqrt((strip / MM + 0.204) * 2.5) * MM)  # power lines at 15 mm -/+ strip/2 (R = 2.6 mm)
    return vgcm.from_circles(c, r, [(0, 0), (0.02, 0), (0.02, 0.01), (0, 0.01)], snap=snap)


def test_slivers_stay_stable_with_mass_scaling():
    """Two contact edges of 1.9 um (3.7e-4 Dmin), a 1 um thin cell (boundary edges of 1 um, flat
    triangles 2A/L^2 = 1e-4): the masses adapt (criticalDt = dt/0.9 for every node), the run
    settles and the patch stress is right (-syy = sigma_a within 1 %)."""
    asm = grid(grow=1 + 1e-3, strip=1e-6)
    dmin = 2 * asm.circles[:, 2].min()
    _, quality = check_cells(asm)
    assert np.sort(asm.edges["length"])[1] < 1e-3 * dmin and asm.boundary["length"].min() < 1e-3 * dmin
    assert quality.min() < 2e-4
    v = static_uniaxial(asm, vgcm.material(**UNBREAKABLE))
    assert v["critical"] == pytest.approx(1 / 0.9, rel=1e-12)
    assert 0.995 * v["reuss"] <= v["E"] <= v["efe"] and v["kinetic"] < 1e-4 * v["work"]
    assert -v["mean"][1] == pytest.approx(v["sigma"], rel=0.01) and abs(v["mean"][0]) < 0.01 * v["sigma"]


def test_round_off_edges_of_cocircular_seeds_are_refused():
    """A square grid (4 co-circular seeds per junction) with snap = 0 leaves edges of round-off length
    (8.7e-19 m, triangles of 1e-21 m^2: measured, the mass-scaled run ends in a non-finite force
    after 3862 steps and real masses get a critical step of 6e-15 s): refused naming snap; with
    snap = 1e-12 m they are merged (12 -> 10 contacts, every edge 5 mm) and the run is in the bounds."""
    with pytest.raises(ValueError, match=r"snap must be >= 2e-14 m .*cells 1 and 4 is 8\.67e-19 m long"):
        grid()
    asm = grid(snap=1e-12)
    assert len(asm.edges) == 10 and asm.edges["length"].min() == pytest.approx(5 * MM, rel=1e-9)
    v = static_uniaxial(asm, vgcm.material(**UNBREAKABLE))
    assert 0.995 * v["reuss"] <= v["E"] <= v["efe"] and v["kinetic"] < 1e-4 * v["work"]


def test_nano_edge_is_refused_with_mass_scaling():
    """An edge of 9.6e-11 m (1.8e-8 x 2R, above generate's snap of 1e-9 dmin): with mass scaling its needle
    triangle makes its two nodes 4.8e6 x heavier than the median node and the held specimen does not settle
    (measured: the largest kinetic energy of the last 4000 of 30 000 steps 4.6e-2 of the work; 1.6e-2 at
    3.7e-8 x 2R, 1.0e-4 at 3.7e-7, 7e-11 at 3.7e-6): refused by vgcm.build, before any step, naming the body,
    the edge and minEdgeRatio (1e-6); with real masses no check is made: the critical step falls instead (as the
    square root of the edge), and O.dt with it."""
    asm = grid(grow=1 + 5e-8)
    assert asm.edges["length"].min() < 1e-10
    mat = vgcm.material(**UNBREAKABLE)
    with pytest.raises(
        ValueError,
        match=r"body \d+ \(flexible\) has an edge \d+ of 9\.\d+e-11 m, 1\.8\d*e-08 x its circle "
        r"diameter, below minEdgeRatio = 1e-06: .*snap > 9\.\d+e-11 m",
    ):
        vgcm.build(asm, mat)
    cdt = vgcm.build(asm, mat, mass_scaling=False).integrator.criticalDt
    ref_asm = grid(grow=1 + 1e-3)  # the same grid with an edge of 1.9 um
    ref = vgcm.build(ref_asm, mat, mass_scaling=False).integrator.criticalDt
    # the needle's stiffness grows as 1/edge at a fixed mass: the critical step as sqrt(edge) (measured 8.0e-11 s)
    assert cdt / ref == pytest.approx(math.sqrt(asm.edges["length"].min() / ref_asm.edges["length"].min()), rel=0.05)
    from yade.wrapper import VgcmIntegrator

    with pytest.raises(ValueError, match=r"minEdgeRatio must lie in \[0, 1\)"):
        VgcmIntegrator(minEdgeRatio=1.0).refreshMasses()


def test_short_edge_above_min_edge_ratio_settles():
    """An edge of 1.9e-8 m (3.7e-6 x 2R, 3.7 x minEdgeRatio): the masses of its nodes rise 2.4e4 x and the held
    specimen settles (largest kinetic energy of the last 4000 of 30 000 steps < 1e-6 of the work; measured 7e-11)."""
    asm = grid(grow=1 + 1e-5)
    dmin = 2 * asm.circles[:, 2].min()
    assert 1e-6 * dmin < asm.edges["length"].min() < 1e-5 * dmin
    v = static_uniaxial(asm, vgcm.material(**UNBREAKABLE), settle=30000, tail=4000)
    assert v["kinetic_max"] < 1e-6 * v["work"] and 0.995 * v["reuss"] <= v["E"] <= v["efe"]


def test_snap_wider_than_a_thin_cell():
    """A 1 um thin cell with snap = 10 um: its vertices merge, the cell is dropped (hidden) and the two cells
    on either side of it become neighbours across the merged edge (5 mm long); the assembly is valid and the
    static run is in the bounds."""
    asm = grid(strip=1e-6, snap=1e-5)
    check_cells(asm)
    assert 8 in asm.info["hidden"] and len(asm.cells) == 8
    joined = [i for i in range(len(asm.edges)) if {asm.edges["a"][i], asm.edges["b"][i]} == {2, 3}]
    assert len(joined) == 1 and asm.edges["length"][joined[0]] == pytest.approx(5 * MM, rel=1e-3)
    v = static_uniaxial(asm, vgcm.material(**UNBREAKABLE))
    assert 0.995 * v["reuss"] <= v["E"] <= v["efe"] and v["kinetic"] < 1e-4 * v["work"]


def test_snap_that_cannot_join_is_refused():
    """Edges labelled with a collapsed cell that do not face each other (other end points), or a pair of cells
    that would share two edges: refused naming snap (vgcm.mesh joins only edge pairs with the same end points)."""
    from vgcm.mesh import _join_across_collapsed

    sq = lambda x0, y0: np.array([[x0, y0], [x0 + 1, y0], [x0 + 1, y0 + 1], [x0, y0 + 1]], float)
    verts, labels = (
        [sq(0, 0), sq(1, 0.5), np.zeros((0, 2))],
        [np.array([-1, 2, -1, -1]), np.array([-1, -1, -1, 2]), np.array([])],
    )
    with pytest.raises(ValueError, match=r"snap=1e-05 m collapses the cell of seed 2 .*cannot be joined.*lower snap"):
        _join_across_collapsed(verts, labels, [2], 1e-5)
    verts[1], labels[1] = sq(1, 0), np.array([0, -1, -1, 2])  # facing edges, but 0 and 1 are neighbours already
    with pytest.raises(ValueError, match=r"second common edge"):
        _join_across_collapsed(verts, labels, [2], 1e-5)
    labels[1] = np.array([-1, -1, -1, 2])
    _join_across_collapsed(verts, labels, [2], 1e-5)
    assert labels[0].tolist() == [-1, 1, -1, -1] and labels[1].tolist() == [-1, -1, -1, 0]


# --- loading: 200 MPa, 100x faster, 100x slower ------------------------------------------------
def test_isotropic_200MPa(block):
    """Isotropic phase at p = 200 MPa (Table-1 brittle set: no crack in compression): the mean mesh
    stress is -p within 1.5 % (measured sxx -0.995 p, syy -0.993 p), the shear within 0.5 % of p."""
    p, mat = 200e6, vgcm.material()
    scene = vgcm.build(block, mat)
    r = protocols.compression(scene, confinement=p, load=loading.Loading(progress=0, iso_steps=1000, max_steps=1))
    sxx, syy, sxy = macro.mean_triangle_stress(block)
    assert r.extra["iso_steps"] >= 1000
    assert -sxx == pytest.approx(p, rel=0.015) and -syy == pytest.approx(p, rel=0.015) and abs(sxy) < 0.005 * p
    assert scene.law.crackCounts() == (0, 0)


def test_biaxial_200MPa_axial_phase(block):
    """Unbreakable contacts: after the isotropic phase, 3e-4 axial strain at the default rate keeps the
    applied lateral pressure at p within 1 % and the mean sxx at -p within 2 %; q > 0."""
    p, mat = 200e6, vgcm.material(**UNBREAKABLE)
    scene = vgcm.build(block, mat)
    r = protocols.compression(
        scene, confinement=p, load=loading.Loading(progress=0, iso_steps=1000, max_strain=3e-4, ramp_steps=200)
    )
    c = r.curves
    assert r.stop.startswith("strain limit") and np.all(np.isfinite(c["sigma_a"]))
    assert c["sigma_a"][0] == pytest.approx(p, rel=0.02)
    assert np.all(np.abs(c["sigma_l"] / p - 1) < 0.01) and c["q"][-1] > 0
    assert -macro.mean_triangle_stress(block)[0] == pytest.approx(p, rel=0.02)


def energy_in(r, t):
    """Work of the top face: integral of its reaction over its displacement [J]."""
    c = r.curves
    return float(np.trapz(c["sigma_top"] * r.extra["width0"] * (1 - c["eps_l"]) * t, c["eps_a"] * r.extra["height0"]))


def stored_energy(scene):
    """Kinetic + mesh + contact-spring energy minus the damping work [J]."""
    e = scene.integrator.kinetic + scene.integrator.elastic - scene.integrator.dampingWork
    for i in omega().interactions:
        if i.isReal:
            p = i.phys
            e += sum(0.5 * f * f / k for f, k in zip(p.fn, p.kn)) + sum(
                0.5 * f * f / (p.eta * k) for f, k in zip(p.fs, p.kn)
            )
    return e


def test_rate_100x_faster(block):
    """100 x the default rate (1.6 x the source's), Table-1 brittle set, to 2 % strain: no guard
    error, finite curves, and the energy balance: kinetic + mesh + contact springs + damping work <=
    the work of the top face (measured 1.7 + 14.2 + 14.8 + 21.7 = 52.3 <= 66.8 J: the rest went with
    127 cracks); the inertia raises the peak above the default-rate one (measured 251 > 171 MPa)."""
    mat = vgcm.material()
    scene = vgcm.build(block, mat)
    slow = protocols.compression(scene, load=loading.Loading(progress=0))
    scene = vgcm.build(block, mat)
    r = protocols.compression(
        scene, load=loading.Loading(progress=0, rate=100 * loading.RATE, ramp_steps=100, sample_every=1)
    )
    c = r.curves
    assert r.stop.why is stops.Why.STRAIN_LIMIT and np.all(np.isfinite(c["sigma_a"]))
    assert 0 < stored_energy(scene) <= energy_in(r, mat.thickness)
    assert c["sigma_a"].max() > slow.curves["sigma_a"].max() > 0


def test_rate_100x_slower_applies_the_displacement(block):
    """1/100 of the default rate, 3000 steps: after the ramp the top face moves by exactly rate per
    step (rel 1e-6), and the secant stress/strain is the static modulus within 1 % (quasi-static)."""
    mat = vgcm.material()
    scene = vgcm.build(block, mat)
    rate = loading.RATE / 100
    ld = loading.Loading(progress=0, rate=rate, max_steps=3000, control="constant")
    r = protocols.compression(scene, load=ld)
    c = r.curves
    d = c["eps_a"] * r.extra["height0"]
    post = c["step"] > ld.ramp_steps + ld.sample_every
    np.testing.assert_allclose(np.diff(d[post]) / np.diff(c["step"][post]), rate, rtol=1e-6)
    assert d[-1] == pytest.approx(rate * (r.steps - ld.ramp_steps / 2), rel=0.02)
    assert c["sigma_a"][-1] / c["eps_a"][-1] == pytest.approx(variant(block, "table1")["E"], rel=0.01)


# --- the stability guard ---------------------------------------------------------------------
def test_real_masses_dt_above_critical_is_refused(block):
    scene = vgcm.build(block, vgcm.material(), mass_scaling=False)
    O, I = omega(), scene.integrator
    assert O.dt == pytest.approx(0.72 * I.criticalDt, rel=1e-12)
    O.run(10, True)
    crit, it = I.criticalDt, O.iter
    nodes = np.array(O.bodies[3].shape.nodes)
    O.dt = 2 * crit
    with pytest.raises(
        RuntimeError, match=rf"O\.dt = {2 * crit:.6g} is above dtSafety x critical step = 0\.8 x {crit:.6g}"
    ):
        vgcm.run(10)
    assert O.iter == it and np.array_equal(np.array(O.bodies[3].shape.nodes), nodes)  # nothing moved


def inject_nan(asm, c, k):
    sh = omega().bodies[c].shape
    v = [tuple(x) for x in sh.nodeVel]
    v[k] = (float("nan"), 0.0)
    sh.nodeVel = v


def test_nan_velocity_of_a_corner_node_names_body_and_node(block):
    vgcm.build(block, vgcm.material())
    n = int(np.argmin(np.hypot(*block.nodes.T)))  # the node at (0, 0): in no contact's triangle
    c = int(block.node_cell[n])
    inject_nan(block, c, n - int(block.cells["first_node"][c]))
    with pytest.raises(RuntimeError, match=rf"body {c} \(node {n - block.cells['first_node'][c]}\) has a non-finite"):
        vgcm.run(5)


def test_nan_velocity_of_an_inner_node_names_body_and_node(block):
    vgcm.build(block, vgcm.material())
    c = 7
    k = int(block.cells["n_vertices"][c])  # the inner node: in every triangle of the cell
    inject_nan(block, c, k)
    with pytest.raises(RuntimeError, match=rf"body {c} \(node {k}\)"):
        vgcm.run(5)


def test_an_error_yade_loses_is_still_raised(block):
    """YADE's O.run(n, True) returns without raising when the engine thread has already stopped on the error
    before the wait begins (ThreadRunner clears its running flag, wait() then returns at once): made certain
    here by starting the run without waiting.  The integrator keeps the message; vgcm.run raises it."""
    import re
    import time

    from yade.wrapper import VgcmIntegrator

    vgcm.build(block, vgcm.material())
    inject_nan(block, 7, 0)
    O = omega()
    O.run(5)
    t0 = time.time()
    while O.running and time.time() - t0 < 60:
        time.sleep(0.01)
    O.wait()  # the error is lost here: no exception
    I = next(e for e in O.engines if isinstance(e, VgcmIntegrator))
    assert O.iter == 0 and re.search(r"body 7 \(node 0\) has a non-finite", I.lastError)
    with pytest.raises(RuntimeError, match=r"body 7 \(node 0\) has a non-finite"):
        vgcm.run(5)  # the same scene again: raised, every time
    assert I.lastError.startswith("VgcmIntegrator: body 7")


def test_run_counts_its_steps_and_refuses_bad_counts(block):
    vgcm.build(block, vgcm.material())
    assert vgcm.run(7) == 7 and omega().iter == 7
    for bad in (0, -1, 2.5, True):
        with pytest.raises(ValueError, match="steps must be an integer >= 1"):
            vgcm.run(bad)


def test_run_stopped_early_by_another_engine_raises_unless_intended(block):
    """An engine that pauses O (here a PyRunner, once O.iter >= 3: in the 4th step, O.iter counting after the
    engines): an error naming the steps taken, unless the caller says the stop was intended (as the protocols'
    sampler does); then the steps taken (1: the runner pauses in the first step)."""
    from yade.wrapper import PyRunner

    vgcm.build(block, vgcm.material())
    O = omega()
    O.engines = O.engines + [PyRunner(iterPeriod=1, command="from yade import O\nif O.iter >= 3: O.pause()")]
    with pytest.raises(RuntimeError, match=r"the run stopped after 4 of 10 steps \(iteration 4\)"):
        vgcm.run(10)
    assert vgcm.run(10, intended_stop=lambda: True) == 1 and O.iter == 5


def junction_grid():
    """The 4 x 2 grid, R = 3.535 mm: diagonal neighbours' circles 1.07 um apart; a uniaxial strain of
    ~1.5e-4 makes them meet: new (non-Laguerre, PCM) contacts during the run (6 of them)."""
    return grid(radii=3.535 * MM, snap=1e-12)


def compress_with_new_contacts(asm, factor, mass_scaling=True):
    """Uniaxial to 1e-3 with mu = 0 (no friction work); contacts created from now on are `factor` x
    stiffer (the shared VgcmMat's kn, which Ip2 reads at creation)."""
    mat = vgcm.material(**UNBREAKABLE, mu=0.0)
    scene = vgcm.build(asm, mat, mass_scaling=mass_scaling)
    masses = {c: np.array(omega().bodies[c].shape.nodeMass) for c in range(len(asm.cells))}
    mat.kn *= factor
    r = protocols.compression(
        scene, load=loading.Loading(progress=0, max_strain=1e-3, ramp_steps=200, peak_drop=0.5, sample_every=1)
    )
    return scene, r, masses, mat


@pytest.mark.parametrize("factor", [1.0, 1e6])
def test_new_contacts_mass_scaling_adapts(factor):
    """New contacts mid-run, as stiff as the others or 1e6 x stiffer: no error, the masses of their
    triangle nodes follow (>= 1e5 x for 1e6; measured 9.1e5), criticalDt stays dt/0.9, and the kinetic
    mechanical energy (kinetic + stored) does not grow once the top face stops (no work is done then)."""
    asm = junction_grid()
    scene, r, masses, mat = compress_with_new_contacts(asm, factor)
    new = [i for i in omega().interactions if i.isReal and not i.geom.laguerre]
    assert len(new) >= 2 and "strain limit" in r.stop and np.all(np.isfinite(r.curves["sigma_a"]))
    assert all(k == pytest.approx(factor * KN * a) for i in new for k, a in zip(i.phys.kn, i.phys.areas))
    grown = max(np.max(np.array(omega().bodies[c].shape.nodeMass) / masses[c]) for i in new for c in (i.id1, i.id2))
    assert grown >= (1e5 if factor > 1 else 1.5)
    assert scene.integrator.criticalDt == pytest.approx(1 / 0.9, rel=1e-12)
    work, stored = energy_in(r, mat.thickness), stored_energy(scene)
    Faces(asm, mat.thickness).prescribe(TOP, "y", 0.0)
    omega().run(2000, True)
    assert stored_energy(scene) <= 1.01 * stored  # measured +0.2 % (1 and 1e6): the energy balance closes to 1 %
    if factor == 1.0:  # energy balance closes: measured 0.99996
        assert stored == pytest.approx(work, rel=0.01)


def test_new_stiff_contacts_keep_the_momentum():
    """A mass raised 9e5 x by a new stiff contact keeps its momentum (v m_old/m_new): the kinetic energy
    stays below the work input (it was 4 x above it, 1.55 J > 0.39 J, when the velocities were kept)."""
    asm = junction_grid()
    scene, r, _, mat = compress_with_new_contacts(asm, 1e6)
    assert scene.integrator.kinetic < energy_in(r, mat.thickness)


def test_new_stiff_contacts_create_no_energy():
    """Six circle contacts 1e6 x stiffer than the bonds, found mid-run: stored + dissipated energy = the work of the
    top face within 1 % (measured 1.0005; with the first step's displacement counted, before the contact existed,
    1.141: they stored 1/2 k_n dx^2 that no force paid for, 0.088 J at the step they were found)."""
    asm = junction_grid()
    scene, r, _, mat = compress_with_new_contacts(asm, 1e6)
    assert stored_energy(scene) <= 1.01 * energy_in(r, mat.thickness)


def test_real_masses_new_contact_lowers_the_step():
    """Real masses: O.dt = 0.72 x critical; the first new contact (same material) lowers the critical
    step below O.dt / 0.8: O.dt follows (0.9 x 0.8 x the new critical step, adaptDt) and the run goes on;
    with adaptDt=False it stops with the error naming O.dt and the new critical step."""
    asm = junction_grid()
    mat = vgcm.material(**UNBREAKABLE, mu=0.0)
    for adapt in (True, False):
        scene = vgcm.build(asm, mat, mass_scaling=False)
        O, I = omega(), scene.integrator
        I.adaptDt = adapt
        dt0 = O.dt
        f = Faces(asm, mat.thickness)
        f.prescribe(BOTTOM, "y", 0.0)
        f.prescribe(TOP, "y", -0.1)  # 0.1 m/s: contact after ~160 steps
        if adapt:
            O.run(2000, True)
            assert any(i.isReal and not i.geom.laguerre for i in O.interactions)
            assert O.dt < dt0 and O.dt == pytest.approx(0.9 * 0.8 * I.criticalDt, rel=1e-12)
            assert np.isfinite(I.kinetic)
        else:
            with pytest.raises(RuntimeError, match=r"O\.dt = .* is above dtSafety x critical step") as e:
                vgcm.run(20000)
            assert f"{O.dt:.6g}" in str(e.value) and f"{I.criticalDt:.6g}" in str(e.value) and O.dt > 0.8 * I.criticalDt
            assert any(i.isReal and not i.geom.laguerre for i in O.interactions)


def jump_existing_contact(block, factor):
    """An existing contact's springs x factor behind the integrator's back (no mass refresh)."""
    mat = vgcm.material(**UNBREAKABLE)
    scene = vgcm.build(block, mat)
    f = Faces(block, mat.thickness)
    f.prescribe(BOTTOM, "y", 0.0)
    f.prescribe(TOP, "y", -1e-9)
    O = omega()
    O.run(300, True)
    mid = np.array((0.005, 0.01))  # the contact nearest the centre of the 10 x 20 mm block
    i = min((i for i in O.interactions if i.isReal), key=lambda i: np.hypot(*(np.array(i.geom.refPoint) - mid)))
    i.phys.kn = [k * factor for k in i.phys.kn]
    return O, scene


def test_unrefreshed_stiffness_jump_1e6_is_stopped(block):
    """x1e6 without mass refresh: the energy grows ~1e5 x per step and the run stops (non-finite
    force) within 50 steps (measured 8 with the contact (2, 24); the error named the contact (0, 8), where the
    force first became non-finite)."""
    O, scene = jump_existing_contact(block, 1e6)
    with pytest.raises(RuntimeError, match="unstable"):
        vgcm.run(50)


def test_unrefreshed_stiffness_jump_100_is_stopped(block):
    """x100 without refresh: a burst (kinetic 1e-7 -> 5.9e3 J in ~10 steps, the contact springs taking as much)
    that the mechanical-energy growth check must stop (it used to break the unbreakable contact unreported)."""
    O, scene = jump_existing_contact(block, 100.0)
    with pytest.raises(RuntimeError, match="unstable"):
        vgcm.run(3000)


# --- 10^6 steps at rest ----------------------------------------------------------------------
@pytest.mark.slow
@pytest.mark.parametrize("damping", [0.7, 0.0])
def test_million_steps_at_rest(block, damping):
    """A free, unloaded specimen for 1e6 steps (mass scaling, dt = 1): nodes stay within 1e-14 m of
    their start (measured 1.1e-15 m damped, 1.6e-15 m undamped: 1e-13 of the side), kinetic +
    elastic energy below 1e-17 J (measured 1.0e-21 / 1.5e-19 J; 1e-17 J is the energy of a uniform
    strain of ~7e-12); no guard error."""
    scene = vgcm.build(block, vgcm.material(), damping=damping)
    O, I = omega(), scene.integrator
    cells = range(len(block.cells))
    ref = np.concatenate([np.array(O.bodies[c].shape.nodes) for c in cells])
    drift = 0.0
    for _ in range(10):
        O.run(100000, True)
        x = np.concatenate([np.array(O.bodies[c].shape.nodes) for c in cells])
        drift = max(drift, float(np.abs(x - ref).max()))
        assert I.kinetic + I.elastic < 1e-17
    assert O.iter == 1000000 and drift < 1e-14
