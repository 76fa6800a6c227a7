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


#: an adaptive run's record as vgcm.adaptive.Adaptive keeps it (the fields the evidence reads)
SETTLED = {"hold_end": "settled", "hold_load": [125.6e6, 124.3e6], "hold_strain": 5.25e-3, "hold_steps": 5560}


def test_the_default_main_job_is_checked_on_its_own_case():
    """The default control is adaptive; the main job (flexible brittle, seed 1) carries the error of the
    reference's adaptive run of its own case at the same settings, and its hold's relaxed load as a lower bound."""
    p = config.defaults("uniaxial")
    assert p["control"] == "adaptive"
    qs = evidence.check("uniaxial", p, dict(SETTLED, fallbacks=[], late_peak=None))
    case = evidence.reference()["uniaxial-flexible-brittle-s1"]
    run = next(
        r for r in case["runs"] if r["control"] == "adaptive" and r["settings"] == evidence.settings("adaptive", p)
    )
    assert qs["reference"] == "this case" and qs["this_case"]["seed"] == 1
    assert qs["this_case"]["error"] == run["error"] and qs["this_case"]["bracket"] == case["bracket"]
    assert sorted(c["seed"] for c in qs["cases"]) == [1, 2, 3, 4]
    assert qs["established"] is True and qs["hold"]["lower_bound"] == 124.3e6 and qs["fallbacks"] == 0
    text = evidence.line(qs)
    assert "126.92-127.56 MPa" in text and "its hold settled at 124.30 MPa (a lower bound)" in text


def test_the_constant_rate_is_checked_on_its_own_case():
    p = dict(config.defaults("uniaxial"), control="constant")
    qs = evidence.check("uniaxial", p)
    case = evidence.reference()["uniaxial-flexible-brittle-s1"]
    assert qs["reference"] == "this case" and qs["this_case"]["seed"] == 1
    run = next(r for r in case["runs"] if r["control"] == "constant" and r["rate"] == p["rate"])
    assert qs["this_case"]["error"] == run["error"] > 0.04  # the constant rate reads high
    assert qs["this_case"]["bracket"] == case["bracket"]
    assert sorted(c["seed"] for c in qs["cases"]) == [1, 2, 3, 4]
    lo, hi = qs["error_range"]
    assert lo <= qs["this_case"]["error"] <= hi
    text = evidence.line(qs)
    assert "126.92-127.56 MPa" in text and "+4.34 %" in text


def test_an_adaptive_run_at_other_settings_is_unchecked_and_says_which():
    p = dict(config.defaults("uniaxial"), fast=3.0)
    qs = evidence.check("uniaxial", p, SETTLED)
    assert qs["reference"] == "unchecked" and qs["why"] == "fast not at the settings of the reference runs"
    assert qs["established"] is True  # its own hold still stands
    assert "unchecked" in evidence.line(qs) and "124.30 MPa" in evidence.line(qs)


@pytest.mark.parametrize(
    "record, why",
    [
        (dict(SETTLED, late_peak="the peak came within the restart ramp"), "the peak came within the restart ramp"),
        ({"hold_end": None}, "the run ended before a hold (the fast pass confirmed no peak)"),
    ],
)
def test_an_adaptive_run_without_a_settled_hold_is_no_result(record, why):
    qs = evidence.check("uniaxial", config.defaults("uniaxial"), record)
    assert qs["established"] is False and qs["why"] == why
    assert "NOT ESTABLISHED" in evidence.line(qs)
    data = {"steps": 1, "stop": "x", "stop_after_peak": True, "peak_stress": 1.0, "quasi_static": qs}
    assert jobs.failure(data).startswith("no quasi-static evidence")


def test_another_seed_or_confinement_reads_the_set_s_cases():
    p = dict(config.defaults("biaxial"), seed=7, control="constant")
    qs = evidence.check("biaxial", p, confinement=10e6)
    assert qs["reference"] == "this test and set, other seeds" and qs["this_case"] is None
    assert {c["case"] for c in qs["cases"]} == {"biaxial-flexible-brittle-s1-p10MPa"}


@pytest.mark.parametrize(
    "change, why",
    [
        (dict(width=0.04), "width not at the default"),
        (dict(damping=0.5), "damping not at the default"),
        (dict(kn=1e13), "kn not at the default"),
        (dict(rate=1e-9), "no reference case of this test, set, confinement at this rate"),
    ],
)
def test_a_run_off_the_reference_says_it_is_unchecked_and_why(change, why):
    qs = evidence.check("uniaxial", dict(config.defaults("uniaxial"), control="constant", **change))
    assert qs["reference"] == "unchecked" and why in qs["why"]
    assert "unchecked" in evidence.line(qs)


def test_a_brazilian_run_reads_the_cases_of_its_own_platen_law():
    """The platen law changes the disc's strength: a run is checked on the reference cases of its own law only."""
    p = dict(config.defaults("brazilian"), control="constant")
    cases = {
        n: c
        for n, c in evidence.reference().items()
        if c["test"] == "brazilian" and c["model"] == p["model"] and c["law"] == p["law"]
    }
    for law in ("frictional", "material"):
        mine = [
            n
            for n, c in cases.items()
            if c["platen_law"] == law and any(r["control"] == "constant" and r["rate"] == p["rate"] for r in c["runs"])
        ]
        qs = evidence.check("brazilian", dict(p, platen_law=law))
        if not mine:
            assert qs["reference"] == "unchecked" and "platen law" in qs["why"]
            continue
        assert qs["reference"] == "this case" and {c["case"] for c in qs["cases"]} == set(mine)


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
    assert qs["method"].startswith("adaptive: fast pass at 4 x") and qs["reference"] == "unchecked"
    assert "ramp_steps, sample_every, width, height" in qs["why"] and "speed_at_peak" in qs
    assert qs["established"] is True and qs["hold"]["end"] == "settled"
    assert qs["hold"]["lower_bound"] == data["control"]["hold_load"][1] < data["peak_stress"]
    failed = sum(f["steps"] for f in data["control"]["fallbacks"])  # the steps of failed attempts count too
    assert sum(qs["phases"].values()) + failed == data["steps"]
    assert "quasi-static: unchecked" in out and "(a lower bound)" in out
