# SPDX-License-Identifier: GPL-2.0-or-later
"""vgcm.evidence: every result says how quasi-static it is, against the committed reference or its own holds."""

import json
import sys
from pathlib import Path

import pytest

from vgcm import config, evidence, jobs

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))
import reference  # noqa: E402

from test_lab_scripts import SMALL, yade  # noqa: E402


def test_the_table_is_the_committed_reference_s():
    """py/vgcm/reference_errors.json is bench/reference as it is (python3 bench/reference.py errors)."""
    got = json.loads(json.dumps(reference.errors(reference.load_cases()), sort_keys=True))
    assert evidence.reference() == got


def test_the_default_main_job_is_checked_on_its_own_case():
    p = config.defaults("uniaxial")
    qs = evidence.check("uniaxial", p)
    case = evidence.reference()["uniaxial-flexible-brittle-s1"]
    assert qs["reference"] == "this case" and qs["this_case"]["seed"] == 1
    run = next(r for r in case["runs"] if r["control"] == "constant" and r["rate"] == p["rate"])
    assert qs["this_case"]["error"] == run["error"] > 0.04  # the default reads high
    assert qs["this_case"]["bracket"] == case["bracket"]
    seeds = sorted(c["seed"] for c in qs["cases"])
    assert seeds == [1, 2, 3, 4]
    lo, hi = qs["error_range"]
    assert lo <= qs["this_case"]["error"] <= hi
    text = evidence.line(qs)
    assert "126.92-127.56 MPa" in text and "+4.34 %" in text


def test_another_seed_or_confinement_reads_the_set_s_cases():
    qs = evidence.check("biaxial", dict(config.defaults("biaxial"), seed=7), confinement=10e6)
    assert qs["reference"] == "this test and set, other seeds" and qs["this_case"] is None
    assert {c["case"] for c in qs["cases"]} == {"biaxial-flexible-brittle-s1-p10MPa"}


@pytest.mark.parametrize(
    "change, why",
    [
        (dict(width=0.04), "width not at the default"),
        (dict(damping=0.5), "damping not at the default"),
        (dict(kn=1e13), "kn not at the default"),
        (dict(rate=1e-9), "no reference case of this test, set and confinement at this rate"),
    ],
)
def test_a_run_off_the_reference_says_it_is_unchecked_and_why(change, why):
    qs = evidence.check("uniaxial", dict(config.defaults("uniaxial"), **change))
    assert qs["reference"] == "unchecked" and why in qs["why"]
    assert "unchecked" in evidence.line(qs)


def test_a_bracket_that_could_not_be_made_is_no_result():
    record = {"bracket": {"lower": None, "upper": 130e6, "why": "no stable hold"}, "end": "10 holds"}
    qs = evidence.check("uniaxial", dict(config.defaults("holds")), record)
    assert qs["established"] is False and qs["why"] == "10 holds"
    assert "NOT ESTABLISHED" in evidence.line(qs)
    data = {"steps": 1, "stop": "x", "stop_after_peak": True, "peak_stress": 1.0, "quasi_static": qs}
    assert jobs.failure(data).startswith("no quasi-static evidence")
    ok = evidence.check("uniaxial", dict(config.defaults("holds")), {"bracket": {"lower": 1.0, "upper": 2.0}})
    assert ok["established"] is True and ok["bracket"] == [1.0, 2.0]


def test_a_lab_run_carries_its_evidence_in_the_json_and_on_stdout(tmp_path):
    out = yade("uniaxial.py", SMALL + [f"OUT={tmp_path}/u", "plots=False"], tmp_path)
    data = json.loads((tmp_path / "u" / "uniaxial.json").read_text())
    qs = data["quasi_static"]
    assert qs["method"] == "constant rate, 1/16 of the source's rate" and qs["reference"] == "unchecked"
    assert "ramp_steps, sample_every, width, height" in qs["why"] and "speed_at_peak" in qs
    assert "quasi-static: unchecked" in out
