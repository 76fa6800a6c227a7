# SPDX-License-Identifier: GPL-2.0-or-later
"""The validation page (studies.validation, docs/validation.md) and its summary file on synthetic campaign folders
of adaptive runs: the seed statistics, each seed's envelope fits and their statistics, the post-peak ratios and
slopes measured on the curves from the slow pass on, the verdicts of the source's findings (and that they flip with
the numbers), missing runs and runs that are no strength counted, the Brazilian runs' own root, the stamp, the
summary file, and the page and script."""

import csv
import json
import math
import re
import statistics
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the studies package
sys.path.insert(0, str(ROOT / "py"))
from studies import validation as V  # noqa: E402
from studies import validation_data as D  # noqa: E402
from vgcm import macro  # noqa: E402

LOADING = dict(peak_drop=0.05, ramp_steps=100, sample_every=20, stop_fraction=0.7, post_peak_strain=1.5)
ADAPTIVE = dict(control="adaptive", rate=6.25e-7 / 64, fast=4.0, slow=0.5, after_peak=8.0)
K = {"flexible-brittle": 4.5, "rigid-brittle": 4.5, "flexible-bilinear-current": 5.0, "rigid-bilinear-current": 4.0}
#: per folder: E, slope change, sigma_c, sigma_t,dir, sigma_t,ind, post-peak ratio (seed 1; seed s: x (1 + 0.01 (s - 1)))
BASE = {
    "flexible-brittle": dict(E=25e9, change=-0.02, sc=130e6, dir=8e6, ind=6e6, pp=0.20),
    "rigid-brittle": dict(E=26e9, change=-0.10, sc=120e6, dir=8e6, ind=5e6, pp=0.05),
    "flexible-bilinear-current": dict(E=25e9, change=-0.02, sc=180e6, dir=11e6, ind=13e6, pp=0.08),
    "rigid-bilinear-current": dict(E=26e9, change=-0.10, sc=150e6, dir=10e6, ind=10.5e6, pp=0.03),
}
CODE, PHYSICS = "abc1234", "0123456789ab"
STAMP = re.compile(r"^Runs: code [^,]+, physics [0-9a-f]{12}\.")  # tools/stale-pages.sh


def curve(peak, E1, change, ratio, censored=False, hold=True):
    """Slope E1 to 0.25 peak, E1 (1 + change) to the peak, then down to 0.6 peak with 0.7 peak at e_p (1 + ratio);
    censored: down to 0.8 peak at 1.5 e_p only.  hold: the adaptive control's curves, the fast pass to 0.9 e_p, a
    hold there losing 10 % of its load (a drop the peak rule would take for the peak from row 0 on), the slow pass
    back up to the peak from row peak_from.  Returns (strain, load, e_p, peak_from)."""
    E2 = E1 * (1 + change)
    e1 = 0.25 * peak / E1
    ep = e1 + 0.75 * peak / E2
    pre = np.linspace(0, ep, 101)
    load = np.where(pre <= e1, E1 * pre, 0.25 * peak + E2 * (pre - e1))
    load[-1] = peak
    k = 0
    if hold:
        at = load[90]
        rest = at * np.linspace(1, 0.9, 5)[1:]
        slow = np.linspace(0.9 * at, peak, 11)[1:]
        pre = np.r_[pre[:91], np.full(4, pre[90]), np.linspace(pre[90], ep, 11)[1:]]
        load, k = np.r_[load[:91], rest, slow], 94
    end, low = (1.5 * ep, 0.8) if censored else (ep * (1 + ratio * 4 / 3), 0.6)
    post = np.linspace(ep, end, 41)[1:]
    return np.r_[pre, post], np.r_[load, peak - (1 - low) * peak * (post - ep) / (end - ep)], ep, k


def job(root, campaign, folder, seed, test, model, law, damage, result, crv=None):
    d = (
        root
        / campaign
        / folder
        / f"s{seed}"
        / (test if campaign == "damage-readings" else f"biaxial-{result['confinement'] / 1e6:g}")
    )
    d.mkdir(parents=True)
    params = dict(ADAPTIVE, model=model, law=law, damage=damage, seed=seed, OUT=str(d))
    if test == "brazilian":
        params.update(rate=6.25e-7 / 256, platen_law="frictional")
    out = dict(
        dict(not_a_strength="", steps=1000 * seed),
        **result,
        test=test,
        loading=LOADING,
        wall_time_s=100.0,
        params=params,
        quasi_static=dict(established=True, reference="unchecked", why="damage not at the default"),
        control=dict(peak_from=0, hold_end="settled", fallbacks=[]),
    )
    if crv is not None:
        strain, load, ep, k = crv
        out["peak_strain"], out["control"]["peak_from"] = ep, k
        col = "P" if test == "brazilian" else "load"
        with open(d / f"{test}.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["eps_a", col])
            w.writerows(zip(-strain if test == "tension" else strain, load))
    (d / f"{test}.json").write_text(json.dumps(out))


def sigma1(sc, k, s3):
    """The synthetic envelope of a seed: sigma_c + k sigma_3 to 10 MPa, steeper (k + 1) above (convex)."""
    return sc + k * min(s3, 10e6) + (k + 1) * max(s3 - 10e6, 0.0)


def seed_envelope(folder, s):
    """(sigma_c, k) of seed s's envelope."""
    return BASE[folder]["sc"] * (1 + 0.01 * (s - 1)), K[folder] + 0.3 * (s - 1)


def make_runs(root, over=None, missing=(), censored=(), seeds=(1, 2, 3), envelopes=True, brazilian_root=None):
    """The two campaigns: BASE (with `over` per folder), the 'plastic' folders at 1.02 x the 'current' strengths;
    `missing`: (folder, seed, test) not written; `censored`: (folder, seed, test) curves that stay above 0.7 peak;
    the Brazilian runs under brazilian_root (None: root)."""
    sets = {f: dict(BASE[f], **(over or {}).get(f, {})) for f in BASE}
    for model, law, folder in V.SETS + V.PLASTIC:
        current = folder.replace("plastic", "current")
        b, f = sets[current], 1.02 if folder.endswith("plastic") else 1.0
        damage = folder.rsplit("-", 1)[1] if law == "bilinear" else "plastic"
        for s in seeds:
            g = 1 + 0.01 * (s - 1)
            sc, k = b["sc"] * g, K[current] + 0.3 * (s - 1)
            moduli = dict(E=b["E"] * g * 1.04, nu=0.24 * g, E_5_25=b["E"] * g, nu_5_25=0.25 * g)
            moduli.update(modulus_method="secants from the start of the loading to the adaptive probe's state at rest")
            vals = {
                "uniaxial": (dict(moduli, modulus_range=[0.07, 0.07], peak_stress=sc * f), sc * f),
                "biaxial": (
                    dict(peak_stress=sigma1(sc, k, 10e6) * f, confinement=10e6),
                    sigma1(sc, k, 10e6) * f - 10e6,
                ),
                "tension": (dict(tensile_strength_direct=b["dir"] * g * f), b["dir"] * g * f),
                "brazilian": (dict(tensile_strength_indirect=b["ind"] * g * f), 1e5 * g),
            }
            for test, (res, pk) in vals.items():
                if (folder, s, test) in missing:
                    continue
                crv = curve(pk, b["E"] * g, b["change"], b["pp"] * g, (folder, s, test) in censored)
                where = brazilian_root if test == "brazilian" and brazilian_root else root
                job(where, "damage-readings", folder, s, test, model, law, damage, res, crv)
    if envelopes:
        for model, law, folder in V.SETS:
            for s in seeds:
                b, g = sets[folder], 1 + 0.01 * (s - 1)
                for mpa in V.ENVELOPE_MPA:
                    if (f"{model}-{law}", s, mpa) not in missing:
                        res = dict(peak_stress=sigma1(b["sc"] * g, K[folder] + 0.3 * (s - 1), mpa * 1e6))
                        job(
                            root,
                            "validation-envelopes",
                            f"{model}-{law}",
                            s,
                            "biaxial",
                            model,
                            law,
                            "current",
                            dict(res, confinement=mpa * 1e6),
                        )
    return V.collect(str(root), None if brazilian_root is None else str(brazilian_root))


def verdicts(v, sweeps=None):
    return {f: vd for f, vd, _ in V.findings(v, sweeps)}


def mc(sc, k):
    """(c, phi_deg) of sigma_1 = sc + k sigma_3."""
    sphi = (k - 1) / (k + 1)
    return sc * (1 - sphi) / (2 * math.cos(math.asin(sphi))), math.degrees(math.asin(sphi))


def test_seed_statistics_and_missing_runs(tmp_path):
    v = make_runs(tmp_path, missing={("rigid-brittle", 3, "uniaxial"), ("rigid-bilinear-current", 2, "tension")})
    assert V.stats([1.0, 2.0, None, 4.0]) == (pytest.approx(7 / 3), pytest.approx(math.sqrt(7 / 3)), 3)
    assert V.stats([None]) == (None, None, 0)
    m, sd, n = V.stats(V.quantity(v, "flexible-brittle", "E"))  # the JSON's E (the probe's), not the curve's slope
    assert (m, sd, n) == (pytest.approx(25.25e9 * 1.04), pytest.approx(0.25e9 * 1.04), 3)
    assert V.stats(V.quantity(v, "rigid-brittle", "sigma_c"))[2] == 2
    table = V.properties_table(v)
    row = "| flexible, brittle | 26.26 ± 0.26 (3) | 0.242 ± 0.002 (3) | 25.25 ± 0.25 (3) | 0.253 ± 0.003 (3) | 131.3 ± 1.3 (3) |"
    assert row in table
    assert "| rigid, brittle | 27.18 ± 0.19 (2) | 0.241 ± 0.002 (2) | 26.13 ± 0.18 (2) |" in table  # seeds 1, 2
    assert V.stats(V.quantity(v, "rigid-bilinear-current", "sigma_t_dir"))[2] == 2
    assert len(v.runs) == 6 * 12 - 2 + 36 and len(v.missing) == 2
    assert str(tmp_path / "damage-readings/rigid-brittle/s3/uniaxial/uniaxial.json") in v.missing
    assert "| damage-readings | rigid-brittle | 1 2 | 1 2 3 |" in V.runs_table(v)
    assert V.wall_times(v)["damage-readings"] == (pytest.approx(70 * 100.0), 70, 72, 1000 * (24 + 48 + 72 - 3 - 2), 0)
    assert V.wall_times(v)["validation-envelopes"][1:3] == (36, 36)
    assert (
        "secants from the start of the loading to the adaptive probe's state at rest (11 runs), the state at rest at 7.0–7.0 %"
        in V.moduli_text(v)
    )


def test_each_seed_envelope_is_fitted_over_both_ranges(tmp_path):
    """Three seeds whose envelopes are Mohr-Coulomb lines to 10 MPa (c, φ known) and steeper above: the 0–10 MPa
    fits return each seed's c, φ, the statistics are their mean and sample std; the 0–30 MPa fit is the least
    squares line over the five peaks."""
    v = make_runs(tmp_path)
    folder = "flexible-bilinear-current"
    fits = V.seed_fits(v, "flexible", "bilinear", folder)
    exact = {s: mc(*seed_envelope(folder, s)) for s in (1, 2, 3)}
    for s in (1, 2, 3):
        sc, k = seed_envelope(folder, s)
        f = fits[s]["0–10 MPa"]
        assert f["free"]["sigma_3"] == [0, 5e6, 10e6] and f["free"]["k"] == pytest.approx(k)
        assert (f["free"]["c"], f["free"]["phi_deg"]) == (pytest.approx(exact[s][0]), pytest.approx(exact[s][1]))
        assert f["anchored"]["k"] == pytest.approx(k) and f["anchored"]["intercept"] == sc
        s3 = [0, 5e6, 10e6, 20e6, 30e6]
        k30, sc30 = np.polyfit(s3, [sigma1(sc, k, x) for x in s3], 1)
        assert fits[s]["0–30 MPa"]["free"]["k"] == pytest.approx(k30) and k30 > k + 0.3  # convex: steeper
        assert fits[s]["0–30 MPa"]["free"]["intercept"] == pytest.approx(sc30)
        hb = macro.hoek_brown([0, 5e6, 10e6], [sigma1(sc, k, x) for x in (0, 5e6, 10e6)], sc)["hb_m"]
        assert f["hb"]["hb_m"] == pytest.approx(hb)
    c = [exact[s][0] for s in (1, 2, 3)]
    m, sd, n = V.fit_stats(fits, "0–10 MPa", "free", "c")
    assert (m, sd, n) == (pytest.approx(statistics.mean(c)), pytest.approx(statistics.stdev(c)), 3)
    assert sd > 0.1e6  # the seeds differ: a std of the wrong values would show
    phi = [exact[s][1] for s in (1, 2, 3)]
    row = next(ln for ln in V.envelope_fits_table(v).splitlines() if ln.startswith("| flexible, bilinear | 0–10 MPa"))
    assert f"| {statistics.mean(c) / 1e6:.1f} ± {statistics.stdev(c) / 1e6:.1f} (3) |" in row
    assert f"| {statistics.mean(phi):.1f} ± {statistics.stdev(phi):.1f} (3) |" in row
    levels = V.envelope_levels_table(v)
    s30 = [sigma1(*seed_envelope(folder, s), 30e6) / 1e6 for s in (1, 2, 3)]
    assert f"| {statistics.mean(s30):.1f} ± {statistics.stdev(s30):.1f} (3) |" in levels
    assert "* flexible, bilinear: s1: 0, 5, 10, 20, 30 MPa; s2: 0, 5, 10, 20, 30 MPa; s3:" in V.envelope_notes(v)
    # missing confinements: the fits use the peaks there are and say which
    v = make_runs(
        tmp_path / "b", missing={("rigid-bilinear", 2, 20), ("rigid-bilinear", 2, 30), ("rigid-bilinear", 1, 5)}
    )
    fits = V.seed_fits(v, "rigid", "bilinear", "rigid-bilinear-current")
    assert fits[2]["0–30 MPa"]["free"]["sigma_3"] == [0, 5e6, 10e6]
    assert fits[1]["0–10 MPa"]["free"]["sigma_3"] == [0, 10e6]
    assert "s2: 0, 5, 10 MPa; missing or no strength: 20, 30 MPa" in V.envelope_notes(v)
    one = D.envelope_fits([(0.0, 1e8)])
    assert "two or more" in one["free"] and "sigma_3 > 0" in one["anchored"] and "sigma_3 > 0" in one["hb"]


def test_a_run_without_a_peak_is_a_lower_bound_outside_the_fits(tmp_path):
    """An envelope run that ended on the strain limit (no 5 % drop): shown as >= its largest load, left out of the
    fits, and the flexible-above-rigid comparison decided only when the bound is on the right side."""
    make_runs(tmp_path)
    for model, value in (("flexible", 500e6), ("rigid", 300e6)):
        f = tmp_path / "validation-envelopes" / f"{model}-bilinear" / "s1" / "biaxial-30" / "biaxial.json"
        d = json.loads(f.read_text())
        f.write_text(json.dumps(dict(d, peak_stress=value, stop="strain limit 0.02")))
    v = V.collect(str(tmp_path))
    pts = V.envelope_points(v, "flexible", "bilinear", "flexible-bilinear-current", 1)
    assert [p[0] for p in pts] == [0, 5e6, 10e6, 20e6]
    assert V.envelope_bounds(v, "rigid", "bilinear", "rigid-bilinear-current", 1) == {30e6: 300e6}
    assert V.seed_fits(v, "rigid", "bilinear", "rigid-bilinear-current")[1]["0–30 MPa"]["free"]["sigma_3"][-1] == 20e6
    assert "s1: 0, 5, 10, 20 MPa; left out (no confirmed peak; ≥ its largest load): 30 MPa (≥ 500)" in V.envelope_notes(
        v
    )
    # the mean over the seeds at 30 MPa counts the bound: a lower bound on both sides decides nothing
    rows = {f: (vd, ev) for f, vd, ev in V.findings(v)}
    vd, ev = next(x for f, x in rows.items() if "flexible envelope lies above" in f)
    fl = statistics.mean([500e6] + [sigma1(*seed_envelope("flexible-bilinear-current", s), 30e6) for s in (2, 3)])
    assert f"30 MPa ≥ {fl / 1e6:.1f} (3) vs ≥ " in ev and "not checked here (30 MPa)" in vd
    # a strain-limit stop whose curve shows the drop after its maximum has its peak
    f = tmp_path / "validation-envelopes" / "rigid-bilinear" / "s1" / "biaxial-30"
    strain, load, _, _ = curve(270e6, 26e9, -0.1, 0.05, hold=False)
    with open(f / "biaxial.csv", "w", newline="") as fh:
        csv.writer(fh).writerows([("eps_a", "load")] + list(zip(strain, load)))
    v = V.collect(str(tmp_path))
    assert V.envelope_bounds(v, "rigid", "bilinear", "rigid-bilinear-current", 1) == {}
    assert dict(V.envelope_points(v, "rigid", "bilinear", "rigid-bilinear-current", 1))[30e6] == 300e6


def test_post_peak_ratios_and_slopes_from_the_slow_pass_on(tmp_path):
    """The curves carry a hold whose 10 % drop a peak rule from row 0 would confirm: the measures start at
    control.peak_from, the slopes are those of the fast pass below the peak."""
    v = make_runs(tmp_path, censored={("flexible-brittle", 2, "biaxial")})
    m, sd, n, cens, above = V.post_peak(v, "rigid-brittle", "tension")
    assert (m, sd, n, cens) == (pytest.approx(0.0505), pytest.approx(0.0005), 3, 0)
    m, sd, n, cens, above = V.post_peak(v, "flexible-brittle", "biaxial")
    assert (n, cens, above) == (3, 1, pytest.approx(0.5))
    assert m == pytest.approx((0.2 + 0.5 + 0.204) / 3)
    assert "| flexible, brittle | 0.202 ± 0.002 (3) | ≥ 0.301 (3), 1 > 0.50 |" in V.post_peak_table(v)
    r = v.select("rigid-brittle", "uniaxial", 1)[0]
    assert r.result["control"]["peak_from"] == 94 and r.peak_in_curve
    assert r.slopes == (pytest.approx(26e9), pytest.approx(26e9 * 0.9)) and r.slopes_fast
    assert V.slope_change(v, "rigid-brittle")[0] == pytest.approx(-0.10)
    assert "in 12 of the 12 uniaxial curves; their E(5–25 %) is within 0.00 % of the runs' `E_5_25`" in V.slopes_text(v)
    inc, bound = V.post_peak_increment(v, "rigid-brittle", "uniaxial")
    runs = v.select("rigid-brittle", "uniaxial")
    assert not bound and inc == pytest.approx(
        np.mean([0.05 * (1 + 0.01 * (r.seed - 1)) * r.result["peak_strain"] for r in runs])
    )
    # a run of the constant control (no peak_from): the peak rule from the start, the hold's drop its peak
    strain, load, ep, _ = curve(100e6, 26e9, -0.1, 0.05)
    m = D.curve_measures(list(strain), list(load), LOADING, True, 0)
    assert m["post_peak"] != pytest.approx(0.05) and m["slopes_fast"] is False
    assert D.curve_measures(list(strain), list(load), LOADING, True, 94)["post_peak"] == pytest.approx(0.05)


def test_runs_that_are_no_strength_are_left_out_and_counted(tmp_path):
    make_runs(tmp_path)
    for rel, change in (
        (
            "damage-readings/rigid-brittle/s2/uniaxial/uniaxial.json",
            dict(quasi_static=dict(established=False, why="late peak")),
        ),
        (
            "validation-envelopes/flexible-brittle/s3/biaxial-20/biaxial.json",
            dict(not_a_strength="no crack at the peak"),
        ),
    ):
        p = tmp_path / rel
        p.write_text(json.dumps(dict(json.loads(p.read_text()), **change)))
    v = V.collect(str(tmp_path))
    assert [r.not_strength for r in v.excluded()] == [
        "quasi-static evidence not established: late peak",
        "no crack at the peak",
    ]
    assert (
        V.stats(V.quantity(v, "rigid-brittle", "sigma_c"))[2] == 2
        and V.stats(V.quantity(v, "rigid-brittle", "E"))[2] == 2
    )
    assert V.post_peak(v, "rigid-brittle", "uniaxial")[2] == 2 and V.slope_change(v, "rigid-brittle")[2] == 2
    assert 20e6 not in dict(V.envelope_points(v, "flexible", "brittle", "flexible-brittle", 3))
    assert V.envelope_level(v, "flexible", "brittle", "flexible-brittle", 20)[2] == 2
    assert V.envelope_level(v, "rigid", "brittle", "rigid-brittle", 0)[2] == 2
    assert V.established(v) == (107, 108)
    assert (
        "| damage-readings | uniaxial | 18 | 17 | 1 | 0 | 1 | not recorded (1); unchecked: damage not at the default (17) |"
        in V.evidence_table(v)
    )
    assert "| damage-readings | rigid-brittle | 1 3 (2: no strength) |" in V.runs_table(v)
    text = V.document(v, str(tmp_path / "page.md"), CODE, PHYSICS)
    assert "107 of the 108 runs found established it." in text and "Not a strength (2), left out" in text


def test_findings_follow_the_numbers(tmp_path):
    vd = verdicts(make_runs(tmp_path / "a"))
    post = " (the post-peak branch at 8 × the rate)"
    assert (
        vd["Rigid model: two slightly different slopes before the uniaxial peak; flexible model: a single one"]
        == "reproduced"
    )
    assert (
        vd["Brittle law: the flexible model is less brittle after the peak than the rigid one"] == "reproduced" + post
    )
    assert vd["Brittle law: σ_t,ind < σ_t,dir (both models)"] == "reproduced"
    assert vd["Bilinear law: σ_t,ind ≥ σ_t,dir (both models; rock-like)"] == "reproduced"
    assert vd["Bilinear law, same fracture energies: the flexible envelope lies above the rigid one"] == "reproduced"
    assert vd["Bilinear law: still a sudden drop after the peak (compression, biaxial, tension)"] == "reproduced" + post
    assert vd["Flexible model's E much less sensitive to K_n and η than the rigid model's"] == "not checked here"
    assert vd["Bilinear law: slightly more localised final crack pattern"] == "not checked here"
    flipped = verdicts(
        make_runs(
            tmp_path / "b",
            over={
                "flexible-brittle": dict(change=-0.10, pp=0.02),
                "rigid-bilinear-current": dict(ind=9e6, sc=205e6),
                "flexible-bilinear-current": dict(pp=0.3),
            },
        )
    )
    assert (
        flipped["Rigid model: two slightly different slopes before the uniaxial peak; flexible model: a single one"]
        == "reproduced (bilinear law); not reproduced (brittle law)"
    )
    assert (
        flipped["Brittle law: the flexible model is less brittle after the peak than the rigid one"]
        == "not reproduced" + post
    )
    assert (
        flipped["Bilinear law: σ_t,ind ≥ σ_t,dir (both models; rock-like)"]
        == "reproduced (flexible); not reproduced (rigid)"
    )
    # rigid sigma_c 205 MPa: above the flexible envelope to 20 MPa, below it at 30 MPa (the flexible one is steeper)
    assert (
        flipped["Bilinear law, same fracture energies: the flexible envelope lies above the rigid one"]
        == "reproduced (30 MPa); not reproduced (0 MPa, 5 MPa, 10 MPa, 20 MPa)"
    )
    assert (
        flipped["Bilinear law: still a sudden drop after the peak (compression, biaxial, tension)"]
        == "reproduced (rigid uniaxial, rigid biaxial, rigid tension); not reproduced (flexible uniaxial, flexible biaxial, flexible tension)"
        + post
    )
    # without the envelope runs (one seed): the verdicts say what was not checked
    partial = verdicts(make_runs(tmp_path / "c", envelopes=False, seeds=(1,)))
    assert (
        partial["Bilinear law, same fracture energies: the flexible envelope lies above the rigid one"]
        == "reproduced (0 MPa, 10 MPa); not checked here (5 MPa, 20 MPa, 30 MPa)"
    )


def test_verdict_and_bounds():
    assert V.verdict([("a", True), ("b", True)]) == "reproduced"
    assert V.verdict([("a", None)]) == "not checked here"
    assert (
        V.verdict([("a", True), ("b", False), ("c", None)])
        == "reproduced (a); not reproduced (b); not checked here (c)"
    )
    assert V.greater((0.3, True), (0.2, False)) is True  # a lower bound above: decided
    assert V.greater((0.1, True), (0.2, False)) is None  # a lower bound below: undecided
    assert V.greater((0.1, False), (0.2, True)) is False
    assert V.greater((0.3, False), (0.2, True)) is None
    assert V.greater((None, False), (0.2, False)) is None


def test_sweep_findings_from_the_study_page(tmp_path):
    page = tmp_path / "elastic-sweeps.md"
    rows = [
        ("flexible-kn0.25", "flexible", 8.61, 0.234),
        ("flexible-kn1", "flexible", 24.50, 0.236),
        ("flexible-kn4", "flexible", 39.59, 0.237),
        ("rigid-kn0.25", "rigid", 6.63, 0.225),
        ("rigid-kn4", "rigid", 106.13, 0.225),
        ("flexible-eta0.1", "flexible", 22.63, 0.288),
        ("flexible-eta1.0", "flexible", 27.89, 0.131),
        ("rigid-eta0.1", "rigid", 23.55, 0.312),
        ("rigid-eta1.0", "rigid", 34.27, 0.002),
        ("flexible-nufe0.15", "flexible", 24.87, 0.195),
        ("flexible-nufe0.35", "flexible", 23.98, 0.298),
    ]
    page.write_text(
        "| OUT | model | K_n [Pa/m] | eta | nu_fe | E [GPa] | nu |\n|---|---|---|---|---|---|---|\n"
        + "".join(f"| {n} | {m} | 1e13 | 0.285 | 0.23 | {e:.2f} | {nu:.3f} |\n" for n, m, e, nu in rows)
    )
    sweeps = V.parse_sweeps(str(page))
    assert sweeps["rigid-kn4"] == (106.13, 0.225) and len(sweeps) == len(rows)
    assert V.parse_sweeps(str(tmp_path / "none.md")) is None
    parts, ev = V.finding_sweep_e(sweeps)
    assert parts == [("K_n", True), ("η", True)] and "(× 16.01)" in ev and "(× 4.60)" in ev
    parts, ev = V.finding_sweep_nu(sweeps)
    assert parts == [("ν follows ν_fe", True), ("E independent of ν_fe", True)] and "E spread 3.6 %" in ev
    sweeps["flexible-nufe0.35"] = (30.0, 0.298)
    assert V.finding_sweep_nu(sweeps)[0][1] == ("E independent of ν_fe", False)


def test_readings_comparison_and_the_json_check(tmp_path):
    v = make_runs(tmp_path / "a")
    rows = {(m, t): (d, n) for m, t, _, _, d, n in V.plastic_vs_current(v)}
    assert rows[("rigid", "brazilian")] == (pytest.approx(2.0), 3)
    assert "every verdict of the findings is the same" in V.readings_findings(v, None)
    bad = tmp_path / "b"
    make_runs(bad, seeds=(1,), envelopes=False)
    p = bad / "damage-readings/rigid-brittle/s1/tension/tension.json"
    d = json.loads(p.read_text())
    d["params"]["model"] = "flexible"
    p.write_text(json.dumps(d))
    with pytest.raises(ValueError, match="the path says"):
        V.collect(str(bad))
    d["params"]["model"] = "rigid"
    p.write_text(json.dumps(d))
    p.with_suffix(".csv").write_text("eps_a,load\n")  # a curve without samples: no ratio, no error
    r = V.collect(str(bad)).select("rigid-brittle", "tension")[0]
    assert (r.post_peak, r.post_peak_above, r.slopes) == (None, None, None)
    p = bad / "damage-readings/rigid-bilinear-current/s1/uniaxial/uniaxial.json"
    p.write_text(p.read_text().replace('"damage": "current"', '"damage": "plastic"'))
    with pytest.raises(ValueError, match="damage 'plastic', the path says 'current'"):
        V.collect(str(bad))


def test_brazilian_runs_from_their_own_root(tmp_path):
    """brazilian_runs: the Brazilian JSONs are read from there only (those under runs are not used)."""
    make_runs(tmp_path / "runs", over={"rigid-brittle": dict(ind=9e6)})  # under runs: rigid σ_t,ind > σ_t,dir
    make_runs(tmp_path / "later", seeds=(1, 2), envelopes=False)
    v = V.collect(str(tmp_path / "runs"), str(tmp_path / "later"))
    braz = v.select("rigid-brittle", "brazilian")
    assert [r.root for r in braz] == ["brazilian_runs"] * 2 and all(str(tmp_path / "later") in r.path for r in braz)
    assert V.stats(V.quantity(v, "rigid-brittle", "sigma_t_ind"))[:2] == (
        pytest.approx(5.025e6),
        pytest.approx(0.05e6 / math.sqrt(2)),
    )
    assert str(tmp_path / "later/damage-readings/rigid-brittle/s3/brazilian/brazilian.json") in v.missing
    assert len(v.missing) == 6 and V.wall_times(v)["damage-readings"][1:3] + V.wall_times(v)["damage-readings"][4:] == (
        66,
        72,
        12,
    )
    assert verdicts(v)["Brittle law: σ_t,ind < σ_t,dir (both models)"] == "reproduced"
    assert D.relpath(v, braz[0]) == "damage-readings/rigid-brittle/s1/brazilian/brazilian.json"
    dest, text = V.write_page(
        str(tmp_path / "runs"), str(tmp_path / "p.md"), CODE, PHYSICS, str(tmp_path / "later"), "def5678"
    )
    lines = [ln for ln in text.splitlines() if ln]
    title = lines.index("# Validation: the model's results at the Table-1 parameters")
    assert lines[title + 1] == f"Runs: code def5678, physics {PHYSICS}." and STAMP.match(lines[title + 1])
    assert lines[title + 2] == (
        f"The uniaxial, biaxial and direct-tension runs came from code {CODE}; the physics of those tests is the same "
        "in both (their pinned results are identical)."
    )
    assert (
        f"brazilian_runs={tmp_path / 'later'}" in text
        and text.count("(12 of them under") == text.count("of them under") == 1
    )
    rec = json.loads((tmp_path / "p.json").read_text())
    assert rec["roots"]["brazilian_runs"] == str(tmp_path / "later") and rec["brazilian_code"] == "def5678"
    assert {"root": "brazilian_runs", "path": "damage-readings/rigid-brittle/s3/brazilian/brazilian.json"} in rec[
        "missing"
    ]
    assert sum(r["root"] == "brazilian_runs" for r in rec["runs"]) == 12


def test_page_summary_file_and_script(tmp_path):
    make_runs(tmp_path / "runs", missing={("rigid-brittle", 3, "uniaxial")})
    out = tmp_path / "docs" / "validation.md"
    dest, text = V.write_page(str(tmp_path / "runs"), str(out), CODE, PHYSICS)
    assert out.read_text(encoding="utf-8") == text and "$" not in text
    lines = [ln for ln in text.splitlines() if ln]
    title = lines.index("# Validation: the model's results at the Table-1 parameters")
    assert lines[title + 1] == f"Runs: code {CODE}, physics {PHYSICS}." and "came from code" not in text
    for head in (
        "## Macro-properties",
        "## Strength envelope",
        "## After the peak",
        "## The source's findings",
        "## The two damage readings",
        "## Evidence",
        "## Runs",
        "Missing (1):",
        "Not a strength (0)",
        "(8 × in these runs, `params.after_peak`)",
        "* brazilian (18 runs): `control='adaptive'` at 1/256 of the source's rate: the fast pass at 4 ×, the slow "
        "pass at 0.5 × the rate, after the confirmed peak 8 × (1/32 of the source's rate)",
    ):
        assert head in text
    # the summary file: every run with its path and figures, and the page's numbers
    summary = out.with_suffix(".json")
    assert summary.stat().st_size < 200_000
    rec = json.loads(summary.read_text(encoding="utf-8"))
    assert (rec["code"], rec["physics"], len(rec["runs"]), rec["missing"]) == (
        CODE,
        PHYSICS,
        107,
        [{"root": "runs", "path": "damage-readings/rigid-brittle/s3/uniaxial/uniaxial.json"}],
    )
    for r in rec["runs"]:
        d = json.loads((tmp_path / "runs" / r["path"]).read_text())
        assert (d["test"], d["params"]["seed"]) == (r["test"], r["seed"])
        assert r["established"] is True and r["control"]["after_peak"] == 8.0
    u = next(r for r in rec["runs"] if (r["set"], r["seed"], r["test"]) == ("flexible-brittle", 2, "uniaxial"))
    assert (u["strength"], u["E"], u["E_5_25"], u["steps"]) == (
        pytest.approx(131.3e6),
        pytest.approx(25.25e9 * 1.04),
        pytest.approx(25.25e9),
        2000,
    )
    st = rec["statistics"]["flexible-brittle"]
    e = st["quantities"]["E"]
    assert f"| flexible, brittle | {e['mean'] / 1e9:.2f} ± {e['std'] / 1e9:.2f} ({e['n']}) |" in text
    c = st["envelope"]["statistics"]["0–10 MPa"]["free_c"]
    assert (
        c["n"] == 3 and f"| flexible, brittle | 0–10 MPa | {c['mean'] / 1e6:.1f} ± {c['std'] / 1e6:.1f} (3) |" in text
    )
    assert st["envelope"]["fits"]["2"]["0–10 MPa"]["free"]["c"] == pytest.approx(
        mc(*seed_envelope("flexible-brittle", 2))[0]
    )
    assert rec["statistics"]["rigid-brittle"]["quantities"]["sigma_c"]["n"] == 2
    assert [f["verdict"] for f in rec["findings"]] == [vd for _, vd, _ in V.findings(V.collect(str(tmp_path / "runs")))]
    assert V.parse_args(["runs=x", "out=y.md", f"code={CODE}", f"physics={PHYSICS}"]) == {
        "runs": "x",
        "out": "y.md",
        "code": CODE,
        "physics": PHYSICS,
        "brazilian_runs": None,
        "brazilian_code": None,
    }
    for bad in (["folder=x"], ["runs=x"], [f"code={CODE}", "physics=abc"]):
        with pytest.raises(SystemExit):
            V.parse_args(bad)
    with pytest.raises(SystemExit, match="physics"):  # an unstamped page is not written
        V.write_page(str(tmp_path / "runs"), str(tmp_path / "unstamped.md"), CODE, "")
    assert not (tmp_path / "unstamped.md").exists()
    res = subprocess.run(
        [
            sys.executable,
            str(ROOT / "studies" / "scripts" / "validation.py"),
            f"runs={tmp_path / 'runs'}",
            f"out={tmp_path / 'page.md'}",
            f"code={CODE}",
            f"physics={PHYSICS}",
        ],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "page.md").read_text(encoding="utf-8") == text.replace(
        str(out), str(tmp_path / "page.md")
    ).replace("validation.json", "page.json")
    assert json.loads((tmp_path / "page.json").read_text(encoding="utf-8"))["runs"] == rec["runs"]


def test_committed_page_keeps_the_template_prose():
    """docs/validation.md is generated: every line of the template without a field is in it as it is (the runs are
    not in the repository, so the numbers cannot be checked here).  A page without the stamp line predates this
    template (it is regenerated once the campaigns at the default control are done)."""
    text = (ROOT / "docs" / "validation.md").read_text(encoding="utf-8")
    if not any(STAMP.match(ln) for ln in text.splitlines()):
        pytest.skip("docs/validation.md predates the stamped template: regenerate it (studies/scripts/validation.py)")
    page = set(text.splitlines())
    template = (ROOT / "studies" / "templates" / "validation.md").read_text(encoding="utf-8")
    lost = [ln for ln in template.splitlines() if "$" not in ln and ln not in page]
    assert not lost, "regenerate the page: build/bin/yade -n -x studies/scripts/validation.py"
