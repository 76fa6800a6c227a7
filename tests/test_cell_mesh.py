# SPDX-License-Identifier: GPL-2.0-or-later
"""Flexible cells: the inner constant-strain triangles and VgcmIntegrator
(formulation §6, §7; for a single cell: the patch test, stability, energy, save/load)."""

import math

import numpy as np
import pytest

import vgcm
from vgcm.scene import cell_body

E, NU, T = 51.6e9, 0.23, 0.08


@pytest.fixture
def one_cell(small):
    """A scene with one flexible cell (an interior cell of the small specimen)."""
    from yade.wrapper import Omega, VgcmIntegrator

    O = Omega()
    O.resetThisScene()
    c = int(np.argmax(small.cells["n_vertices"]))
    mat = vgcm.material(fe_young=E, fe_poisson=NU, thickness=T)
    O.materials.append(mat)
    bid = O.bodies.append(cell_body(small, c, mat, flexible=True))
    O.engines = [VgcmIntegrator(label="integrator")]
    O.dt = 1.0
    yield O, O.bodies[bid]
    O.resetThisScene()


def plane_stress(eps):
    exx, eyy, gxy = eps
    k = E / (1 - NU**2)
    return np.array([k * (exx + NU * eyy), k * (NU * exx + eyy), k * (1 - NU) / 2 * gxy])


def impose(body, grad, rotation=0.0, inner_free=True):
    """Vertex nodes at X + G X (then rotated), fixed; the inner node free at its reference position."""
    s = body.shape
    X = np.array(s.refNodes)
    c, sn = math.cos(rotation), math.sin(rotation)
    R = np.array([[c, -sn], [sn, c]])
    x = (X + X @ np.asarray(grad).T) @ R.T
    n = len(X)
    if inner_free:
        x[-1] = X[-1] @ R.T  # start the inner node off its equilibrium (no strain on it)
    s.nodes = [tuple(p) for p in x]
    s.nodeVel = [(0.0, 0.0)] * n
    s.nodeBlocked = [3] * (n - 1) + ([0] if inner_free else [3])


@pytest.mark.parametrize("rotation", [0.0, math.radians(30)])
def test_patch_test_uniform_plane_stress(one_cell, rotation):
    """Patch test: linear field on the boundary nodes -> every triangle carries the plane-stress solution."""
    O, b = one_cell
    g = np.array([[2.0e-3, 0.7e-3], [0.7e-3, -1.1e-3]])  # symmetric: a pure strain
    impose(b, g, rotation)
    O.run(3000, True)
    eps = np.array([g[0, 0], g[1, 1], 2 * g[0, 1]])
    expected = plane_stress(eps)
    got = np.array(b.shape.stress)
    # F = R (I + G) with G symmetric: the polar rotation is R exactly and the co-rotated strain is G,
    # so the rotated patch carries the same stress (round-off floor ~ ulp(x) / (edge * strain) ~ 1e-11)
    tol = 1e-10
    np.testing.assert_allclose(got, np.tile(expected, (len(got), 1)), rtol=tol, atol=tol * np.abs(expected).max())
    np.testing.assert_allclose(b.shape.triangleAngle, rotation, atol=1e-12)
    # the inner node sits where the linear field puts it
    X = np.array(b.shape.refNodes)[-1]
    c, s = math.cos(rotation), math.sin(rotation)
    np.testing.assert_allclose(b.shape.nodes[-1], np.array([[c, -s], [s, c]]) @ (X + g @ X), rtol=0, atol=1e-12)


def test_rigid_rotation_is_stress_free(one_cell):
    """Co-rotational: a rigid rotation by 40 degrees leaves the triangles unstressed."""
    O, b = one_cell
    impose(b, np.zeros((2, 2)), math.radians(40), inner_free=False)
    O.run(1, True)
    # round-off only: ulp(0.08 m) / 1 mm edges * E ~ 1e-3 Pa; a small-strain CST would carry E (1 - cos 40deg) ~ 12 GPa
    assert np.abs(np.array(b.shape.stress)).max() < 1e-12 * E


def reference_stiffness(X):
    """Independent K_e = t A B^T D B of the fan triangles (vertices, then the inner node)."""
    n = len(X)
    K = np.zeros((2 * n, 2 * n))
    k = E / (1 - NU**2)
    D = k * np.array([[1, NU, 0], [NU, 1, 0], [0, 0, (1 - NU) / 2]])
    for t in range(n - 1):
        ids = [t, (t + 1) % (n - 1), n - 1]
        (x1, y1), (x2, y2), (x3, y3) = X[ids]
        A = 0.5 * ((x2 - x1) * (y3 - y1) - (x3 - x1) * (y2 - y1))
        b = np.array([y2 - y3, y3 - y1, y1 - y2]) / (2 * A)
        c = np.array([x3 - x2, x1 - x3, x2 - x1]) / (2 * A)
        B = np.zeros((3, 6))
        B[0, 0::2], B[1, 1::2], B[2, 0::2], B[2, 1::2] = b, c, c, b
        dofs = np.ravel([[2 * i, 2 * i + 1] for i in ids])
        K[np.ix_(dofs, dofs)] += T * A * B.T @ D @ B
    return K


def test_small_strain_forces_equal_minus_k_u(one_cell):
    """For small displacements the internal nodal forces are -K u with the textbook CST stiffness."""
    O, b = one_cell
    X = np.array(b.shape.refNodes)
    u = 1e-8 * np.cos(3.0 * np.arange(X.size)).reshape(X.shape)
    b.shape.nodes = [tuple(p) for p in X + u]
    b.shape.nodeBlocked = [3] * len(X)
    O.run(1, True)
    f = np.array(b.shape.nodeForce).ravel()
    expected = -reference_stiffness(X) @ u.ravel()
    # rotation of the elements ~ |u|/edge ~ 1e-5: the co-rotational forces differ from -K u at that order
    np.testing.assert_allclose(f, expected, rtol=0, atol=1e-4 * np.abs(expected).max())
    np.testing.assert_allclose(f.reshape(-1, 2).sum(axis=0), 0, atol=1e-9 * np.abs(f).max())  # no net internal force


def perturb(b, amp=1e-7, seed=1):
    rng = np.random.default_rng(seed)
    X = np.array(b.shape.refNodes)
    b.shape.nodes = [tuple(p) for p in X + amp * rng.standard_normal(X.shape)]
    b.shape.nodeVel = [(0.0, 0.0)] * len(X)


def test_energy_conserved_without_damping_real_masses(one_cell):
    """Energy (the mesh): no damping, real masses: kinetic + elastic constant."""
    O, b = one_cell
    integ = O.engines[0]
    integ.damping, integ.massScaling = 0.0, False
    O.dt = 1e-12
    integ.refreshMasses()
    O.dt = 0.5 * integ.criticalDt
    perturb(b)
    O.run(1, True)
    e0 = integ.kinetic + integ.elastic
    assert integ.elastic > 0
    energies = []
    for _ in range(100):
        O.run(100, True)
        energies.append(integ.kinetic + integ.elastic)
    assert max(abs(e - e0) for e in energies) < 1e-2 * e0


def test_mass_scaling_dt1_no_energy_growth(one_cell):
    """Stability: 20 000 undamped steps at dt = 1 with Gershgorin-scaled masses: no growth."""
    O, b = one_cell
    integ = O.engines[0]
    integ.damping = 0.0
    perturb(b)
    O.run(1, True)
    e0 = integ.kinetic + integ.elastic
    e = []
    for _ in range(40):
        O.run(500, True)
        e.append(integ.kinetic + integ.elastic)
    e = np.array(e) / e0
    # bounded (the shadow energy of the scheme is exact only for linear motion; the free cell also rotates)
    assert np.abs(e - 1).max() < 5e-3
    assert abs(e[-10:].mean() - e[:10].mean()) < 2e-3  # no drift
    assert np.all(np.isfinite(np.array(b.shape.nodes)))
    assert integ.criticalDt >= 1.0  # m = 0.25 K_t dt^2 makes dt = 1 admissible


def test_step_above_critical_stops_with_a_diagnosis(one_cell):
    O, b = one_cell
    integ = O.engines[0]
    integ.massScaling = False
    O.dt = 1e-3  # far above the real-mass critical step (~1e-7 s)
    with pytest.raises(Exception, match="critical"):
        vgcm.run(1)
    assert O.iter == 0


def test_damping_brings_the_cell_to_rest(one_cell):
    O, b = one_cell
    perturb(b, amp=1e-6)
    integ = O.engines[0]
    e0 = None
    O.run(1, True)
    e0 = integ.kinetic + integ.elastic
    O.run(5000, True)
    assert integ.kinetic + integ.elastic < 1e-6 * e0  # damped to rest (a free cell: no stress at rest)
    assert integ.dampingWork < 0


def test_save_load_continues_bit_for_bit(one_cell, tmp_path):
    """Save/load (the mesh): O.save mid-run, O.load, continue == uninterrupted, 1 thread."""
    O, b = one_cell
    perturb(b, amp=1e-6)
    O.run(50, True)
    path = str(tmp_path / "cell.yade.gz")
    O.save(path)
    O.run(100, True)
    ref = np.array(O.bodies[b.id].shape.nodes)
    O.load(path)
    O.run(100, True)
    np.testing.assert_array_equal(np.array(O.bodies[b.id].shape.nodes), ref)
