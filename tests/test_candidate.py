# SPDX-License-Identifier: GPL-2.0-or-later
"""bench/candidate.py: a loading control's campaign table on the reference cases and the verdict of its runs."""

import json
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))
import candidate  # noqa: E402
import reference  # noqa: E402


def test_the_table_covers_the_reference_cases():
    text = candidate.table("x", (1, 4), ("uniaxial", "tension"), {"control": "adaptive", "probe": 0.06})
    rows = [ln.split() for ln in text.splitlines() if ln.startswith("scripts/")]
    assert len(rows) == 2 * 2 * 4  # tests x seeds x (2 models x 2 laws)
    head = next(ln.split() for ln in text.splitlines() if ln.startswith("!SCRIPT"))
    assert head[-1] == "OUT" and "confinement" not in head and {"control", "probe"} <= set(head)
    assert "'runs/candidate-x/tension-rigid-bilinear-s4'" in text
    confined = candidate.table("x", (1,), ("biaxial",), {}, confined=True)
    outs = [ln.split()[-1] for ln in confined.splitlines() if ln.startswith("scripts/biaxial.py")]
    assert len(outs) == 8 and "'runs/candidate-x/biaxial-flexible-brittle-s1-p30MPa'" in outs


def test_the_verdict_of_a_run(tmp_path, monkeypatch):
    """Error against the bracket (0 inside), the tolerance 1 % + the half-width, E and nu against the base run's
    regression over 2-10 %, and the steps against the constant default's."""
    eps = [1e-4 * i for i in range(101)]
    base_curves = {"eps_a": eps, "eps_l": [-0.25 * e for e in eps], "load": [2e10 * e for e in eps]}
    base_curves["load"][-1] = 0.5 * base_curves["load"][-2]  # the drop after the peak
    case = {
        "case": "uniaxial-flexible-brittle-s1",
        "test": "uniaxial",
        "seed": 1,
        "bracket": {"lower": 100e6, "upper": 101e6, "width": 0.01},
        "base": {"curves": base_curves},
        "runs": [{"control": "constant", "rate_label": "1/64", "steps": 1000, "error_vs_bracket": 0.05}],
    }
    folder = tmp_path / "ref"
    folder.mkdir()
    (folder / "uniaxial-flexible-brittle-s1.json").write_text(json.dumps(case))
    monkeypatch.setattr(reference, "REFERENCE", str(folder))
    monkeypatch.setattr(reference, "load_cases", lambda folder=str(folder): [case])
    run = tmp_path / "work" / "uniaxial-flexible-brittle-s1"
    run.mkdir(parents=True)
    data = {"peak_stress": 102.515e6, "steps": 400, "E": 2e10 * 1.005, "nu": 0.25 * 1.03, "control": {}}
    (run / "uniaxial.json").write_text(json.dumps(data))
    (v,) = candidate.verdicts([str(tmp_path / "work")])
    assert v["error"] == pytest.approx(0.015) and v["tolerance"] == pytest.approx(0.01 + 0.5 / 101)
    assert v["E"] == pytest.approx(0.005) and v["nu"] == pytest.approx(0.03)
    assert v["steps"] / v["default_steps"] == 0.4 and v["default_error"] == 0.05
    assert not v["ok"]  # 1.5 % above the bracket (tolerance 1.495 %), and nu 3 % off (tolerance 2 %)
    data.update(peak_stress=101.5e6, nu=0.25 * 1.01)
    (run / "uniaxial.json").write_text(json.dumps(data))
    (v,) = candidate.verdicts([str(tmp_path / "work")])
    assert v["ok"] and "| uniaxial | 1–3 | 1 | 1 | 0.40 |" in candidate.judge([str(tmp_path / "work")])


def test_a_run_is_judged_on_the_case_its_parameters_name(tmp_path, monkeypatch):
    """A Brazilian run with material platens is judged on the material-platen case, whatever its folder says."""
    cases = [
        {
            "case": name,
            "test": "brazilian",
            "seed": 1,
            "bracket": {"lower": lo, "upper": lo * 1.002, "width": 0.002},
            "runs": [],
        }
        for name, lo in (("brazilian-rigid-brittle-s1", 6.24e6), ("brazilian-rigid-brittle-s1-material-platens", 6.5e6))
    ]
    monkeypatch.setattr(reference, "load_cases", lambda folder=None: cases)
    table = candidate.table("m", (1,), ("brazilian",), {"platen_law": "material"})
    assert "'runs/candidate-m/brazilian-rigid-brittle-s1-material-platens'" in table
    run = tmp_path / "work" / "brazilian-rigid-brittle-s1"
    run.mkdir(parents=True)
    params = {"model": "rigid", "law": "brittle", "seed": 1, "platen_law": "material"}
    (run / "brazilian.json").write_text(
        json.dumps(
            {"test": "brazilian", "params": params, "steps": 10, "tensile_strength_indirect": 6.5e6, "control": {}}
        )
    )
    (v,) = candidate.verdicts([str(tmp_path / "work")])
    assert v["case"] == "brazilian-rigid-brittle-s1-material-platens" and v["error"] == 0.0
