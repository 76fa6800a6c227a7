# SPDX-License-Identifier: GPL-2.0-or-later
"""The fracture-energy page (studies.fracture_energy, docs/studies/fracture-energy.md) on a synthetic campaign
folder: the tables' strengths and changes, runs missing, not established or no strength shown as "–" with their
reason, a JSON whose G_f is not its folder's refused, the summary file, the stamp, the answer's numbers, the
figure, and the script's refusal of bad arguments."""

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the studies package
sys.path.insert(0, str(ROOT / "py"))
from studies import fracture_energy as F  # noqa: E402

CODE, PHYSICS = "abc1234", "0123456789ab"
STAMP = re.compile(r"^Runs: code [^,]+, physics [0-9a-f]{12}\.")  # tools/stale-pages.sh
#: per model and test: the Table-1 strength [Pa] and the fractions a_n, a_s it loses per unit of G_f,n, G_f,s
#: removed: strength = base (1 - a_n (1 - f_n) - a_s (1 - f_s)); multiples of 0.004, so that no change ends on a 5
LAWS = {
    ("flexible", "uniaxial"): (180e6, 0.02, 0.3),
    ("flexible", "tension"): (11.4e6, 0.12, 0.008),
    ("flexible", "brazilian"): (10.0e6, 0.08, 0.06),
    ("flexible", "biaxial"): (262e6, 0.02, 0.24),
    ("rigid", "uniaxial"): (150e6, 0.04, 0.4),
    ("rigid", "tension"): (10.2e6, 0.04, 0.004),
    ("rigid", "brazilian"): (10.5e6, 0.004, 0.004),
    ("rigid", "biaxial"): (227e6, 0.008, 0.3),
}
KEY = {"uniaxial": "peak_stress", "biaxial": "peak_stress", "tension": "tensile_strength_direct"}
KEY["brazilian"] = "tensile_strength_indirect"
#: the table's values of 0.75, 0.5, 0.25 x Table 1 (66.1, 2078.7 N/m), as the campaign writes them
GF = {0.75: (49.575, 1559.02), 0.5: (33.05, 1039.35), 0.25: (16.525, 519.675)}
MISSING = ("gfn-0.75", "flexible", "tension")
NOT_ESTABLISHED = ("gfs-0.5", "rigid", "biaxial")
NO_STRENGTH = ("gfboth-0.25", "rigid", "brazilian")


def energies(variant):
    if variant == "gf-1":
        return 66.1, 2078.7
    way, s = variant[2:].split("-")
    n, sh = GF[float(s)]
    return (n if way in ("both", "n") else 66.1), (sh if way in ("both", "s") else 2078.7)


def value(model, test, variant):
    base, an, as_ = LAWS[model, test]
    n, s = energies(variant)
    return base * (1 - an * (1 - n / 66.1) - as_ * (1 - s / 2078.7))


def lab_json(model, test, variant, steps=50000, **over):
    """A lab test's JSON as the scripts write it (the fields the page reads)."""
    n, s = energies(variant)
    sigma = value(model, test, variant)
    d = {
        "test": test,
        "params": {"model": model, "law": "bilinear", "seed": 1, "gfn": n, "gfs": s, "control": "adaptive"},
        "material": {"law": "bilinear", "gfn": n, "gfs": s},
        "steps": steps,
        "wall_time_s": 90.0,
        "stop": "load below 0.7 x peak",
        "stop_reason": "load_drop",
        "stop_after_peak": True,
        "not_a_strength": "",
        "peak_stress": sigma,
        "quasi_static": {
            "established": True,
            "method": "adaptive: fast pass at 4 x, hold, slow pass at 0.5 x the rate (1/64 of the source's rate)",
            "hold": {"end": "settled", "lower_bound": 0.93 * sigma},
        },
    }
    d[KEY[test]] = sigma
    if test == "biaxial":
        d["confinement"] = 10e6
    d.update(over)
    return d


def write(root, model, test, variant, d):
    folder = root / "fracture-energy" / variant / model / test
    folder.mkdir(parents=True, exist_ok=True)
    (folder / f"{test}.json").write_text(json.dumps(d))


@pytest.fixture
def runs(tmp_path):
    """The campaign's 80 jobs less one missing, one not established and one without a crack at its peak."""
    root = tmp_path / "runs"
    for variant, _, _ in F.variants():
        for model in F.MODELS:
            for i, (test, _, _) in enumerate(F.STRENGTHS):
                job = (variant, model, test)
                if job == MISSING:
                    continue
                d = lab_json(model, test, variant, steps=10000 * (i + 1) + (1 if model == "rigid" else 0))
                if job == NOT_ESTABLISHED:
                    d["quasi_static"] = dict(d["quasi_static"], established=False, why="the hold did not settle")
                if job == NO_STRENGTH:
                    d["not_a_strength"] = "no crack at the peak"
                write(root, model, test, variant, d)
    return root


def row(text, label):
    return next(l for l in text.splitlines() if l.startswith(f"| {label} |"))


def test_collect_reads_every_job(runs):
    recs = F.collect(str(runs))
    assert len(recs) == 80
    assert sum(r.found for r in recs) == 79
    assert sum(r.strength is not None for r in recs) == 77
    r = next(r for r in recs if (r.variant, r.model, r.test) == ("gfs-0.75", "flexible", "uniaxial"))
    assert (r.gfn, r.gfs, r.way, r.scale) == (66.1, 1559.02, "s", 0.75)
    assert r.path == "fracture-energy/gfs-0.75/flexible/uniaxial/uniaxial.json"
    assert r.strength == pytest.approx(180e6 * (1 - 0.3 * 0.25), rel=1e-5)
    # the campaign's folder itself as the root
    again = F.collect(str(runs / "fracture-energy"))
    assert [x.strength for x in again] == [x.strength for x in recs]


def test_table_numbers_and_changes(runs):
    recs = F.collect(str(runs))
    t = F.table(recs, "flexible")
    # Table 1: no change; steps in the order sigma_c, sigma_t,dir, sigma_t,ind, sigma_1
    assert row(t, "Table 1 (scale 1)") == (
        "| Table 1 (scale 1) | 66.1 | 2078.7 | 180.00 | 11.40 | 10.00 | 262.00 | 10000 / 20000 / 30000 / 40000 |"
    )
    # both at 0.5: 1 - 0.5 (0.02 + 0.3) = 0.84 -> -16.0 %; tension 1 - 0.5 (0.128) -> -6.4 %;
    # Brazilian 1 - 0.5 (0.14) -> -7.0 %; biaxial 1 - 0.5 (0.26) -> -13.0 %
    assert row(t, "both × 0.5") == (
        "| both × 0.5 | 33.05 | 1039.35 | 151.20 (−16.0 %) | 10.67 (−6.4 %) | 9.30 (−7.0 %) | 227.94 (−13.0 %) "
        "| 10000 / 20000 / 30000 / 40000 |"
    )
    # G_f,s alone at 0.75 (read as 1559.02 N/m): -0.25 x 0.3 = -7.5 %, tension -0.2 %, Brazilian -1.5 %, biaxial -6.0 %
    assert row(t, "G_f,s × 0.75") == (
        "| G_f,s × 0.75 | 66.1 | 1559.02 | 166.50 (−7.5 %) | 11.38 (−0.2 %) | 9.85 (−1.5 %) | 246.28 (−6.0 %) "
        "| 10000 / 20000 / 30000 / 40000 |"
    )
    # G_f,n alone at 0.25: -1.5 %, -9.0 %, -6.0 %, -1.5 %
    assert "| G_f,n × 0.25 | 16.525 | 2078.7 | 177.30 (−1.5 %) | 10.37 (−9.0 %) | 9.40 (−6.0 %) | 258.07 (−1.5 %)" in t
    # the rows in order: Table 1, both, G_f,n, G_f,s at 0.75, 0.5, 0.25
    labels = [l.split(" | ")[0][2:] for l in t.splitlines() if l.startswith("| ") and "[" not in l]
    assert labels[:5] == ["Table 1 (scale 1)", "both × 0.75", "both × 0.5", "both × 0.25", "G_f,n × 0.75"]
    assert len(labels) == 10


def test_missing_and_not_established_are_dashes_with_reasons(runs):
    recs = F.collect(str(runs))
    flex, rigid = F.table(recs, "flexible"), F.table(recs, "rigid")
    r = row(flex, "G_f,n × 0.75")
    assert r.split(" | ")[4] == "– (1)"  # the sigma_t,dir cell
    assert "/ – /" in r  # no steps without a run
    assert "(1) G_f,n × 0.75, σ_t,dir: no run (fracture-energy/gfn-0.75/flexible/tension/tension.json missing)" in flex
    r = row(rigid, "G_f,s × 0.5")
    assert r.split(" | ")[6] == "– (2)" and "40001 |" in r  # sigma_1: not established, its steps still shown
    assert "(2) G_f,s × 0.5, σ_1: no quasi-static evidence (adaptive: " in rigid
    assert rigid.rstrip().endswith("the hold did not settle")
    r = row(rigid, "both × 0.25")
    assert r.split(" | ")[5] == "– (1)"
    assert "(1) both × 0.25, σ_t,ind: no crack at the peak" in rigid
    # no number is printed for them anywhere in the cells
    value_0_25 = F.mpa(value("rigid", "brazilian", "gfboth-0.25"))
    assert value_0_25 not in rigid
    recs_by = {(x.variant, x.model, x.test): x for x in recs}
    assert recs_by[NOT_ESTABLISHED].strength is None and recs_by[NOT_ESTABLISHED].established is False
    assert recs_by[NO_STRENGTH].reading == pytest.approx(value("rigid", "brazilian", "gfboth-0.25"))


def test_no_evidence_recorded_is_no_strength(runs):
    d = lab_json("flexible", "uniaxial", "gf-1")
    del d["quasi_static"]
    write(runs, "flexible", "uniaxial", "gf-1", d)
    recs = F.collect(str(runs))
    r = next(r for r in recs if (r.variant, r.model, r.test) == ("gf-1", "flexible", "uniaxial"))
    assert r.strength is None and "no quasi-static evidence recorded" in r.reason
    # without the Table-1 run, the flexible sigma_c changes are not measured
    assert F.change(recs, "gfboth-0.5", "flexible", "uniaxial") is None
    assert "| both × 0.5 | 33.05 | 1039.35 | 151.20 | " in F.table(recs, "flexible")


@pytest.mark.parametrize(
    "over, message",
    [
        (
            {"gfn": 66.1},
            r"G_f,n = 66.1 N/m in its JSON, but the folder gfn-0.5 means 33.05 N/m \(0.5 × Table 1's 66.1\)",
        ),
        ({"gfs": 1039.35}, r"G_f,s = 1039.35 N/m in its JSON, but the folder gfn-0.5 means 2078.7 N/m"),
    ],
)
def test_fracture_energy_mismatch_is_refused(runs, over, message):
    d = lab_json("rigid", "tension", "gfn-0.5")
    d["params"].update(over)
    d["material"].update(over)
    write(runs, "rigid", "tension", "gfn-0.5", d)
    with pytest.raises(ValueError, match=message) as e:
        F.collect(str(runs))
    assert "gfn-0.5/rigid/tension/tension.json" in str(e.value)


def test_params_against_material_and_other_mismatches(runs):
    d = lab_json("rigid", "tension", "gfn-0.5")
    d["material"]["gfn"] = 66.1  # the run's resolved set is not what its params say
    write(runs, "rigid", "tension", "gfn-0.5", d)
    with pytest.raises(ValueError, match=r"G_f,n 33.05 N/m in its params, 66.1 N/m in its material"):
        F.collect(str(runs))
    d = lab_json("rigid", "tension", "gfn-0.5")
    d["params"]["gfn"] = None  # a run at the defaults: the material's value counts
    write(runs, "rigid", "tension", "gfn-0.5", d)
    assert any(r.gfn == 33.05 for r in F.collect(str(runs)) if r.variant == "gfn-0.5")
    d["params"]["model"] = "flexible"
    write(runs, "rigid", "tension", "gfn-0.5", d)
    with pytest.raises(ValueError, match="the folder says"):
        F.collect(str(runs))
    d = lab_json("rigid", "biaxial", "gf-1", confinement=30e6)
    write(runs, "rigid", "biaxial", "gf-1", d)
    with pytest.raises(ValueError, match="confinement 30000000.0 Pa"):
        F.collect(str(runs))


def test_summary_numbers(runs):
    s = " ".join(F.summary(F.collect(str(runs))))
    assert s.startswith("77 of the 80 runs are strengths")
    # together to 0.25: flexible -0.75 (0.32) = -24.0 %, rigid -0.75 (0.44) = -33.0 %; tension -9.6 / -3.3 %;
    # Brazilian -10.5 % / not measured (the rigid run is no strength); biaxial -19.5 / -23.1 %
    assert "G_f,n 66.1 → 16.525 N/m, G_f,s 2078.7 → 519.675 N/m" in s
    assert (
        "σ_c flexible −24.0 %, rigid −33.0 %; σ_t,dir flexible −9.6 %, rigid −3.3 %; "
        "σ_t,ind flexible −10.5 %, rigid not measured; σ_1 flexible −19.5 %, rigid −23.1 %" in s
    )
    assert "less sensitive than the rigid one in σ_c and σ_1; more sensitive in σ_t,dir;" in s
    assert "its sensitivity in σ_t,ind is not measured." in s
    # alone at 0.25
    assert "Each alone at 0.25 (the changes with G_f,n alone / G_f,s alone): σ_c depends" in s
    assert "σ_c depends mostly on G_f,s (flexible −1.5 / −22.5, rigid −3.0 / −30.0 %)" in s
    assert "σ_t,dir depends mostly on G_f,n (flexible −9.0 / −0.6, rigid −3.0 / −0.3 %)" in s
    assert (
        "σ_t,ind depends on both in the flexible model and on neither (each below 1 %) in the rigid one "
        "(flexible −6.0 / −4.5, rigid −0.3 / −0.3 %)" in s
    )
    assert "σ_1 depends mostly on G_f,s (flexible −1.5 / −18.0, rigid −0.6 / −22.5 %)" in s
    # the statement: sigma_c 180 (1 - 0.32 (1 - s)) = 150 at s = 1 - (1/6)/0.32 = 0.479;
    # sigma_1 262 (1 - 0.26 (1 - s)) = 227 at s = 0.486; sigma_t,dir 11.4 x 0.904 = 10.31 MPa, +1.0 % over 10.2;
    # sigma_t,ind 10.0 < 10.5
    assert "σ_c 180.00 vs 150.00 MPa, the flexible one down to the rigid one's at ≈ 0.48 × its energies" in s
    assert "σ_1 262.00 vs 227.00 MPa, the flexible one down to the rigid one's at ≈ 0.49 × its energies" in s
    assert "σ_t,dir 11.40 vs 10.20 MPa, the flexible one still +1.0 % above it at 0.25 × its energies" in s
    assert "σ_t,ind 10.00 vs 10.50 MPa: the flexible model is not the stronger at Table 1's energies" in s
    assert "gives the rigid model's Table-1 σ_c and σ_1 from lower fracture energies" in s
    assert "would need less than 0.25 × them for σ_t,dir" in s
    assert "not for σ_t,ind, where it is not the stronger to begin with." in s


def test_match_scale_and_dependence():
    assert F.dependence(-0.4, -0.9) == "neither"
    assert F.dependence(-3.0, -5.0) == "both"
    assert F.dependence(-3.0, -6.5) == "G_f,s"
    assert F.dependence(-8.0, 0.5) == "G_f,n"
    assert F.dependence(None, -5.0) is None
    recs = [
        F.Run("gf-1", None, 1.0, "flexible", "uniaxial", "", strength=100.0),
        F.Run("gf-1", None, 1.0, "rigid", "uniaxial", "", strength=90.0),
        F.Run("gfboth-0.75", "both", 0.75, "flexible", "uniaxial", "", strength=None),  # a gap: 1 to 0.5
        F.Run("gfboth-0.5", "both", 0.5, "flexible", "uniaxial", "", strength=80.0),
    ]
    kind, s = F.match_scale(recs, "uniaxial")
    assert kind == "reached" and s == pytest.approx(0.75)
    assert F.match_scale(recs[:2], "uniaxial") == ("not measured", None)
    assert F.match_scale(recs[:1], "uniaxial") == ("not measured", None)


def test_page_json_and_figure(runs, tmp_path):
    out = tmp_path / "docs" / "studies" / "fracture-energy.md"
    page, png, text = F.write_page(str(runs), str(out), CODE, PHYSICS)
    assert Path(png) == tmp_path / "docs" / "img" / "fracture-energy.png"
    assert Path(png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    lines = out.read_text(encoding="utf-8").splitlines()
    assert lines[0] == "# The bilinear sets' dependence on the contact fracture energies"
    # the stamp right after the question and answer, the first such line (tools/stale-pages.sh)
    stamps = [i for i, l in enumerate(lines) if STAMP.match(l)]
    assert lines[stamps[0]] == f"Runs: code {CODE}, physics {PHYSICS}."
    assert lines[stamps[0] - 2].startswith("**Answer.**") and lines[stamps[0] - 4].startswith("**Question.**")
    assert lines[stamps[0] + 2] == "```sh"
    assert "scripts/campaign.py scripts/tables/fracture-energy.txt" in lines[stamps[0] + 3]
    assert lines[stamps[0] + 4].startswith("python3 studies/scripts/fracture_energy.py runs=")
    assert f"code={CODE} physics={PHYSICS}" in lines[stamps[0] + 4]
    assert "Campaign: 79 of the 80 runs found, 2.0 h of job time" in text
    assert "## The flexible model" in text and "## The rigid model" in text
    assert "(../img/fracture-energy.png)" in text
    summary = json.loads((tmp_path / "docs" / "studies" / "fracture-energy.json").read_text(encoding="utf-8"))
    assert (summary["page"], summary["code"], summary["physics"]) == ("fracture-energy.md", CODE, PHYSICS)
    assert summary["table1"] == {"gfn": 66.1, "gfs": 2078.7}
    assert len(summary["runs"]) == 80
    by = {(r["variant"], r["model"], r["test"]): r for r in summary["runs"]}
    r = by["gfboth-0.5", "flexible", "uniaxial"]
    assert r["path"] == "fracture-energy/gfboth-0.5/flexible/uniaxial/uniaxial.json"
    assert (r["gfn"], r["gfs"], r["steps"], r["established"]) == (33.05, 1039.35, 10000, True)
    assert r["strength"] == pytest.approx(151.2e6) and r["change"] == pytest.approx(-16.0)
    assert by["gf-1", "rigid", "uniaxial"]["change"] is None
    miss = by[MISSING]
    assert (miss["found"], miss["strength"], miss["steps"]) == (False, None, None)
    assert miss["path"] == "fracture-energy/gfn-0.75/flexible/tension/tension.json"
    bad = by[NOT_ESTABLISHED]
    assert (bad["strength"], bad["established"]) == (None, False) and bad["reading"] == pytest.approx(
        value("rigid", "biaxial", "gfs-0.5")
    )
    assert summary["summary"] == F.summary(F.collect(str(runs)))


def run_script(*args):
    return subprocess.run(
        [sys.executable, str(ROOT / "studies" / "scripts" / "fracture_energy.py"), *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )


def test_script_writes_the_page(runs, tmp_path):
    out = tmp_path / "page.md"
    png = tmp_path / "fig.png"
    res = run_script(f"runs={runs}", f"out={out}", f"code={CODE}", f"physics={PHYSICS}", f"png={png}")
    assert res.returncode == 0, res.stderr
    assert out.exists() and (tmp_path / "page.json").exists() and png.exists()
    assert f"Runs: code {CODE}, physics {PHYSICS}." in res.stdout


@pytest.mark.parametrize(
    "args, message",
    [
        ([f"physics={PHYSICS}"], "code= is missing"),
        ([f"code={CODE}"], "physics= is missing"),
        ([f"code={CODE}", "physics=0123456789AB"], "physics='0123456789AB' is not 12 hex digits"),
        ([f"code={CODE}", "physics=12345"], "physics='12345' is not 12 hex digits"),
        ([f"code={CODE}", f"physics={PHYSICS}", "runs=/nonexistent/runs"], "runs='/nonexistent/runs': no such folder"),
        ([f"code={CODE}", f"physics={PHYSICS}", "colour=red"], "unknown argument 'colour=red'"),
    ],
)
def test_script_refuses_bad_arguments(tmp_path, args, message):
    out = tmp_path / "page.md"
    res = run_script(f"out={out}", *args)
    assert res.returncode != 0 and message in res.stderr
    assert not out.exists()


def test_no_run_at_all_is_refused(tmp_path):
    (tmp_path / "runs").mkdir()
    with pytest.raises(SystemExit, match="no run of the fracture-energy campaign"):
        F.write_page(str(tmp_path / "runs"), str(tmp_path / "page.md"), CODE, PHYSICS)
    assert not (tmp_path / "page.md").exists()
