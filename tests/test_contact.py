# SPDX-License-Identifier: GPL-2.0-or-later
"""The VGCM contact on two cells sharing one Laguerre edge (formulation §3-5): tension, shear,
moments, softening, energy and save/load."""

import numpy as np
import pytest

import vgcm

W, H, T = 0.01, 0.01, 0.08  # two 10 x 10 mm squares side by side, 80 mm thick


@pytest.fixture(scope="module")
def pair_assembly():
    return vgcm.from_circles(
        [[0.005, 0.005], [0.015, 0.005]], [0.0055, 0.0055], [(0, 0), (2 * W, 0), (2 * W, H), (0, H)], thickness=T
    )


def test_pair_assembly_is_two_squares(pair_assembly):
    a = pair_assembly
    assert len(a.cells) == 2 and len(a.edges) == 1
    assert a.edges["length"][0] == pytest.approx(H, rel=1e-12)
    np.testing.assert_allclose(a.cells["area"], W * H, rtol=1e-12)


def nodes_at(body, x, tol=1e-9):
    return [i for i, p in enumerate(body.shape.nodes) if abs(p[0] - x) < tol]


def setup_pull(asm, mat, rate):
    from yade.wrapper import Omega

    O = Omega()
    scene = vgcm.build(asm, mat, model="flexible", new_contacts=False)
    left, right = O.bodies[0], O.bodies[1]
    bl = [0] * len(left.shape.nodes)
    for i in nodes_at(left, 0.0):
        bl[i] = 1  # x fixed on the left face
    for i, p in enumerate(left.shape.nodes):
        if abs(p[0]) < 1e-9 and abs(p[1]) < 1e-9:
            bl[i] = 3  # and the corner (0, 0) in y too
    left.shape.nodeBlocked = bl
    br = [0] * len(right.shape.nodes)
    vel = [tuple(v) for v in right.shape.nodeVel]
    for i in nodes_at(right, 2 * W):
        br[i] = 1
        vel[i] = (rate, 0.0)  # the right face moves at `rate` per step (dt = 1)
    for i, p in enumerate(right.shape.nodes):
        if abs(p[0] - 2 * W) < 1e-9 and abs(p[1]) < 1e-9:
            br[i] = 3
            vel[i] = (rate, 0.0)
    right.shape.nodeBlocked = br
    right.shape.nodeVel = vel
    return O, scene, left, right, nodes_at(right, 2 * W)


def pull_force(right, face):
    return -sum(right.shape.nodeForce[i][0] for i in face)


def pull_curve(O, right, face, rate, peak, samples=300, every=20):
    """Run the pull; return (slope of the force-displacement curve between 20 % and 80 % of peak,
    force history)."""
    u, f = [], []
    for _ in range(samples):
        O.run(every, True)
        u.append(O.iter * rate)
        f.append(pull_force(right, face))
    u, f = np.array(u), np.array(f)
    elastic = (f > 0.2 * peak) & (f < 0.8 * peak)
    return np.polyfit(u[elastic], f[elastic], 1)[0], f


def test_flexible_pair_stiffness_is_the_series_of_cells_and_springs(pair_assembly):
    mat = vgcm.material()
    k_cell = mat.feYoung * T * H / W  # plane stress, uniaxial: E t H / L
    k_contact = mat.kn * H * T  # sum of the Lobatto springs: K_n A_c
    k = 1 / (2 / k_cell + 1 / k_contact)
    peak = mat.sigmaT * H * T
    rate = peak / k / 4000
    O, scene, left, right, face = setup_pull(pair_assembly, mat, rate)
    slope, f = pull_curve(O, right, face, rate, peak)
    assert slope == pytest.approx(k, rel=1e-2)
    assert f.max() == pytest.approx(peak, rel=1e-2)  # sigma_t W t (brittle)
    assert f[-1] < 1e-3 * peak  # broken: no tension
    cracks = scene.law.cracks
    assert len(cracks) == 3 and {c["type"] for c in cracks} == {"tensile"}
    phys = O.interactions[0, 1].phys
    assert len(phys.dn) == 0 and len(phys.ds) == 0  # brittle: no softening state
    assert all(phys.broken) and O.interactions[0, 1].isReal  # broken, never erased


def test_shear_peak_then_friction_under_constant_normal_force(pair_assembly):
    from yade.wrapper import Omega

    O = Omega()
    mat = vgcm.material()
    scene = vgcm.build(pair_assembly, mat, model="flexible", new_contacts=False)
    left, right = O.bodies[0], O.bodies[1]
    fn = 0.2 * mat.tau * H * T  # compression, N
    n = len(right.shape.nodes)
    left.shape.nodeBlocked = [3] * n  # left cell held
    face = nodes_at(right, 2 * W)
    ext = [(0.0, 0.0)] * n
    for i in face:
        ext[i] = (-fn / len(face), 0.0)
    right.shape.nodeExtForce = ext
    right.shape.nodeBlocked = [2] * n  # y held (no drift, no rotation)
    O.run(3000, True)  # settle under the normal load
    phys = O.interactions[0, 1].phys
    assert sum(phys.fn) == pytest.approx(fn, rel=1e-3)
    peak = mat.tau * H * T + mat.mu * fn
    rate = peak / (mat.eta * mat.kn * H * T) / 3000
    right.shape.nodeBlocked = [2] * n  # y prescribed: a uniform slip
    right.shape.nodeVel = [(v[0], rate) for v in right.shape.nodeVel]
    shear = []
    for _ in range(500):
        O.run(10, True)
        shear.append(-sum(O.interactions[0, 1].phys.fs))
    shear = np.array(shear)
    assert np.abs(shear).max() == pytest.approx(peak, rel=1e-2)  # tau A + mu F_n (F30)
    assert np.abs(shear[-10:]).mean() == pytest.approx(mat.mu * fn, rel=2e-2)  # then pure friction
    assert {c["type"] for c in scene.law.cracks} == {"shear"}


@pytest.mark.parametrize("points, factor", [(1, 0.0), (2, 1 / 4), (3, 1 / 12), (5, 1 / 12)])
def test_rigid_rotational_stiffness(pair_assembly, points, factor):
    """K_n A W^2/12 for 3 and 5 Lobatto points, /4 for 2, 0 for PCM (formulation §4)."""
    from yade.wrapper import Omega

    O = Omega()
    mat = vgcm.material(**vgcm.TABLE1["rigid-brittle"])
    model = "pcm-rigid" if points == 1 else "rigid"
    vgcm.build(pair_assembly, mat, model=model, points=points, new_contacts=False)
    a, b = O.bodies[0], O.bodies[1]
    for body in (a, b):
        body.dynamic = False
    x0 = np.array(O.interactions[0, 1].geom.refPoint)
    omega = 1e-7  # rad per step (dt = 1)
    rb = np.array(b.state.pos)[:2] - x0
    b.state.angVel = (0, 0, omega)
    b.state.vel = (-omega * rb[1], omega * rb[0], 0)  # rotation about the reference point
    O.run(1, True)
    torque = (
        O.forces.t(b.id)[2]
        - (x0[0] - b.state.pos[0]) * O.forces.f(b.id)[1]
        + (x0[1] - b.state.pos[1]) * O.forces.f(b.id)[0]
    )
    k_rot = -torque / omega
    expected = factor * mat.kn * (H * T) * H**2
    if factor == 0:
        assert abs(k_rot) < 1e-9 * mat.kn * H * T * H**2
    else:
        assert k_rot == pytest.approx(expected, rel=1e-2)


def test_bad_model_inputs(pair_assembly):
    with pytest.raises(ValueError, match="model"):
        vgcm.build(pair_assembly, model="soft")
    with pytest.raises(ValueError, match="points"):
        vgcm.build(pair_assembly, points=4)
    with pytest.raises(ValueError, match="points"):
        vgcm.build(pair_assembly, model="pcm-rigid", points=5)
    with pytest.raises(ValueError, match="threads"):
        vgcm.build(pair_assembly, threads=7)
    with pytest.raises(ValueError, match="damping"):
        vgcm.build(pair_assembly, damping=1.0)


@pytest.mark.parametrize("model", ["flexible", "rigid"])
def test_bilinear_pull_dissipates_gfn_times_area(pair_assembly, model):
    """Full separation under the bilinear law dissipates G_f,n A."""
    from yade.wrapper import Omega

    mat = vgcm.material(**vgcm.TABLE1[f"{model}-bilinear"])
    uf = 2 * mat.gfn / mat.sigmaT  # opening at zero strength
    if model == "flexible":
        rate = 1.5 * uf / 6000
        O, scene, left, right, face = setup_pull(pair_assembly, mat, rate)
    else:
        O = Omega()
        scene = vgcm.build(pair_assembly, mat, model="rigid", new_contacts=False)
        O.bodies[0].dynamic = False
        O.bodies[1].dynamic = False
        rate = 1.5 * uf / 6000
        O.bodies[1].state.vel = (rate, 0, 0)
    O.run(6000, True)
    phys = O.interactions[0, 1].phys
    assert all(phys.broken)
    assert scene.law.dissipatedDamage == pytest.approx(mat.gfn * H * T, rel=2e-2)
    assert max(phys.dn) == pytest.approx(1.0)


def test_circles_meeting_later_get_a_frictional_point_contact():
    """Cells that were not Laguerre neighbours get a cohesionless PCM contact when their circles overlap."""
    from yade.wrapper import Omega

    O = Omega()
    asm = vgcm.from_circles(
        [[0.005, 0.005], [0.015, 0.005], [0.025, 0.005]],
        [0.005, 0.005, 0.005],
        [(0, 0), (0.03, 0), (0.03, 0.01), (0, 0.01)],
        thickness=T,
    )
    assert len(asm.edges) == 2  # 0-1 and 1-2 only
    mat = vgcm.material(**vgcm.TABLE1["rigid-brittle"])
    vgcm.build(asm, mat, model="rigid", new_contacts=True)
    for b in O.bodies:
        b.dynamic = False
    O.bodies[0].dynamic = True  # the collider pairs a dynamic body
    O.bodies[1].state.pos = (0.015, 0.02, 0)  # take the middle cell away
    O.bodies[2].state.vel = (-1e-6, 0, 0)  # and bring cell 2 towards cell 0
    O.run(1, True)
    assert not O.interactions.has(0, 2) or not O.interactions[0, 2].isReal
    O.bodies[2].state.pos = (0.0149, 0.005, 0)  # circles now overlap by 0.1 mm
    O.run(2, True)
    assert O.interactions.has(0, 2)
    i = O.interactions[0, 2]
    assert i.isReal
    assert not i.geom.laguerre and len(i.geom.offsets) == 1 and i.geom.dv == 0
    assert not i.phys.cohesive and all(i.phys.broken)  # pure friction from the start
    assert i.phys.fn[0] > 0  # approaching: compression
    assert i.phys.kn[0] == pytest.approx(mat.kn * 2 * 0.005 * T)  # width = the smaller diameter
    # the new contact's stiffness enters the scaled mass of the dynamic cell: m = 0.25 (1+alpha) K_t (dt/s)^2
    integ = O.engines[-1]
    kt = sum(2 * (1 + j.phys.eta) * sum(j.phys.kn) for j in O.interactions if 0 in (j.id1, j.id2))
    f = 0.25 * (1 + integ.damping) / integ.massSafety**2
    assert O.bodies[0].state.mass == pytest.approx(f * kt, rel=1e-12)
    # and the rotational counterpart: I = f * sum 2 (1 + eta) k_n |x_J - x_body|^2
    x = np.array(O.bodies[0].state.pos)[:2]
    kr = sum(
        2 * (1 + j.phys.eta) * k * float(np.sum((np.array(p) - x) ** 2))
        for j in O.interactions
        if 0 in (j.id1, j.id2)
        for k, p in zip(j.phys.kn, j.geom.points)
    )
    assert O.bodies[0].state.inertia[2] == pytest.approx(f * kr, rel=1e-3)  # points moved a little since


@pytest.mark.parametrize("model", ["flexible", "rigid"])
def test_specimen_save_load_continues_bit_for_bit(small, tmp_path, model):
    """O.save mid-run, O.load, continue: identical to the uninterrupted run (1 thread),
    the energy bookkeeping too (the law's dissipated energies are saved with the scene)."""
    from yade.wrapper import InteractionLoop, Omega, VgcmIntegrator

    O = Omega()
    mat = vgcm.material(**vgcm.TABLE1[f"{model}-bilinear"])
    vgcm.build(small, mat, model=model)
    # squeeze: every cell gets a small random velocity, so that contacts load, soften and slide
    rng = np.random.default_rng(4)
    for b in O.bodies:
        v = 2e-7 * rng.standard_normal(2)
        if model == "flexible":
            b.shape.nodeVel = [tuple(v)] * len(b.shape.nodes)
        else:
            b.state.vel = (v[0], v[1], 0)
    O.run(50, True)
    path = str(tmp_path / "run.yade.gz")
    O.save(path)
    O.run(200, True)

    def snapshot():
        if model == "flexible":
            x = np.concatenate([np.array(b.shape.nodes).ravel() for b in O.bodies])
        else:
            x = np.concatenate([np.array(b.state.pos) for b in O.bodies])
        f = np.concatenate([np.r_[i.phys.fn, i.phys.fs] for i in O.interactions])
        law = next(e for e in O.engines if isinstance(e, InteractionLoop)).lawDispatcher.functors[0]
        integ = next(e for e in O.engines if isinstance(e, VgcmIntegrator))
        return x, f, [law.dissipatedDamage, law.dissipatedFriction, integ.dampingWork, integ.unbalanced]

    ref = snapshot()
    assert np.abs(ref[1]).max() > 0
    assert ref[2][2] < 0  # damping worked
    assert ref[2][0] > 0 or model == "rigid"  # flexible: bonds softened (rigid: none in 250 steps)
    O.load(path)
    O.run(200, True)
    got = snapshot()
    np.testing.assert_array_equal(got[0], ref[0])
    np.testing.assert_array_equal(got[1], ref[1])
    assert got[2] == ref[2]


def test_energy_conserved_with_contacts_real_masses(pair_assembly):
    """Energy: no damping, no mass scaling: kinetic + mesh + contact energy constant (1 %)."""
    from yade.wrapper import Omega

    O = Omega()
    mat = vgcm.material(sigma_t=1e12, tau=1e12)  # the bond never breaks here
    scene = vgcm.build(pair_assembly, mat, model="flexible", damping=0.0, mass_scaling=False, new_contacts=False)
    assert O.dt == pytest.approx(0.72 * scene.integrator.criticalDt, rel=1e-6)
    rng = np.random.default_rng(2)
    for b in O.bodies:  # a random velocity field (the contact law is incremental)
        b.shape.nodeVel = [tuple(p) for p in 1e-3 * rng.standard_normal((len(b.shape.nodes), 2))]
    O.run(1, True)

    def energy():
        return scene.integrator.kinetic + scene.integrator.elastic + scene.law.elasticEnergy()

    e0 = energy()
    dev, contact = [], []
    for _ in range(100):
        O.run(100, True)
        dev.append(energy() / e0 - 1)
        contact.append(scene.law.elasticEnergy() / e0)
    assert max(contact) > 0.01  # the springs take a real share of the energy
    assert np.abs(dev).max() < 1e-2


def test_bilinear_shear_dissipates_gfs_times_area(pair_assembly):
    """Shear: a uniform slip to full separation under no normal force: G_f,s A."""
    from yade.wrapper import Omega

    O = Omega()
    mat = vgcm.material(**vgcm.TABLE1["flexible-bilinear"])
    scene = vgcm.build(pair_assembly, mat, model="flexible", new_contacts=False)
    left, right = O.bodies[0], O.bodies[1]
    n = len(right.shape.nodes)
    left.shape.nodeBlocked = [3] * n
    usf = 2 * mat.gfs / mat.tau
    rate = 1.3 * usf / 8000
    right.shape.nodeBlocked = [2] * n  # y prescribed (uniform slip), x free
    right.shape.nodeVel = [(0.0, rate)] * n
    O.run(8000, True)
    phys = O.interactions[0, 1].phys
    assert all(phys.broken)
    assert scene.law.dissipatedDamage == pytest.approx(mat.gfs * H * T, rel=2e-2)
    assert len(scene.law.cracks) == 3


def test_mixed_scene_rigid_and_flexible_cell(pair_assembly):
    """A rigid cell bonded to a flexible one: the pull stiffness is the flexible cell in series with
    the springs; the rigid cell carries no node data."""
    from yade.wrapper import Omega

    O = Omega()
    # nu = 0: the flexible cell does not contract against the rigid one (no shear at the contact, whose
    # Mohr-Coulomb coupling would lower the tensile peak: 0.945 sigma_t W t measured with nu = 0.23)
    mat = vgcm.material(fe_poisson=0.0)
    scene = vgcm.build(pair_assembly, mat, model="flexible", new_contacts=False, flexible=[False, True])
    left, right = O.bodies[0], O.bodies[1]
    assert not left.shape.flexible and len(left.shape.nodes) == 0
    left.dynamic = False  # held
    k = 1 / (W / (mat.feYoung * T * H) + 1 / (mat.kn * H * T))
    peak = mat.sigmaT * H * T
    rate = peak / k / 4000
    n = len(right.shape.nodes)
    face = nodes_at(right, 2 * W)
    blocked, vel = [0] * n, [(0.0, 0.0)] * n
    for i in face:
        blocked[i], vel[i] = 1, (rate, 0.0)
    low = min(face, key=lambda i: right.shape.nodes[i][1])
    blocked[low] = 3
    right.shape.nodeBlocked, right.shape.nodeVel = blocked, vel
    slope, f = pull_curve(O, right, face, rate, peak)
    assert slope == pytest.approx(k, rel=1e-2)
    assert f.max() == pytest.approx(peak, rel=1e-2)
    assert len(scene.law.cracks) == 3


def test_specimen_mass_scaling_dt1_no_energy_growth(small):
    """Stability: a bonded flexible specimen, undamped, dt = 1, scaled masses: 20 000 steps, no growth."""
    from yade.wrapper import Omega

    O = Omega()
    mat = vgcm.material(sigma_t=1e12, tau=1e12)
    scene = vgcm.build(small, mat, model="flexible", damping=0.0, new_contacts=False)
    rng = np.random.default_rng(5)
    for b in O.bodies:
        b.shape.nodeVel = [tuple(p) for p in 1e-9 * rng.standard_normal((len(b.shape.nodes), 2))]
    O.run(1, True)

    def energy():
        return scene.integrator.kinetic + scene.integrator.elastic + scene.law.elasticEnergy()

    e0 = energy()
    e = []
    for _ in range(40):
        O.run(500, True)
        e.append(energy() / e0)
    e = np.array(e)
    assert np.all(np.isfinite(e))
    assert np.abs(e - 1).max() < 2e-2  # bounded, no growth
    assert abs(e[-10:].mean() - e[:10].mean()) < 1e-2


def test_point_records_seen_from_python(pair_assembly):
    """Each contact keeps its points in one flat record (VgcmGeom, VgcmPhys); Python sees one list per quantity,
    consistent with the geometry (points on the shared edge, shape functions summing to 1, areas = the Lobatto
    weights x edge x thickness, k_n = K_n A), settable where it makes sense, and refused with the wrong length."""
    from yade.wrapper import Omega

    O = Omega()
    mat = vgcm.material()
    vgcm.build(pair_assembly, mat, model="flexible", new_contacts=False)
    i = O.interactions[0, 1]
    g, p = i.geom, i.phys
    assert len(g.points) == len(g.offsets) == len(p.fn) == len(p.pointForce) == 3
    np.testing.assert_allclose([x[0] for x in g.points], W, atol=1e-12)  # on the edge x = W
    np.testing.assert_allclose(sorted(x[1] for x in g.points), [0, H / 2, H], atol=1e-12)
    for N in list(g.shapeA) + list(g.shapeB):
        assert sum(N) == pytest.approx(1.0, abs=1e-12)
    np.testing.assert_allclose(sorted(p.areas), np.array([1, 1, 4]) / 6 * H * T, rtol=1e-12)
    np.testing.assert_allclose(g.areas, p.areas, rtol=0)
    np.testing.assert_allclose(p.kn, mat.kn * np.array(p.areas), rtol=1e-12)
    assert list(p.broken) == [0, 0, 0] and list(p.gap) == [0, 0, 0]
    p.kn = [2 * k for k in p.kn]
    np.testing.assert_allclose(p.kn, 2 * mat.kn * np.array(p.areas), rtol=1e-12)
    with pytest.raises(ValueError, match=r"VgcmPhys\.kn: got 2 values for 3 contact points"):
        p.kn = [1.0, 2.0]
    with pytest.raises(ValueError, match=r"VgcmPhys\.broken"):
        p.broken = [1]
