# SPDX-License-Identifier: GPL-2.0-or-later
"""The validation page (studies.validation, docs/validation.md) on synthetic campaign folders: the seed
statistics, the envelope fits, the post-peak ratios and slopes measured on the CSV curves, the verdicts of the
source's findings (and that they flip with the numbers), missing runs counted, and the page and script."""

import csv
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the studies package
from studies import validation as V  # noqa: E402

LOADING = dict(peak_drop=0.05, ramp_steps=100, sample_every=20, stop_fraction=0.7, post_peak_strain=1.5)
K = {"flexible-brittle": 4.5, "rigid-brittle": 4.5, "flexible-bilinear-current": 5.0, "rigid-bilinear-current": 4.0}
#: per folder: E, slope change, sigma_c, sigma_t,dir, sigma_t,ind, post-peak ratio (seed 1; seed s: x (1 + 0.01 (s - 1)))
BASE = {
    "flexible-brittle": dict(E=25e9, change=-0.02, sc=130e6, dir=8e6, ind=6e6, pp=0.20),
    "rigid-brittle": dict(E=26e9, change=-0.10, sc=120e6, dir=8e6, ind=5e6, pp=0.05),
    "flexible-bilinear-current": dict(E=25e9, change=-0.02, sc=180e6, dir=11e6, ind=13e6, pp=0.08),
    "rigid-bilinear-current": dict(E=26e9, change=-0.10, sc=150e6, dir=10e6, ind=10.5e6, pp=0.03),
}


def curve(peak, E1, change, ratio, censored=False):
    """Slope E1 to 0.25 peak, E1 (1 + change) to the peak, then down to 0.6 peak with 0.7 peak at e_p (1 + ratio);
    censored: down to 0.8 peak at 1.5 e_p only.  Returns (strain, load, e_p)."""
    E2 = E1 * (1 + change)
    e1 = 0.25 * peak / E1
    ep = e1 + 0.75 * peak / E2
    pre = np.linspace(0, ep, 101)
    load = np.where(pre <= e1, E1 * pre, 0.25 * peak + E2 * (pre - e1))
    load[-1] = peak
    end, low = (1.5 * ep, 0.8) if censored else (ep * (1 + ratio * 4 / 3), 0.6)
    post = np.linspace(ep, end, 41)[1:]
    return np.r_[pre, post], np.r_[load, peak - (1 - low) * peak * (post - ep) / (end - ep)], ep


def job(root, campaign, folder, seed, test, model, law, damage, result, crv=None):
    d = (
        root
        / campaign
        / folder
        / f"s{seed}"
        / (test if campaign == "damage-readings" else f"biaxial-{result['confinement'] / 1e6:g}")
    )
    d.mkdir(parents=True)
    out = dict(
        result,
        test=test,
        loading=LOADING,
        wall_time_s=100.0,
        params=dict(model=model, law=law, damage=damage, seed=seed, OUT=str(d)),
    )
    if crv is not None:
        strain, load, ep = crv
        out["peak_strain"] = ep
        col = "P" if test == "brazilian" else "load"
        with open(d / f"{test}.csv", "w", newline="") as f:
            w = csv.writer(f)
            w.writerow(["eps_a", col])
            w.writerows(zip(-strain if test == "tension" else strain, load))
    (d / f"{test}.json").write_text(json.dumps(out))


def make_runs(root, over=None, missing=(), censored=(), seeds=(1, 2, 3), envelopes=True):
    """The two campaigns: BASE (with `over` per folder), the 'plastic' folders at 1.02 x the 'current' strengths;
    `missing`: (folder, seed, test) not written; `censored`: (folder, seed, test) curves that stay above 0.7 peak."""
    sets = {f: dict(BASE[f], **(over or {}).get(f, {})) for f in BASE}
    for model, law, folder in V.SETS + V.PLASTIC:
        current = folder.replace("plastic", "current")
        b, f = sets[current], 1.02 if folder.endswith("plastic") else 1.0
        damage = folder.rsplit("-", 1)[1] if law == "bilinear" else "plastic"
        for s in seeds:
            g = 1 + 0.01 * (s - 1)
            s1 = (b["sc"] + K[current] * 10e6) * g * f
            vals = {
                "uniaxial": (dict(E=b["E"] * g, nu=0.24 * g, peak_stress=b["sc"] * g * f), b["sc"] * g * f),
                "biaxial": (dict(peak_stress=s1, confinement=10e6), s1 - 10e6),
                "tension": (dict(tensile_strength_direct=b["dir"] * g * f), b["dir"] * g * f),
                "brazilian": (dict(tensile_strength_indirect=b["ind"] * g * f), 1e5 * g),
            }
            for test, (res, pk) in vals.items():
                if (folder, s, test) in missing:
                    continue
                crv = curve(pk, b["E"] * g, b["change"], b["pp"] * g, (folder, s, test) in censored)
                job(root, "damage-readings", folder, s, test, model, law, damage, res, crv)
    if envelopes:
        for model, law, folder in V.SETS:
            for mpa in V.ENVELOPE_MPA:
                if (f"{model}-{law}", 1, mpa) not in missing:
                    job(
                        root,
                        "validation-envelopes",
                        f"{model}-{law}",
                        1,
                        "biaxial",
                        model,
                        law,
                        "current",
                        dict(peak_stress=sets[folder]["sc"] + K[folder] * mpa * 1e6, confinement=mpa * 1e6),
                    )
    return V.collect(str(root))


def verdicts(v, sweeps=None):
    return {f: vd for f, vd, _ in V.findings(v, sweeps)}


def test_seed_statistics_and_missing_runs(tmp_path):
    v = make_runs(tmp_path, missing={("rigid-brittle", 3, "uniaxial"), ("rigid-bilinear-current", 2, "tension")})
    assert V.stats([1.0, 2.0, None, 4.0]) == (pytest.approx(7 / 3), pytest.approx(math.sqrt(7 / 3)), 3)
    assert V.stats([None]) == (None, None, 0)
    m, sd, n = V.stats(V.quantity(v, "flexible-brittle", "E"))
    assert (m, sd, n) == (pytest.approx(25.25e9), pytest.approx(0.25e9), 3)
    assert V.stats(V.quantity(v, "rigid-brittle", "sigma_c"))[2] == 2
    table = V.properties_table(v)
    assert "| flexible, brittle | 25.25 ± 0.25 (3) | 0.242 ± 0.002 (3) | 131.3 ± 1.3 (3) |" in table
    assert "| rigid, brittle | 26.13 ± 0.18 (2) |" in table  # seeds 1, 2: 26, 26.26
    assert V.stats(V.quantity(v, "rigid-bilinear-current", "sigma_t_dir"))[2] == 2
    assert len(v.runs) == 6 * 12 - 2 + 12 and len(v.missing) == 2
    assert str(tmp_path / "damage-readings/rigid-brittle/s3/uniaxial/uniaxial.json") in v.missing
    assert "| damage-readings | rigid-brittle | 1 2 | 1 2 3 |" in V.runs_table(v)
    assert V.wall_times(v)["damage-readings"] == (pytest.approx(70 * 100.0), 70, 72)


def test_envelope_fits_use_the_confinements_that_exist(tmp_path):
    v = make_runs(tmp_path, missing={("rigid-bilinear", 1, 20), ("rigid-bilinear", 1, 30)})
    pts = V.envelope_points(v, "flexible", "bilinear", "flexible-bilinear-current")
    assert [p[0] for p in pts] == [0, 5e6, 10e6, 20e6, 30e6]
    fits = V.envelope_fits(pts)
    sphi = (5 - 1) / (5 + 1)  # sigma_1 = 180 MPa + 5 sigma_3
    assert fits["free"]["phi_deg"] == pytest.approx(math.degrees(math.asin(sphi)))
    assert fits["free"]["c"] == pytest.approx(180e6 * (1 - sphi) / (2 * math.cos(math.asin(sphi))))
    assert fits["anchored"]["k"] == pytest.approx(5.0)
    assert fits["hb"]["hb_m"] > 0
    table = V.envelope_table(v)
    assert "| flexible, bilinear | 180/205/230/280/330 | 40.2 | 41.8 | 180.0 | 40.2 | 41.8 |" in table
    assert "* rigid, bilinear: σ_3 = 0, 5, 10 MPa (3 peaks)" in table
    one = V.envelope_fits([(0.0, 1e8)])
    assert "two or more" in one["free"] and "sigma_3 > 0" in one["anchored"]


def test_a_run_without_a_peak_is_a_lower_bound_outside_the_fits(tmp_path):
    """An envelope run that ended on the strain limit (no 5 % drop): shown as >= its largest load, left out of the
    fits, and the flexible-above-rigid comparison decided only when the bound is on the right side."""
    make_runs(tmp_path)
    for model, value in (("flexible", 500e6), ("rigid", 300e6)):
        f = tmp_path / "validation-envelopes" / f"{model}-bilinear" / "s1" / "biaxial-30" / "biaxial.json"
        d = json.loads(f.read_text())
        f.write_text(json.dumps(dict(d, peak_stress=value, stop="strain limit 0.02")))
    v = V.collect(str(tmp_path))
    pts = V.envelope_points(v, "flexible", "bilinear", "flexible-bilinear-current")
    assert [p[0] for p in pts] == [0, 5e6, 10e6, 20e6]
    assert V.envelope_bounds(v, "rigid", "bilinear", "rigid-bilinear-current") == {30e6: 300e6}
    table = V.envelope_table(v)
    assert "| flexible, bilinear | 180/205/230/280/≥ 500 |" in table and "left out" in table
    rows = {f: (vd, ev) for f, vd, ev in V.findings(v)}
    vd, ev = next(x for f, x in rows.items() if "flexible envelope lies above" in f)
    assert "σ_1 at 30 MPa (seed 1) ≥ 500.0 vs ≥ 300.0" in ev and "not checked here (30 MPa)" in vd
    # a strain-limit stop whose curve shows the drop after its maximum has its peak (runs made before AFTER_PEAK)
    f = tmp_path / "validation-envelopes" / "rigid-bilinear" / "s1" / "biaxial-30"
    strain, load, _ = curve(270e6, 26e9, -0.1, 0.05)
    with open(f / "biaxial.csv", "w", newline="") as fh:
        csv.writer(fh).writerows([("eps_a", "load")] + list(zip(strain, load)))
    v = V.collect(str(tmp_path))
    assert V.envelope_bounds(v, "rigid", "bilinear", "rigid-bilinear-current") == {}
    assert dict(V.envelope_points(v, "rigid", "bilinear", "rigid-bilinear-current"))[30e6] == 300e6


def test_post_peak_ratios_and_slopes_from_the_curves(tmp_path):
    v = make_runs(tmp_path, censored={("flexible-brittle", 2, "biaxial")})
    m, sd, n, cens, above = V.post_peak(v, "rigid-brittle", "tension")
    assert (m, sd, n, cens) == (pytest.approx(0.0505), pytest.approx(0.0005), 3, 0)
    m, sd, n, cens, above = V.post_peak(v, "flexible-brittle", "biaxial")
    assert (n, cens, above) == (3, 1, pytest.approx(0.5))
    assert m == pytest.approx((0.2 + 0.5 + 0.204) / 3)
    assert "| flexible, brittle | 0.202 ± 0.002 (3) | ≥ 0.301 (3), 1 > 0.50 |" in V.post_peak_table(v)
    r = v.select("rigid-brittle", "uniaxial", 1)[0]
    assert r.slopes == (pytest.approx(26e9), pytest.approx(26e9 * 0.9))
    assert V.slope_change(v, "rigid-brittle")[0] == pytest.approx(-0.10)
    inc, bound = V.post_peak_increment(v, "rigid-brittle", "uniaxial")
    assert not bound and inc == pytest.approx(
        np.mean([r.post_peak * r.result["peak_strain"] for r in v.select("rigid-brittle", "uniaxial")])
    )


def test_findings_follow_the_numbers(tmp_path):
    vd = verdicts(make_runs(tmp_path / "a"))
    assert (
        vd["Rigid model: two slightly different slopes before the uniaxial peak; flexible model: a single one"]
        == "reproduced"
    )
    assert vd["Brittle law: the flexible model is less brittle after the peak than the rigid one"] == "reproduced"
    assert vd["Brittle law: σ_t,ind < σ_t,dir (both models)"] == "reproduced"
    assert vd["Bilinear law: σ_t,ind ≥ σ_t,dir (both models; rock-like)"] == "reproduced"
    assert vd["Bilinear law, same fracture energies: the flexible envelope lies above the rigid one"] == "reproduced"
    assert vd["Bilinear law: still a sudden drop after the peak (compression, biaxial, tension)"] == "reproduced"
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
        flipped["Brittle law: the flexible model is less brittle after the peak than the rigid one"] == "not reproduced"
    )
    assert (
        flipped["Bilinear law: σ_t,ind ≥ σ_t,dir (both models; rock-like)"]
        == "reproduced (flexible); not reproduced (rigid)"
    )
    assert (
        flipped["Bilinear law, same fracture energies: the flexible envelope lies above the rigid one"]
        == "reproduced (30 MPa); not reproduced (σ_c, σ_1 at 10 MPa, 5 MPa, 20 MPa)"
    )
    assert (
        flipped["Bilinear law: still a sudden drop after the peak (compression, biaxial, tension)"]
        == "reproduced (rigid uniaxial, rigid biaxial, rigid tension); not reproduced (flexible uniaxial, flexible biaxial, flexible tension)"
    )
    # without the envelope runs (one seed): the verdicts say what was not checked
    partial = verdicts(make_runs(tmp_path / "c", envelopes=False, seeds=(1,)))
    assert (
        partial["Bilinear law, same fracture energies: the flexible envelope lies above the rigid one"]
        == "reproduced (σ_c, σ_1 at 10 MPa); not checked here (5 MPa, 20 MPa, 30 MPa)"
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
    page = tmp_path / "table1-campaign.md"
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


def test_page_and_script(tmp_path):
    make_runs(tmp_path / "runs", missing={("rigid-brittle", 3, "uniaxial")})
    out = tmp_path / "docs" / "validation.md"
    dest, text = V.write_page(str(tmp_path / "runs"), str(out))
    assert out.read_text(encoding="utf-8") == text and "$" not in text
    for head in (
        "## Macro-properties",
        "## Strength envelope",
        "## After the peak",
        "## The source's findings",
        "## The two damage readings",
        "## Runs",
        "Missing (1):",
    ):
        assert head in text
    assert V.parse_args(["runs=x", "out=y.md"]) == {"runs": "x", "out": "y.md"}
    with pytest.raises(SystemExit):
        V.parse_args(["folder=x"])
    res = subprocess.run(
        [
            sys.executable,
            str(ROOT / "studies" / "scripts" / "validation.py"),
            f"runs={tmp_path / 'runs'}",
            f"out={tmp_path / 'page.md'}",
        ],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "page.md").read_text(encoding="utf-8") == text.replace(str(out), str(tmp_path / "page.md"))


def test_committed_page_keeps_the_template_prose():
    """docs/validation.md is generated: every line of the template without a field is in it as it is (the runs are
    not in the repository, so the numbers cannot be checked here)."""
    page = set((ROOT / "docs" / "validation.md").read_text(encoding="utf-8").splitlines())
    template = (ROOT / "studies" / "templates" / "validation.md").read_text(encoding="utf-8")
    lost = [ln for ln in template.splitlines() if "$" not in ln and ln not in page]
    assert not lost, "regenerate the page: build/bin/yade -n -x studies/scripts/validation.py"
