# SPDX-License-Identifier: GPL-2.0-or-later
"""The envelope's Mohr-Coulomb fits (vgcm.macro.mohr_coulomb_fits): free intercept and anchored at the
uniaxial sigma_c, over every confinement and over `fit_range`, and the check of `fit_range`."""

import math

import numpy as np
import pytest

from vgcm import config, lab, macro

S3 = np.array([0, 5e6, 10e6, 20e6, 30e6])


def _k(phi_deg):
    s = math.sin(math.radians(phi_deg))
    return (1 + s) / (1 - s)


def test_both_fits_recover_c_and_phi_of_a_line():
    """Peaks on the Mohr-Coulomb line of (c, phi): both fits give c and phi, the anchored one with
    sigma_c = 2 c cos(phi) / (1 - sin(phi)), the line's own uniaxial strength."""
    c, phi = 23.5e6, 41.0
    s1 = macro.mohr_coulomb_sigma1(S3, c, phi)
    sc = 2 * c * math.cos(math.radians(phi)) / (1 - math.sin(math.radians(phi)))
    for fit in (macro.mohr_coulomb(S3, s1), macro.mohr_coulomb_anchored(S3, s1, sc)):
        assert fit["c"] == pytest.approx(c, rel=1e-12)
        assert fit["phi_deg"] == pytest.approx(phi, rel=1e-12)
        assert fit["k"] == pytest.approx(_k(phi), rel=1e-12)
        assert fit["intercept"] == pytest.approx(sc, rel=1e-12)
        assert fit["rms"] < 1e-6 * c
    # anchored: the intercept is sigma_c itself, and peaks at sigma_3 = 0 do not change k
    a = macro.mohr_coulomb_anchored(S3[1:], s1[1:], sc)
    assert a["intercept"] == sc and a["k"] == pytest.approx(_k(phi), rel=1e-12)


def test_anchored_fit_is_least_squares_for_k_alone():
    """Noisy peaks, sigma_c = 100 MPa: k = sum(s3 (s1 - sc)) / sum(s3^2) = (5*26 + 10*49 + 20*104) / (25 + 100 + 400)
    = 2700 / 525 = 36/7; c = sc / (2 sqrt(k)) (from sigma_c = 2 c cos(phi) / (1 - sin(phi)) and
    k = (1 + sin(phi)) / (1 - sin(phi))); residuals 0, 2/7, -17/7, 8/7 MPa, rms sqrt(357)/14 MPa."""
    s3 = np.array([0, 5, 10, 20]) * 1e6
    s1 = np.array([100, 126, 149, 204]) * 1e6
    sc = 100e6
    a = macro.mohr_coulomb_anchored(s3, s1, sc)
    assert a["k"] == pytest.approx(36 / 7, rel=1e-14)
    assert a["intercept"] == sc
    assert a["c"] == pytest.approx(sc / (2 * math.sqrt(36 / 7)), rel=1e-13)
    assert math.sin(math.radians(a["phi_deg"])) == pytest.approx(29 / 43, rel=1e-13)
    assert a["rms"] == pytest.approx(math.sqrt(357) / 14 * 1e6, rel=1e-12)
    # it is the minimum of the sum of squares over k
    sse = lambda k: np.sum((s1 - sc - k * s3) ** 2)
    assert sse(a["k"]) < min(sse(a["k"] * (1 + 1e-6)), sse(a["k"] * (1 - 1e-6)))
    # the free fit on the same peaks has its own intercept
    f = macro.mohr_coulomb(s3, s1)
    k, i = np.polyfit(s3, s1, 1)
    assert (f["k"], f["intercept"]) == (float(k), float(i)) and f["intercept"] != sc


def test_anchored_fit_refuses_bad_input():
    with pytest.raises(ValueError, match="sigma_3 > 0"):
        macro.mohr_coulomb_anchored([0, 0], [1e8, 1e8], 1e8)
    with pytest.raises(ValueError, match="sigma_c"):
        macro.mohr_coulomb_anchored([0, 5e6], [1e8, 1.3e8], 0.0)
    with pytest.raises(ValueError, match="k = "):
        macro.mohr_coulomb_anchored([0, 5e6], [1e8, 1.04e8], 1e8)


def test_convex_envelope_phi_depends_on_the_range():
    """A convex envelope, slope 5 up to 10 MPa and 8 from 10 to 30 MPa: over 0-10 MPa both fits give
    phi of k = 5; over 10-30 MPa the free fit gives phi of k = 8 (and an intercept below sigma_c); over
    every confinement both lie between, the free fit (k = 4130/580, intercept sigma_c - 9.6 MPa) steeper than
    the anchored one (k = 9525/1425: its intercept kept at sigma_c)."""
    sc = 130e6
    s1 = np.where(S3 <= 10e6, sc + 5 * S3, sc + 5 * 10e6 + 8 * (S3 - 10e6))
    low = macro.mohr_coulomb_fits(S3, s1, sc, (0, 10e6))
    high = macro.mohr_coulomb_fits(S3, s1, sc, (10e6, 30e6))
    phi = lambda k: math.degrees(math.asin((k - 1) / (k + 1)))
    for key in ("mc_free_range", "mc_anchored_range"):
        assert low[key]["phi_deg"] == pytest.approx(phi(5), rel=1e-12)
        assert low[key]["confinements"] == [0, 5e6, 10e6] and low[key]["range"] == [0, 10e6]
    assert high["mc_free_range"]["phi_deg"] == pytest.approx(phi(8), rel=1e-12)
    assert high["mc_free_range"]["intercept"] == pytest.approx(sc - 30e6, rel=1e-12)
    assert high["mc_free_range"]["confinements"] == [10e6, 20e6, 30e6]
    every = low["mc_free"]
    assert phi(5) < every["phi_deg"] < phi(8) and every["range"] == [0, 30e6]
    assert every["intercept"] < sc
    assert every["k"] == pytest.approx(4130 / 580, rel=1e-12)
    assert every["intercept"] == pytest.approx(
        sc + (83 - 13 * 4130 / 580) * 1e6, rel=1e-12
    )  # mean(s1 - sc) - k mean(s3)
    anchored = low["mc_anchored"]
    assert anchored["k"] == pytest.approx(9525 / 1425, rel=1e-14) and anchored["intercept"] == sc
    assert phi(5) < anchored["phi_deg"] < every["phi_deg"] < phi(8)
    assert anchored["c"] > every["c"]
    # the anchored fit over 10-30 MPa: k = sum(s3 (s1 - sc)) / sum(s3^2)
    s3, d = S3[2:], s1[2:] - sc
    assert high["mc_anchored_range"]["k"] == pytest.approx(np.sum(s3 * d) / np.sum(s3 * s3), rel=1e-14)
    assert phi(5) < high["mc_anchored_range"]["phi_deg"] < phi(8)


def test_fits_without_fit_range_and_with_a_failing_fit():
    c, phi = 20e6, 40.0
    s1 = macro.mohr_coulomb_sigma1(S3, c, phi)
    sc = float(s1[0])
    fits = macro.mohr_coulomb_fits(S3, s1, sc)
    assert set(fits) == {"mc_free", "mc_anchored", "mc_free_range", "mc_anchored_range"}
    assert fits["mc_free_range"] is None and fits["mc_anchored_range"] is None
    # bit for bit the fit the envelope had as c, phi_deg
    assert {k: fits["mc_free"][k] for k in ("c", "phi_deg", "k")} == {
        k: macro.mohr_coulomb(S3, s1)[k] for k in ("c", "phi_deg", "k")
    }
    # a sigma_c above the confined peaks: the anchored fit has no friction angle; it says so, the others stand
    fits = macro.mohr_coulomb_fits(S3[:3], [100e6, 108e6, 116e6], 150e6, (0, 10e6))
    assert "k = " in fits["mc_anchored"]["error"] and "k = " in fits["mc_anchored_range"]["error"]
    assert fits["mc_anchored"]["confinements"] == [0, 5e6, 10e6]
    with pytest.raises(ValueError, match="k = "):  # c, phi_deg themselves: as mohr_coulomb
        macro.mohr_coulomb_fits(S3[:3], [100e6, 100e6, 99e6], 100e6)


def test_fit_range_is_checked_before_any_run(tmp_path):
    base = dict(config.PARAMETERS, **lab.TESTS["envelope"].parameters)
    assert base["fit_range"] is None
    config.check(base)
    for ok in ((0, 10e6), (5e6, 30e6), [0.0, 5e6], (1e6, 1e9)):
        config.check(dict(base, fit_range=ok))
    bad = (
        (10e6, 5e6),
        (5e6, 5e6),
        (-1e6, 10e6),
        (5e6,),
        5e6,
        "low",
        (True, 10e6),
        (0, float("nan")),
        (11e6, 19e6),  # no confinement inside
        (15e6, 25e6),  # one (20 MPa): the free fit needs two
        (0, 4e6),
    )  # only the uniaxial point: the anchored fit needs a confined one
    for r in bad:
        with pytest.raises(ValueError, match="fit_range"):
            config.check(dict(base, fit_range=r))
    with pytest.raises(ValueError, match="fit_range"):
        config.check(dict(base, confinements=(0, 10e6), fit_range=(5e6, 20e6)))
    # lab.run refuses it before the specimen or the output folder exist
    with pytest.raises(ValueError, match="fit_range"):
        lab.run("envelope", dict(base, fit_range=(20e6, 10e6), OUT=str(tmp_path / "never")))
    assert not (tmp_path / "never").exists()
    assert config.parameters("envelope", ["fit_range=(0, 10e6)"])["fit_range"] == (0, 10e6)
