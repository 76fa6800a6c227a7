# SPDX-License-Identifier: GPL-2.0-or-later
"""bench/reference.py: the error against a bracket, the curves kept small, the narrowest bracket chosen, and
the committed reference itself (bench/reference/): every bracket consistent with its holds."""

import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))
import reference  # noqa: E402

from vgcm.brackets import bracket  # noqa: E402


def test_error_against_the_bracket():
    assert reference.error_vs(133.1, 126.9, 127.6) == pytest.approx(5.5 / 127.6)
    assert reference.error_vs(127.0, 126.9, 127.6) == 0.0
    assert reference.error_vs(120.0, 126.9, 127.6) == pytest.approx(-6.9 / 126.9)
    assert reference.error_vs(1.0, None, 2.0) is None


def test_overlapping_holds_give_the_interval_between():
    assert reference.interval({"lower": 129.80, "upper": 129.50}) == (129.50, 129.80)
    assert reference.interval({"lower": 126.9, "upper": 127.6}) == (126.9, 127.6)
    assert reference.interval({"lower": None, "upper": 127.6}) == (None, 127.6)


def test_downsampled_curves_stay_small(tmp_path):
    rows = ["step,eps_a,eps_l,load,unbalanced"] + [
        f"{20 * i},{i * 1e-7:.10g},{-i * 2e-8:.10g},{(1000 - abs(i - 700)) * 1e5:.10g},0.1" for i in range(12000)
    ]
    (tmp_path / "u.csv").write_text("\n".join(rows) + "\n")
    c = reference.downsample(tmp_path / "u.csv")
    assert set(c) == {"step", "eps_a", "eps_l", "load"}
    assert len(c["load"]) <= reference.MAX_ROWS + 2 and max(c["load"]) == 1000 * 1e5  # the peak row kept
    assert c["step"][-1] == 20 * 11999 and len(json.dumps(c)) < 20_000


def _job(work, name, test, params, data, seed=1):
    out = work / name
    out.mkdir(parents=True)
    (out / f"{test}.json").write_text(json.dumps(data))
    (out / f"{test}.csv").write_text("step,eps_a,eps_l,load\n0,0,0,0\n20,1e-4,-2e-5,1e6\n")
    return {
        "key": name,
        "test": test,
        "seed": seed,
        "params": {k: repr(v) for k, v in params.items()},
        "out": str(out),
        "status": "ok",
        "message": "",
    }


def test_collect_takes_the_bracket_of_the_slowest_base(tmp_path, monkeypatch):
    monkeypatch.setattr(reference, "REFERENCE", str(tmp_path / "ref"))
    work = tmp_path / "w"
    common = {"steps": 100, "peak_strain": 3e-4, "E": 2e10, "nu": 0.2, "cracks": {"tensile": 1, "shear": 0}}

    def bracket_run(rate, lo, hi):
        return dict(
            common,
            params={"rate": rate},
            tensile_strength_direct=hi,
            control={
                "bracket": {"lower": lo, "upper": hi, "width": (hi - lo) / (0.5 * (hi + lo)), "why": ""},
                "end": "x",
                "base_steps": 90,
                "hold_steps": 10,
                "base_peak": [hi, 3e-4],
                "holds": [{"level": 3e-4, "strain": 3e-4, "outcome": "stable", "start_load": lo, "end_load": lo}],
            },
        )

    recs = [
        _job(
            work,
            "b128",
            "tension",
            {"control": "bracket", "rate": 4.8828125e-9},
            bracket_run(4.8828125e-9, 8.5e6, 8.77e6),
        ),
        _job(
            work,
            "b512",
            "tension",
            {"control": "bracket", "rate": 1.220703125e-9},
            bracket_run(1.220703125e-9, 8.5e6, 8.6e6),
        ),
        _job(
            work,
            "d",
            "tension",
            {"control": "constant", "rate": 9.765625e-9},
            dict(common, params={"rate": 9.765625e-9}, tensile_strength_direct=8.9e6),
        ),
    ]
    (work / "journal.jsonl").write_text("\n".join(json.dumps(r) for r in recs) + "\n")
    cases = reference.collect([(str(work), "v1")])
    c = cases["tension-flexible-brittle-s1"]
    assert c["bracket"]["upper"] == 8.6e6 and c["base"]["rate_label"] == "1/512"
    assert [o["rate_label"] for o in c["other_brackets"]] == ["1/128"]
    d = [r for r in c["runs"] if r["rate_label"] == "1/64"][0]
    assert d["error_vs_bracket"] == pytest.approx(0.3e6 / 8.6e6)
    assert "| tension-flexible-brittle-s1 | 8.50–8.60 |" in reference.table(reference.load_cases(tmp_path / "ref"))


def test_a_brazilian_case_is_named_by_its_platen_law(tmp_path, monkeypatch):
    """A Brazilian run's case is that of the platen law the run had (its JSON's parameters; 'frictional' before
    the option existed), whatever its table says; the compact table carries the law."""
    monkeypatch.setattr(reference, "REFERENCE", str(tmp_path / "ref"))
    work = tmp_path / "w"
    run = {"steps": 100, "peak_strain": 2e-3, "cracks": {"tensile": 1, "shear": 0}}
    recs = [
        _job(
            work,
            "m",
            "brazilian",
            {"rate": 2.44140625e-9},
            dict(run, params={"rate": 2.44140625e-9, "platen_law": "material"}, tensile_strength_indirect=6.3e6),
        ),
        _job(
            work,
            "f",
            "brazilian",
            {"rate": 2.44140625e-9},
            dict(run, params={"rate": 2.44140625e-9}, tensile_strength_indirect=6.0e6),
        ),
    ]
    (work / "journal.jsonl").write_text("\n".join(json.dumps(r) for r in recs) + "\n")
    cases = reference.collect([(str(work), "v1")])
    assert sorted(cases) == ["brazilian-flexible-brittle-s1", "brazilian-flexible-brittle-s1-material-platens"]
    assert cases["brazilian-flexible-brittle-s1-material-platens"]["platen_law"] == "material"
    assert [r["strength"] for r in cases["brazilian-flexible-brittle-s1"]["runs"]] == [6.0e6]
    assert (
        reference.case_name("uniaxial", "rigid", "bilinear", 2, platen_law="material") == "uniaxial-rigid-bilinear-s2"
    )
    data = {"test": "brazilian", "params": {"model": "rigid", "law": "bilinear", "seed": 3, "platen_law": "material"}}
    assert reference.case_of(data, "x") == "brazilian-rigid-bilinear-s3-material-platens"
    assert reference.case_of({"test": "brazilian"}, "x") == "x"


def test_the_committed_reference_is_consistent():
    """Each committed bracket is the one its holds give (vgcm.brackets.bracket), within its base run's peak."""
    cases = reference.load_cases()
    if not cases:
        pytest.skip("no committed reference in bench/reference/")
    for c in cases:
        b = c.get("bracket")
        if not b or b.get("base_peak") is None:  # no bracket, or a base run without a confirmed peak
            continue
        lo, hi, width, why = bracket(b["holds"], b["base_peak"] - b["load_shift"])
        assert (lo, hi, why) == (
            (b["lower"] - b["load_shift"]) if b["lower"] is not None else None,
            b["upper"] - b["load_shift"],
            b["why"],
        ), c["case"]
        assert hi <= b["base_peak"] - b["load_shift"]
        assert c["base"]["strength"] is None or abs(b["base_peak"] / c["base"]["strength"] - 1) < 1e-3
        assert len(json.dumps(c["base"]["curves"])) < 20_000, c["case"]


def test_moduli_of_a_linear_curve():
    """E and nu of a linear elastic curve (E = 25 GPa, nu = 0.25, then a drop) are the same over every range."""
    e = [i * 1e-5 for i in range(100)] + [1e-3]
    curves = {"eps_a": e, "eps_l": [-0.25 * x for x in e], "load": [25e9 * x for x in e[:-1]] + [1e6]}
    case = {"case": "uniaxial-x-s1", "test": "uniaxial", "base": {"E": 25e9, "nu": 0.25, "curves": curves}}
    row = reference.moduli([case]).splitlines()[-1]
    assert row == "| uniaxial-x-s1 | 25.00, 0.250 | 25.00, 0.250 | 25.00, 0.250 | 25.00, 0.250 |"


def test_the_elastic_part_is_small_dense_below_the_knee_and_ends_at_the_peak(tmp_path):
    rows = ["step,eps_a,eps_l,load"] + [
        f"{20 * i},{i * 1e-7:.10g},{-i * 2e-8:.10g},{(1000 - abs(i - 7000) / 7) * 1e5:.10g}" for i in range(12000)
    ]
    (tmp_path / "u.csv").write_text("\n".join(rows) + "\n")
    c = reference.elastic_part(tmp_path / "u.csv")
    assert len(c["load"]) <= reference.ELASTIC_ROWS + 2 and c["load"][-1] == max(c["load"]) == 1000 * 1e5
    below = sum(v < reference.ELASTIC_DENSE * 1000 * 1e5 for v in c["load"])
    assert below >= reference.ELASTIC_ROWS // 2  # two thirds of the rows where the elastic ranges lie
    E, nu = reference._fit(c, 0.02, 0.10, 1.0)
    assert E == pytest.approx((1e5 / 7) / 1e-7, rel=1e-9) and nu == pytest.approx(0.2, rel=1e-9)


@pytest.mark.parametrize("case", [c for c in reference.load_cases() if any(r.get("elastic") for r in c["runs"])])
def test_the_kept_pre_peak_curves_give_each_run_s_own_moduli(case):
    """The regression over the constant runs' own range (5-25 %, the definition of the code they ran) on the kept
    curve gives the E and nu they reported (the adaptive runs' are secants at rest)."""
    sign = -1.0 if case["test"] == "tension" else 1.0
    for r in case["runs"]:
        if r.get("elastic") and r.get("E") and r["control"] == "constant":
            E, nu = reference._fit(r["elastic"], 0.05, 0.25, sign)
            assert E == pytest.approx(r["E"], rel=5e-3) and nu == pytest.approx(r["nu"], rel=5e-3), r["rate_label"]


def test_the_default_run_of_a_case_is_today_s_default_control():
    """bench/reference.default_run: the run by the test's default control, rate and settings (the main job's case:
    the adaptive run of 49 363 steps, evidence.py's own check)."""
    from vgcm import evidence

    case = next(c for c in reference.load_cases() if c["case"] == "uniaxial-flexible-brittle-s1")
    run = reference.default_run(case)
    assert run["control"] == "adaptive" and run["steps"] == 49363
    assert run["settings"] == next(
        r["settings"] for r in evidence.reference()[case["case"]]["runs"] if r["steps"] == 49363
    )
    assert reference.default_run(dict(case, runs=[r for r in case["runs"] if r is not run])) is None
