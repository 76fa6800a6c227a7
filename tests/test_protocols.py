# SPDX-License-Identifier: GPL-2.0-or-later
"""The lab-test protocols on small specimens: boundary conditions hold what they claim,
and the elastic Brazilian test matches the analytic disc solution."""

import math

import numpy as np
import pytest

import vgcm
from vgcm import boundary, loading, macro, protocols

UNBREAKABLE = dict(sigma_t=1e12, tau=1e12)


@pytest.fixture(scope="module")
def block():
    return vgcm.generate(width=0.02, height=0.04, seed=3)


@pytest.fixture(scope="module")
def disc():
    return vgcm.generate(shape="disc", diameter=0.08, seed=2)


def test_uniaxial_elastic_response_of_a_stiff_specimen_is_the_mesh(block):
    """Contacts 1e3 x stiffer and unbreakable: the specimen is the inner mesh, E = E_fe, nu = nu_fe
    (plane stress) through the whole protocol (faces, reactions, strains, regression).  The stiff
    contacts make the scaled masses heavy, hence the slow rate (at 1e-8 m/step: E = 0.97 E_fe)."""
    mat = vgcm.material(kn=211.56e11 * 1e3, **UNBREAKABLE)
    scene = vgcm.build(block, mat, model="flexible")
    # an elastic run has no peak: only the strain limit may stop it (peak_drop 0.5: a start-up wobble of
    # the heavy scaled masses is no peak)
    r = protocols.compression(
        scene,
        load=loading.Loading(
            progress=0, max_strain=1.5e-3, rate=5e-9, ramp_steps=200, peak_drop=0.5, control="constant"
        ),
    )
    c = r.curves
    assert r.stop.startswith("strain limit")
    E, nu = macro.elastic_moduli(c["eps_a"], c["sigma_a"], c["eps_l"], lo=0.3, hi=0.9, drop=0.5)
    assert E == pytest.approx(51.6e9, rel=0.02)
    assert nu == pytest.approx(0.23, abs=0.01)
    assert c["cracks_tensile"][-1] + c["cracks_shear"][-1] == 0


@pytest.mark.parametrize("model", ["flexible", "rigid"])
def test_biaxial_holds_the_lateral_pressure(block, model):
    """Lateral faces under p = 10 MPa (edge pressure on flexible cells, the equivalent force and
    moment on rigid cells): after the isotropic phase the axial reaction equals p, and during the
    axial loading the pressure applied on the current faces stays p within 1 % and (flexible) the
    mean horizontal stress of the mesh, a quasi-static measure, equals -p within 2 % (measured: 0.7 %
    right after the isotropic phase; 4.5 % at q = 44 MPa with the default rate, 2 % at 1/4 of it:
    the rest is inertia)."""
    p = 10e6
    mat = vgcm.material(**vgcm.TABLE1[f"{'rigid' if model == 'rigid' else 'flexible'}-brittle"])
    scene = vgcm.build(block, mat, model=model)
    r = protocols.compression(
        scene,
        confinement=p,
        load=loading.Loading(
            progress=0, max_strain=1e-3, iso_steps=1000, rate=1e-7, ramp_steps=200, control="constant"
        ),
    )
    c = r.curves
    assert r.extra["iso_steps"] >= 1000
    assert c["sigma_a"][0] == pytest.approx(p, rel=0.02)  # start of the axial phase: isotropic state
    assert np.all(np.abs(c["sigma_l"] / p - 1) < 0.01)
    assert c["q"].max() > 2 * p  # the axial load really grew meanwhile
    if model == "flexible":
        sxx = macro.mean_triangle_stress(block)[0]
        assert -sxx == pytest.approx(p, rel=0.02)


def test_tension_breaks_in_tension(block):
    mat = vgcm.material()
    scene = vgcm.build(block, mat, model="flexible")
    r = protocols.compression(
        scene,
        tension=True,
        load=loading.Loading(progress=0, max_strain=5e-3, rate=1e-7, ramp_steps=200, control="constant"),
    )
    c = r.curves
    s = -c["sigma_a"]
    assert r.stop.startswith(("load below", "strain 1.5 x"))  # a post-peak rule, not the strain limit
    assert s[-1] < 0.95 * s.max()
    assert 0 < s.max() < 13.7e6  # below the contact tensile strength
    assert c["cracks_tensile"][-1] > 10 * max(1, c["cracks_shear"][-1])


def _flamant_sxx(x, y, P, D, t):
    """Horizontal stress (tension > 0) of a disc under two diametral point loads P (plane stress)."""
    R = D / 2
    r1, r2 = x * x + (R - y) ** 2, x * x + (R + y) ** 2
    return -2 * P / (math.pi * t) * (x * x * (R - y) / r1**2 + x * x * (R + y) / r2**2 - 1 / D)


def test_elastic_brazilian_centre_stress(disc):
    """Unbreakable contacts (Table-1 stiffness; stiffer contacts make the scaled masses heavier and
    the settling slower, measured: 10x stiffer still oscillates by 40 % after 4000 steps): the
    horizontal stress in the disc centre (mesh average over r <= D/10) matches the analytic
    point-load solution averaged over the same region (itself 0.96 x 2P/(pi D t)) within 5 %."""
    mat = vgcm.material(**UNBREAKABLE)
    scene = vgcm.build(disc, mat, model="flexible")
    plat = boundary.add_platens(scene)
    r = protocols.brazilian(scene, loading.Loading(progress=0, max_strain=2e-4, rate=5e-8, ramp_steps=500))
    from yade.wrapper import Omega

    O = Omega()
    O.bodies[plat[0]].state.vel = (0, 0, 0)  # hold, let it settle
    O.run(4000, True)
    P = 0.5 * (O.forces.f(plat[0])[1] - O.forces.f(plat[1])[1])
    D, t = r.extra["diameter"], mat.thickness
    assert P > 0 and r.curves["P"].max() > 0
    assert O.forces.f(plat[0])[1] == pytest.approx(-O.forces.f(plat[1])[1], rel=0.02)  # settled
    centre = disc.outline.mean(axis=0)
    rho = D / 10
    sxx = macro.mean_triangle_stress(disc, centre, rho)[0]
    g = np.linspace(-rho, rho, 401)
    X, Y = np.meshgrid(g, g)
    inside = X**2 + Y**2 <= rho**2
    analytic = _flamant_sxx(X[inside], Y[inside], P, D, t).mean()
    assert analytic == pytest.approx(2 * P / (math.pi * D * t), rel=0.05)
    assert sxx == pytest.approx(analytic, rel=0.05)
    assert sxx > 0  # tension


@pytest.mark.parametrize("law", ["frictional", "material"])
def test_platen_contacts_are_one_point_bonded_by_the_law(disc, law):
    """One point each, as the disc flattens more of them; bonded with the material's law (the default), cohesionless
    with the frictional one."""
    mat = vgcm.material()
    scene = vgcm.build(disc, mat, model="flexible")
    plat = boundary.add_platens(scene, law=law)
    from yade.wrapper import Omega

    O = Omega()
    O.bodies[plat[0]].state.vel = (0, -1e-6, 0)
    O.run(400, True)
    on = [I for I in O.interactions if I.isReal and (I.id1 in plat or I.id2 in plat)]
    assert len(on) >= 2
    for I in on:
        assert len(I.geom.points) == 1 and I.phys.cohesive == (law == "material") and not I.geom.laguerre
    # more contacts as the disc flattens
    n0 = len(on)
    O.run(2000, True)
    assert len([I for I in O.interactions if I.isReal and (I.id1 in plat or I.id2 in plat)]) > n0
