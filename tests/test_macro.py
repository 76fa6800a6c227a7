# SPDX-License-Identifier: GPL-2.0-or-later
"""Macro-property extraction (vgcm.macro) and the script parameters (vgcm.config), without a run; the rate table of
the studies (studies.tables)."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from vgcm import config, lab, loading, macro
from vgcm.loading import Loading

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the studies package


def test_mohr_coulomb_recovers_c_and_phi_from_synthetic_peaks():
    c, phi = 23.5e6, 41.0
    s3 = np.array([0, 5e6, 10e6, 20e6, 30e6])
    s1 = macro.mohr_coulomb_sigma1(s3, c, phi)
    fit = macro.mohr_coulomb(s3, s1)
    assert fit["c"] == pytest.approx(c, rel=1e-12)
    assert fit["phi_deg"] == pytest.approx(phi, rel=1e-12)
    # the uniaxial strength of that envelope: 2 c cos(phi) / (1 - sin(phi))
    p = math.radians(phi)
    assert fit["intercept"] == pytest.approx(2 * c * math.cos(p) / (1 - math.sin(p)), rel=1e-12)
    assert fit["rms"] < 1e-6 * c


def test_hoek_brown_recovers_m_with_sigma_c_fixed():
    sc, m = 150e6, 17.3
    s3 = np.array([0, 5e6, 10e6, 20e6, 30e6])
    s1 = macro.hoek_brown_sigma1(s3, sc, m)
    fit = macro.hoek_brown(s3, s1, sc)
    assert fit["hb_m"] == pytest.approx(m, rel=1e-6)
    assert fit["rms"] < 1e-3


def test_mohr_coulomb_needs_two_confinements():
    with pytest.raises(ValueError, match="two or more"):
        macro.mohr_coulomb([0, 0], [1e8, 1.1e8])


def test_elastic_moduli_regression_range():
    # a bilinear curve: slope 30 GPa up to 60 % of the peak, then softer; nu = 0.2 on the first branch
    e = np.linspace(0, 5e-3, 501)
    s = np.where(e < 2e-3, 30e9 * e, 60e6 + 10e9 * (e - 2e-3))
    peak = s.max()
    assert peak == pytest.approx(90e6)
    el = -0.2 * e
    E, nu = macro.elastic_moduli(e, s, el, lo=0.1, hi=0.5)  # 9-45 MPa: the first branch only
    assert E == pytest.approx(30e9, rel=1e-9)
    assert nu == pytest.approx(0.2, rel=1e-9)
    E2, _ = macro.elastic_moduli(e, s, el, lo=0.7, hi=0.9)  # the second branch
    assert E2 == pytest.approx(10e9, rel=1e-9)
    with pytest.raises(ValueError, match="samples"):
        macro.elastic_moduli(e[:3], s[:3])


def test_brazilian_strength_formula():
    """sigma_t,ind = 2 P / (pi D t): 100 kN on an 80 mm disc 80 mm thick is 9.947 MPa (the Brazilian test's
    sigma_t column is this function of its P column)."""
    assert macro.brazilian_strength(1e5, 0.08, 0.08) == pytest.approx(9.947183943e6, rel=1e-9)
    assert macro.brazilian_strength(2e5, 0.08, 0.08) == 2 * macro.brazilian_strength(1e5, 0.08, 0.08)


def test_loading_input_is_checked():
    for kw, name in (
        (dict(rate=0), "rate"),
        (dict(stop_fraction=1.0), "stop_fraction"),
        (dict(max_strain=-1), "max_strain"),
        (dict(sample_every=0), "sample_every"),
        (dict(ramp_steps=0), "ramp_steps"),
        (dict(iso_tolerance=2), "iso_tolerance"),
        (dict(rate=float("nan")), "rate"),
    ):
        with pytest.raises(ValueError, match=name):
            Loading(**kw)


def test_table1_selection_by_model_and_law():
    base = dict(config.PARAMETERS)
    for model, law, kn, mu in (
        ("flexible", "brittle", 211.56e11, 0.40),
        ("rigid", "bilinear", 109.83e11, 0.50),
        ("pcm-rigid", "brittle", 109.83e11, 0.40),
        ("pcm-flexible", "bilinear", 211.56e11, 0.50),
    ):
        m, kw = config.make_material(dict(base, model=model, law=law))
        assert m.kn == pytest.approx(kn, rel=1e-12)
        assert m.mu == mu
        assert m.law == law
        assert (m.gfn == 66.1) == (law == "bilinear")
    m, _ = config.make_material(dict(base, model="rigid", law="brittle", kn=5e12, fe_poisson=0.35))
    assert (m.kn, m.fePoisson, m.tau) == (5e12, 0.35, 48.8e6)
    with pytest.raises(ValueError, match="model"):
        config.make_material(dict(base, model="elastic"))
    with pytest.raises(ValueError, match="gfn"):
        config.make_material(dict(base, law="brittle", gfn=10.0))


def test_script_arguments():
    p = config.parameters("biaxial", ["model=rigid", "confinement=5e6", "OUT=runs/x", "plots=False"])
    assert (p["model"], p["confinement"], p["OUT"], p["plots"]) == ("rigid", 5e6, "runs/x", False)
    with pytest.raises(ValueError, match="unknown parameter 'confinment'"):
        config.parameters("biaxial", ["confinment=5e6"])
    with pytest.raises(ValueError, match="key=value"):
        config.parameters("uniaxial", ["rigid"])


def test_peak_is_the_first_maximum_followed_by_a_drop():
    # a Brazilian-like curve: rise to 10, drop to 8.5 (splitting), then compaction to 14
    e = np.linspace(0, 3, 301)
    load = np.interp(e, [0, 1, 1.2, 3], [0, 10, 8.5, 14])
    assert macro.peak(e, load) == (pytest.approx(10), pytest.approx(1))
    # no drop larger than 5 %: the largest value
    wobble = np.interp(e, [0, 1, 1.2, 3], [0, 10, 9.6, 14])
    assert macro.peak(e, wobble)[0] == pytest.approx(14)
    assert macro.peak(e, wobble, drop=0.03)[0] == pytest.approx(10)


def test_no_peak_during_the_start_up():
    """A start-up wobble (here in the first 50 samples, the velocity ramp) is no peak."""
    e = np.linspace(0, 1, 501)
    load = 100 * e
    load[20:30] = 0.5 * load[20:30]  # a dip early on
    assert macro.peak(e, load, skip=5)[0] == pytest.approx(load[19])
    assert macro.peak(e, load, skip=50)[0] == pytest.approx(100)
    assert loading.peak_skip(Loading(ramp_steps=1000, sample_every=20)) == 50
    assert loading.peak_skip(Loading(ramp_steps=10, sample_every=20)) == 5


def test_script_parameters_are_checked_before_any_work():
    base = dict(config.PARAMETERS, **lab.TESTS["envelope"].parameters)
    for key, bad in (
        ("modulus_range", (0.5, 0.2)),
        ("modulus_range", 0.3),
        ("confinements", (0,)),
        ("confinements", (0, -5e6)),
        ("rate", -1.0),
    ):
        with pytest.raises(ValueError, match=key):
            config.check(dict(base, **{key: bad}))
    config.check(base)


def test_rate_table_means_changes_and_seed_one():
    """studies.tables.rate_table: per rate the mean and sample std over seeds, the change of the mean from
    the next faster rate, and seed 1's own change; the strength key follows the test."""
    from studies import tables

    R = 6.25e-7
    runs = []
    for rate, vals in ((R / 64, (100e6, 110e6, 120e6)), (R / 128, (99e6, 108e6, 117e6))):
        for seed, v in zip((1, 2, 3), vals):
            runs.append(dict(test="uniaxial", peak_stress=v, steps=1000 * seed, params=dict(rate=rate, seed=seed)))
    runs.append(
        dict(
            test="brazilian", tensile_strength_indirect=8e6, peak_stress=1.0, steps=10, params=dict(rate=R / 64, seed=1)
        )
    )
    rows = [r.split("|")[1:-1] for r in tables.rate_table(runs).splitlines()[2:]]
    rows = [[c.strip() for c in r] for r in rows]
    assert rows[0][:4] == ["brazilian", "1/64", "1", "8.00"]  # sigma_t,ind, not peak_stress
    assert rows[1][:6] == ["uniaxial", "1/64", "3", "110.00", "10.00", ""]
    assert rows[2][:8] == ["uniaxial", "1/128", "3", "108.00", "9.00", "-1.8 %", "99.00", "-1.0 %"]
    assert rows[2][8] == "2000"  # mean steps over the seeds


def test_rate_table_groups_by_model_and_law_when_they_vary():
    """Two models (the law from the material record): one row group per (model, law, test), the change per model."""
    from studies import tables

    R = 6.25e-7
    runs = [
        dict(
            test="tension",
            tensile_strength_direct=v,
            steps=1,
            material=dict(law="bilinear"),
            params=dict(model=m, rate=r, seed=1),
        )
        for m, r, v in (
            ("rigid", R / 64, 10e6),
            ("rigid", R / 128, 9.9e6),
            ("flexible", R / 64, 11e6),
            ("flexible", R / 128, 11.22e6),
        )
    ]
    rows = [[c.strip() for c in r.split("|")[1:-1]] for r in tables.rate_table(runs).splitlines()[2:]]
    assert [r[0] for r in rows] == ["flexible bilinear tension"] * 2 + ["rigid bilinear tension"] * 2
    assert rows[1][7] == "+2.0 %" and rows[3][7] == "-1.0 %"


def test_post_peak_ratio_of_a_piecewise_linear_curve():
    """Peak 10 at strain 1, then down 30 per unit strain: 7 at 1.1, 5 at 1 + 1/6."""
    e = np.linspace(0, 2, 201)
    load = np.interp(e, [0, 1, 1.2, 2], [0, 10, 4, 4])
    assert macro.post_peak_ratio(e, load) == pytest.approx(0.1, rel=1e-9)
    assert macro.post_peak_ratio(e, load, fraction=0.5) == pytest.approx(1 / 6, rel=1e-9)
    # between samples: the crossing is interpolated (samples at 1.05 and 1.15, crossing at 1.1)
    coarse = np.array([0, 0.2, 0.4, 0.6, 0.8, 1.0, 1.05, 1.15, 1.3])
    assert macro.post_peak_ratio(coarse, np.interp(coarse, [0, 1, 1.2, 2], [0, 10, 4, 4])) == pytest.approx(
        0.1, rel=1e-9
    )
    # tension: the strain's sign does not matter
    assert macro.post_peak_ratio(-e, load) == pytest.approx(0.1, rel=1e-9)


def test_post_peak_ratio_none_when_the_load_stays_up_or_never_peaks():
    e = np.linspace(0, 2, 201)
    plateau = np.interp(e, [0, 1, 1.1, 2], [0, 10, 8, 8])  # a confirmed peak, never below 7
    assert macro.post_peak_ratio(e, plateau) is None
    assert macro.post_peak_ratio(e, plateau, fraction=0.85) == pytest.approx(0.075, rel=1e-9)
    assert macro.post_peak_ratio(e, 10 * e) is None  # no peak
    with pytest.raises(ValueError, match="fraction"):
        macro.post_peak_ratio(e, plateau, fraction=1.0)
    with pytest.raises(ValueError, match="strain at the peak"):
        macro.post_peak_ratio(np.zeros(20), np.r_[np.arange(10.0), np.zeros(10)], skip=0)


def test_post_peak_ratio_follows_the_first_peak_rule():
    """A Brazilian-like curve: 10 at 1, a 15 % dip (splitting), compaction to 14 at 2, then down to 5 at 2.5."""
    e = np.linspace(0, 3, 301)
    load = np.interp(e, [0, 1, 1.2, 2, 2.5], [0, 10, 8.5, 14, 5])
    # the first peak (10 at 1): the load first falls below 7 on the last branch, at 2 + 7/18
    assert macro.post_peak_ratio(e, load) == pytest.approx(1 + 7 / 18, rel=1e-9)
    # a 20 % drop rule ignores the dip: the peak is 14 at 2, below 9.8 at 2 + 4.2/18
    assert macro.post_peak_ratio(e, load, peak_drop=0.2) == pytest.approx((4.2 / 18) / 2, rel=1e-9)
    # a maximum during the start-up samples is no peak
    early = np.interp(e, [0, 0.02, 0.04, 1, 1.3], [0, 5, 1, 10, 1])
    assert macro.post_peak_ratio(e, early, skip=1) == pytest.approx(0.0075 / 0.02, rel=1e-9)  # 3.5 at 0.0275
    assert macro.post_peak_ratio(e, early, skip=5) == pytest.approx(0.1, rel=1e-9)
