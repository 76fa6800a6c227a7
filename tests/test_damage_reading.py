# SPDX-License-Identifier: GPL-2.0-or-later
"""The two readings of the bilinear damage (VgcmMat.damage, formulation §4) at one local point.

Notation (one point of area A): k = k_s = eta K_n A, C = tau A, u_e,s = C/k, u_f,s = L = 2 G_f,s/tau,
F_n,max = sigma_n,t A, u_e,n = sigma_n,t/K_n, u_f,n = 2 G_f,n/sigma_n,t.  'plastic': D = u_p/u_f from the
irreversible displacement u_p; 'current': D from the current total displacement U, between the onset
u_e (shear: at the current F^N, (C + mu F^N)/k) and u_f."""

import numpy as np
import pytest

import vgcm

A = 1e-4  # contact area of the point [m^2]
READINGS = ("plastic", "current")


def path(mat, dxn, dxs):
    from yade.wrapper import VgcmPointLaw

    r = VgcmPointLaw.path(mat, A, list(map(float, dxn)), list(map(float, dxs)))
    return {k: np.array(v) for k, v in r.items()}


def ramp(total, n):
    return np.full(n, total / n)


def bilinear(damage, **kw):
    return vgcm.material(**dict(vgcm.TABLE1["flexible-bilinear"], damage=damage, **kw))


@pytest.mark.parametrize("damage", READINGS)
def test_elastic_energy_fracture_energy_is_the_brittle_law_exactly(damage):
    """G_f = the elastic energy at the peak (u_f = u_e) gives the brittle law bit for bit, in tension, in
    shear under compression and under tension (where the onset (C + mu F^N)/k_s of the 'current' reading
    lies below u_f,s = C/k_s: the point still breaks at its peak), and on a random path."""
    b = vgcm.material(**vgcm.TABLE1["flexible-bilinear"])
    brittle = vgcm.material(kn=b.kn, eta=b.eta, mu=b.mu, sigma_t=b.sigmaT, tau=b.tau)
    lim = vgcm.material(
        kn=b.kn,
        eta=b.eta,
        mu=b.mu,
        sigma_t=b.sigmaT,
        tau=b.tau,
        law="bilinear",
        damage=damage,
        gfn=brittle.elasticEnergyTension,
        gfs=brittle.elasticEnergyShear,
    )
    ue, use = b.sigmaT / b.kn, b.tau / (b.eta * b.kn)
    n = 3000
    rng = np.random.default_rng(4)
    paths = [
        (ramp(2 * ue, n), np.zeros(n)),  # tension
        (np.r_[ramp(-0.5 * ue, 10), np.zeros(n)], np.r_[np.zeros(10), ramp(3 * use, n)]),  # shear, compression
        (np.r_[ramp(0.5 * ue, 10), np.zeros(n)], np.r_[np.zeros(10), ramp(-3 * use, n)]),  # shear, tension
        (rng.normal(0, 0.02 * ue, n), rng.normal(0.001 * use, 0.02 * use, n)),  # random
    ]
    for dxn, dxs in paths:
        rb, rl = path(brittle, dxn, dxs), path(lim, dxn, dxs)
        assert rb["broken"][-1]
        for key in rb:
            np.testing.assert_array_equal(rl[key], rb[key], err_msg=key)


@pytest.mark.parametrize("damage", READINGS)
@pytest.mark.parametrize("preset", ["flexible-bilinear", "rigid-bilinear"])
def test_monotonic_paths_dissipate_gf_times_area(damage, preset):
    """Monotonic opening to beyond u_f,n, and monotonic slip at F^N = 0 to beyond u_f,s: the work of
    softening is G_f A, the envelope falls linearly from the peak at u_e to 0 at u_f (total displacement)."""
    m = vgcm.material(**dict(vgcm.TABLE1[preset], damage=damage))
    n = 20000
    for gf, sigma, k, normal in ((m.gfn, m.sigmaT, m.kn, True), (m.gfs, m.tau, m.eta * m.kn, False)):
        uf, ue = 2 * gf / sigma, sigma / k
        d = ramp(1.2 * uf, n)
        r = path(m, d if normal else np.zeros(n), np.zeros(n) if normal else d)
        f = -r["fn"] if normal else -r["fs"]
        assert f.max() == pytest.approx(sigma * A, rel=1e-3)
        assert r["broken"][-1] and r["crack"][-1] == 0 and (r["crack"] != 0).sum() == 1
        assert r["dissipatedDamage"][-1] == pytest.approx(gf * A, rel=1e-6)
        assert r["dissipatedFriction"][-1] == 0
        u = np.cumsum(d)
        on = (u > ue * 1.01) & (u < 0.99 * uf)
        np.testing.assert_allclose(f[on], sigma * A * (uf - u[on]) / (uf - ue), rtol=1e-9)


def test_readings_agree_in_tension_unloading_included():
    """Pure opening, closing into compression and reopening: both readings unload and reload elastically
    with k_n (the damage lowers the strength, not the spring), so their forces agree to rounding."""
    uf = 2 * bilinear("plastic").gfn / bilinear("plastic").sigmaT
    n = 4000
    dxn = np.r_[ramp(0.5 * uf, n), ramp(-0.6 * uf, n), ramp(1.2 * uf, 2 * n)]
    rp, rc = (path(bilinear(d), dxn, np.zeros_like(dxn)) for d in READINGS)
    np.testing.assert_allclose(rc["fn"], rp["fn"], rtol=1e-9, atol=1e-9 * bilinear("plastic").sigmaT * A)
    np.testing.assert_allclose(rc["damage"], rp["damage"], atol=1e-9)
    assert np.all(np.diff(rc["damage"]) >= 0)
    assert np.ptp(rc["damage"][n : 2 * n]) == 0  # closing does not damage
    assert rc["dissipatedDamage"][-1] == pytest.approx(rp["dissipatedDamage"][-1], rel=1e-6)


def test_readings_differ_when_the_normal_force_changes():
    """Slip at F^N = 0 to U_1, compress to F^N = P at fixed slip, slip on to U_2.  With a = C/k,
    b = mu P/k, L = u_f,s:

    1. at F^N = 0 both readings give D_0 = (U_1 - a)/(L - a), F^S = C (1 - D_0): on the branch
       U = F/k + u_p with F = C (1 - D) and, 'plastic', u_p = D L, so U = a + D (L - a); 'current',
       D = (U - a)/(L - a) by definition.
    2. the compression changes no shear force (the strength rises by mu P, F^S stays elastic), and no
       damage: 'current' evaluates its ramp with the raised onset a + b, (U_1 - a - b)/(L - a - b) < D_0
       for U_1 < L, and damage never decreases.
    3. on the branch under P at U_2, F^S = C (1 - D) + mu P with
       'plastic':  U = (C (1 - D) + mu P)/k + D L  =>  D_p = (U_2 - a - b)/(L - a),
       'current':  D_c = (U_2 - a - b)/(L - a - b)  (onset a + b, same u_f,s = L),
       so F^S_p - F^S_c = C (D_c - D_p) = C b (U_2 - a - b) / ((L - a)(L - a - b)).
       On the way there, 'plastic' reloads elastically to its strength C (1 - D_0) + mu P (reached at
       U_1 + b), while the 'current' ramp (U - a - b)/(L - a - b) passes D_0 before U_1 + b: its strength
       falls while the spring reloads, and they meet at F = C (1 - D_0) + k (U_m - U_1), from
       C (1 - D_0) + k (U - U_1) = C (1 - (U - a - b)/M) + mu P with M = L - a - b:
       U_m = (C D_0 + mu P + k U_1 + C (a + b)/M) / (k + C/M) -- a lower reload peak."""
    mp, mc = bilinear("plastic"), bilinear("current")
    k, C, mu = mp.eta * mp.kn * A, mp.tau * A, mp.mu
    a, L = C / k, 2 * mp.gfs / mp.tau
    b = 0.2 * (L - a)
    P = b * k / mu  # compression [N]
    U1, U2 = a + 0.3 * (L - a), a + b + 0.6 * (L - a - b)
    n1, n2, n3 = 6000, 10, 40000
    dxn = np.r_[np.zeros(n1), ramp(-P / (mp.kn * A), n2), np.zeros(n3)]
    dxs = -np.r_[ramp(U1, n1), np.zeros(n2), ramp(U2 - U1, n3)]  # F^S = -k_s sum(dxs) > 0
    rp, rc = path(mp, dxn, dxs), path(mc, dxn, dxs)
    D0 = (U1 - a) / (L - a)
    for r in (rp, rc):  # 1. and 2.
        assert r["fs"][n1 - 1] == pytest.approx(C * (1 - D0), rel=1e-9)
        assert r["damage"][n1 - 1] == pytest.approx(D0, rel=1e-9)
        assert r["fn"][n1 + n2 - 1] == pytest.approx(P, rel=1e-12)
        assert r["fs"][n1 + n2 - 1] == r["fs"][n1 - 1] and r["damage"][n1 + n2 - 1] == r["damage"][n1 - 1]
    Dp, Dc = (U2 - a - b) / (L - a), (U2 - a - b) / (L - a - b)  # 3.
    assert rp["damage"][-1] == pytest.approx(Dp, rel=1e-9)
    assert rc["damage"][-1] == pytest.approx(Dc, rel=1e-9)
    assert rp["fs"][-1] == pytest.approx(C * (1 - Dp) + mu * P, rel=1e-9)
    assert rc["fs"][-1] == pytest.approx(C * (1 - Dc) + mu * P, rel=1e-9)
    assert rp["fs"][-1] - rc["fs"][-1] == pytest.approx(C * b * (U2 - a - b) / ((L - a) * (L - a - b)), rel=1e-6)
    M = L - a - b
    Um = (C * D0 + mu * P + k * U1 + C * (a + b) / M) / (k + C / M)
    step = (U2 - U1) / n3
    assert rp["fs"][n1 + n2 :].max() == pytest.approx(C * (1 - D0) + mu * P, abs=C / (L - a) * step)  # within a step
    assert rc["fs"][n1 + n2 :].max() == pytest.approx(C * (1 - D0) + k * (Um - U1), abs=k * step)
    assert rc["fs"][n1 + n2 :].max() < rp["fs"][n1 + n2 :].max() - 0.01 * C


@pytest.mark.parametrize("damage", READINGS)
def test_cohesive_work_at_constant_compression(damage):
    """Compress to P, then slip through full damage.  'plastic': the cohesion is lost after the slip u_p = L,
    its work is G_f,s A whatever P.  'current': the branch runs from the onset a + b to L (a = C/k, b = mu P/k),
    D = (U - a - b)/(L - a - b); on it dU = dF/k + du_p with dF = -C dD and dU = (L - a - b) dD, so
    du_p = (L - b) dD, and the cohesive work is integral C (1 - D) du_p = C (L - b)/2 = G_f,s A - C mu P/(2 k)."""
    m = bilinear(damage)
    k, C = m.eta * m.kn * A, m.tau * A
    L = 2 * m.gfs / m.tau
    b = 0.2 * L
    P = b * k / m.mu
    n = 40000
    r = path(m, np.r_[-P / (m.kn * A), np.zeros(n)], np.r_[0.0, ramp(-1.3 * (L + b), n)])
    assert r["broken"][-1] and r["fn"][-1] == pytest.approx(P, rel=1e-12)
    expected = m.gfs * A if damage == "plastic" else m.gfs * A - C * m.mu * P / (2 * k)
    assert r["dissipatedDamage"][-1] == pytest.approx(expected, rel=1e-6)


def test_bad_damage_is_refused_naming_the_parameter():
    from yade.wrapper import VgcmMat, VgcmPointLaw

    with pytest.raises(ValueError, match="damage must be 'plastic' or 'current'"):
        vgcm.material(**dict(vgcm.TABLE1["flexible-bilinear"], damage="total"))
    m = VgcmMat(law="bilinear", gfn=66.1, gfs=2078.7, damage="Current")
    with pytest.raises(ValueError, match=r"VgcmMat\.damage must be 'plastic' or 'current', got 'Current'"):
        m.validate()
    with pytest.raises(ValueError, match=r"VgcmMat\.damage"):
        VgcmPointLaw.path(m, A, [0.0], [0.0])
    from vgcm import config

    p = dict(config.PARAMETERS, law="bilinear", damage="currant")
    with pytest.raises(ValueError, match="damage must be"):
        config.make_material(p)


def test_brittle_law_ignores_the_reading():
    dxn, dxs = np.r_[ramp(-1e-6, 10), ramp(1e-6, 2000)], np.r_[np.zeros(10), ramp(3e-5, 2000)]
    rp, rc = (path(vgcm.material(damage=d), dxn, dxs) for d in READINGS)
    for key in rp:
        np.testing.assert_array_equal(rc[key], rp[key])


def test_contact_keeps_the_current_displacements():
    """A rigid pair pulled apart with damage='current': the contact stores U_n per point, and full separation
    dissipates G_f,n A (A = H t, the Laguerre edge times the thickness)."""
    from yade.wrapper import Omega

    W, H, T = 0.01, 0.01, 0.08
    asm = vgcm.from_circles(
        [[0.005, 0.005], [0.015, 0.005]], [0.0055, 0.0055], [(0, 0), (2 * W, 0), (2 * W, H), (0, H)], thickness=T
    )
    mat = vgcm.material(**dict(vgcm.TABLE1["rigid-bilinear"], damage="current"))
    O = Omega()
    scene = vgcm.build(asm, mat, model="rigid", new_contacts=False)
    O.bodies[0].dynamic = O.bodies[1].dynamic = False
    uf = 2 * mat.gfn / mat.sigmaT
    rate = 1.5 * uf / 6000
    O.bodies[1].state.vel = (rate, 0, 0)
    O.run(3000, True)
    phys = O.interactions[0, 1].phys
    assert phys.currentDamage and len(phys.un) == len(phys.kn) and len(phys.us) == len(phys.kn)
    np.testing.assert_allclose(phys.un, 3000 * rate, rtol=1e-6)  # every point opens with the body
    O.run(3000, True)
    assert all(phys.broken)
    assert scene.law.dissipatedDamage == pytest.approx(mat.gfn * H * T, rel=1e-3)


def test_default_reading_is_the_sources_current_displacements():
    """formulation §4: 'current' is the default of the attribute and of vgcm.material, and it reaches the contacts."""
    from yade.wrapper import Omega, VgcmMat

    assert VgcmMat().damage == "current"
    mat = vgcm.material(**vgcm.TABLE1["rigid-bilinear"])
    assert mat.damage == "current"
    asm = vgcm.from_circles(
        [[0.005, 0.005], [0.015, 0.005]], [0.0055, 0.0055], [(0, 0), (0.02, 0), (0.02, 0.01), (0, 0.01)], thickness=0.08
    )
    vgcm.build(asm, mat, model="rigid", new_contacts=False)
    Omega().run(1, True)
    assert Omega().interactions[0, 1].phys.currentDamage
