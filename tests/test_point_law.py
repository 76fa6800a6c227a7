# SPDX-License-Identifier: GPL-2.0-or-later
"""The contact law at one local point (formulation §4), against its analytic values."""

import numpy as np
import pytest

import vgcm

A = 1e-4  # contact area of the point [m^2]


def path(mat, dxn, dxs):
    from yade.wrapper import VgcmPointLaw

    r = VgcmPointLaw.path(mat, A, list(map(float, dxn)), list(map(float, dxs)))
    return {k: np.array(v) for k, v in r.items()}


def ramp(total, n):
    return np.full(n, total / n)


def test_brittle_tension_peak_then_nothing():
    m = vgcm.material()
    up = m.sigmaT / m.kn  # opening at the peak
    r = path(m, ramp(2 * up, 2000), np.zeros(2000))
    assert (-r["fn"]).max() == pytest.approx(m.sigmaT * A, rel=1e-3)  # F_n,max = sigma_t A (F29)
    k = np.argmax(r["broken"])
    assert r["crack"][k] == 1 and (r["crack"] != 0).sum() == 1  # one tensile crack
    assert np.all(r["fn"][k:] == 0)
    # slope before the peak: k_n = K_n A
    assert -r["fn"][9] / (10 * up / 1000) == pytest.approx(m.kn * A, rel=1e-12)


@pytest.mark.parametrize("preset", ["flexible-bilinear", "rigid-bilinear"])
def test_bilinear_tension_dissipates_gfn_times_area(preset):
    m = vgcm.material(**vgcm.TABLE1[preset])
    uf = 2 * m.gfn / m.sigmaT
    r = path(m, ramp(1.2 * uf, 20000), np.zeros(20000))
    assert (-r["fn"]).max() == pytest.approx(m.sigmaT * A, rel=1e-3)
    assert r["broken"][-1]
    assert r["dissipatedDamage"][-1] == pytest.approx(m.gfn * A, rel=2e-2)
    # softening: strength falls linearly with the opening, to zero at u_f
    u = np.cumsum(ramp(1.2 * uf, 20000))
    mid = np.argmin(np.abs(u - 0.5 * uf))
    up = m.sigmaT / m.kn
    assert -r["fn"][mid] == pytest.approx(m.sigmaT * A * (uf - u[mid]) / (uf - up), rel=1e-3)


def test_bilinear_unload_reload_dissipates_nothing_extra():
    m = vgcm.material(**vgcm.TABLE1["flexible-bilinear"])
    uf = 2 * m.gfn / m.sigmaT
    n = 4000
    dxn = np.r_[ramp(0.5 * uf, n), ramp(-0.3 * uf, n), ramp(1.0 * uf, 2 * n)]
    r = path(m, dxn, np.zeros_like(dxn))
    assert np.all(np.diff(r["damage"]) >= 0)  # damage never decreases
    assert np.ptp(r["damage"][n : 2 * n]) == 0  # closing does not damage
    assert r["dissipatedDamage"][-1] == pytest.approx(m.gfn * A, rel=2e-2)


def test_shear_peak_is_cohesion_plus_friction_then_friction():
    m = vgcm.material()
    fn = 2e3  # N, compression
    n0, n1 = 1000, 20000
    dxn = np.r_[ramp(-fn / (m.kn * A), n0), np.zeros(n1)]
    us = 3 * (m.tau * A + m.mu * fn) / (m.eta * m.kn * A)
    dxs = np.r_[np.zeros(n0), ramp(us, n1)]
    r = path(m, dxn, dxs)
    assert r["fn"][n0] == pytest.approx(fn, rel=1e-12)
    assert np.abs(r["fs"]).max() == pytest.approx(m.tau * A + m.mu * fn, rel=1e-2)  # (F30)
    k = np.argmax(r["broken"])
    assert r["crack"][k] == 2  # shear crack (compression)
    np.testing.assert_allclose(np.abs(r["fs"][k + 1 :]), m.mu * fn, rtol=1e-12)  # pure friction
    assert r["dissipatedFriction"][-1] > 0


def test_bilinear_shear_dissipates_gfs_times_area():
    m = vgcm.material(**vgcm.TABLE1["flexible-bilinear"])
    usf = 2 * m.gfs / m.tau
    r = path(m, np.zeros(20000), ramp(1.2 * usf, 20000))
    assert np.abs(r["fs"]).max() == pytest.approx(m.tau * A, rel=1e-3)
    assert r["broken"][-1]
    assert r["dissipatedDamage"][-1] == pytest.approx(m.gfs * A, rel=2e-2)


def test_brittle_is_the_elastic_energy_limit_of_bilinear():
    base = vgcm.material()
    lim = vgcm.material(law="bilinear", gfn=base.elasticEnergyTension, gfs=base.elasticEnergyShear)
    up = base.sigmaT / base.kn
    dxn = ramp(2 * up, 2000)
    rb, rl = path(base, dxn, 0 * dxn), path(lim, dxn, 0 * dxn)
    np.testing.assert_allclose(rl["fn"], rb["fn"], rtol=1e-12, atol=0)
    # the energy released at the break is G_f A with G_f = sigma^2 / (2 K_n)
    assert rl["dissipatedDamage"][-1] == pytest.approx(base.elasticEnergyTension * A, rel=1e-2)


def test_tension_lowers_shear_strength_mohr_coulomb():
    m = vgcm.material()
    ft = 0.5 * m.sigmaT * A  # tension below the cut-off
    n0, n1 = 1000, 20000
    dxn = np.r_[ramp(ft / (m.kn * A), n0), np.zeros(n1)]
    dxs = np.r_[np.zeros(n0), ramp(3 * m.tau * A / (m.eta * m.kn * A), n1)]
    r = path(m, dxn, dxs)
    assert np.abs(r["fs"]).max() == pytest.approx(m.tau * A - m.mu * ft, rel=1e-2)
    assert r["crack"][np.argmax(r["broken"])] == 1  # tension/shear: tensile crack


@pytest.mark.parametrize("law", ["brittle", "bilinear"])
def test_open_crack_must_close_before_it_pushes(law):
    """After breaking in tension and opening to a gap G, closing by G/2 gives no force; closing
    by G + e gives compression k_n e (the local overlap is tracked, F16), never tension."""
    kw = dict(law="bilinear", gfn=66.1, gfs=2078.7, sigma_t=11.5e6, tau=33.25e6, mu=0.5) if law == "bilinear" else {}
    m = vgcm.material(**kw)
    k = m.kn * A
    uf = 2 * m.gfn / m.sigmaT if law == "bilinear" else m.sigmaT / m.kn
    n = 1000
    opening = np.concatenate([ramp(1.5 * uf, n), ramp(5 * uf, n)])
    G = path(m, opening, np.zeros_like(opening))["gap"][-1]
    assert G > 5 * uf  # the opening beyond the break
    e = 0.1 * uf
    dxn = np.concatenate([opening, ramp(-G / 2, n), ramp(-(G / 2 + e), n)])
    r = path(m, dxn, np.zeros_like(dxn))
    assert r["broken"][2 * n - 1] and np.all(r["fn"][n:] >= 0)  # no tension once broken
    assert np.all(r["fn"][n : 3 * n] == 0)  # open, then half-closed: free
    assert r["gap"][3 * n - 1] == pytest.approx(G / 2, rel=1e-9)
    assert r["fn"][-1] == pytest.approx(k * e, rel=1e-6)
