# SPDX-License-Identifier: GPL-2.0-or-later
"""bench/adaptive.py: the jobs it runs and the numbers its report derives from their JSON files."""

import json
import os
import sys

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench"))
import adaptive  # noqa: E402
from vgcm.loading import BRAZILIAN_RATE, RATE  # noqa: E402


def _args(work, **kw):
    return adaptive._args([f"work={work}"] + [f"{k}={v}" for k, v in kw.items()])


def test_each_case_runs_default_half_rate_and_adaptive(tmp_path):
    a = _args(tmp_path)
    cs = adaptive.cases(a)
    assert len(cs) == 3 * 2 * 2 * 4 and cs[0][0] == 1 and cs[-1][0] == 3  # seed by seed
    for case in cs:
        js = adaptive.case_jobs(case, a["work"])
        test = case[3]
        default = BRAZILIAN_RATE if test == "brazilian" else RATE
        assert "rate" not in js["constant"].params and "control" not in js["constant"].params
        assert js["reference"].params["rate"] == pytest.approx(default / 2, rel=1e-15)
        assert js["adaptive"].params["control"] == "adaptive"
        assert ("confinement" in js["constant"].params) == (test == "biaxial")
        assert ("diameter" in js["constant"].params) == (test == "brazilian")
        assert len({j.key for j in js.values()}) == 3 and len({j.out for j in js.values()}) == 3
    keys = [j.key for c in cs for j in adaptive.case_jobs(c, a["work"]).values()]
    assert len(set(keys)) == len(keys)


def _write(job, **data):
    d = os.path.join(adaptive.ROOT, job.out)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, job.test + ".json"), "w") as f:
        json.dump(data, f)


def _write_curve(job, nu, n=60, peak_at=50):
    """A linear rising branch to the peak (sample peak_at), then a 10 % drop; eps_l = -nu eps_a."""
    d = os.path.join(adaptive.ROOT, job.out)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, job.test + ".csv"), "w") as f:
        f.write("eps_a,eps_l,load\n")
        for i in range(n):
            e = 1e-4 * i
            load = 25e9 * e if i <= peak_at else 25e9 * 1e-4 * peak_at * 0.9
            f.write(f"{e},{-nu * e},{load}\n")


def test_report_ratios_and_deviations(tmp_path):
    a = _args(tmp_path, seeds="1", models="flexible", laws="brittle", tests="uniaxial,brazilian")
    uni, bra = sorted(adaptive.cases(a), key=lambda c: c[3] != "uniaxial")
    ju, jb = adaptive.case_jobs(uni, a["work"]), adaptive.case_jobs(bra, a["work"])
    _write(ju["constant"], steps=50000, cpu_time_s=20.0, peak_stress=101e6, E=25.2e9, nu=0.2424)
    _write(ju["reference"], steps=100000, cpu_time_s=40.0, peak_stress=100e6, E=25.0e9, nu=0.24)
    _write(
        ju["adaptive"],
        steps=15000,
        cpu_time_s=6.0,
        peak_stress=100.5e6,
        E=25.1e9,
        nu=0.2406,
        control={"fallbacks": [{"steps": 100}]},
    )
    _write_curve(ju["constant"], 0.202)
    _write_curve(ju["reference"], 0.2)
    _write(jb["constant"], steps=40000, cpu_time_s=4.0, tensile_strength_indirect=6.2e6)
    _write(jb["reference"], steps=80000, cpu_time_s=8.0, tensile_strength_indirect=6.0e6)
    rows = adaptive.rows(a)
    assert [r["test"] for r in rows] == ["uniaxial"]  # the Brazilian case is not finished
    _write(jb["adaptive"], steps=20000, cpu_time_s=2.0, tensile_strength_indirect=6.12e6, control={"fallbacks": []})
    rows = {r["test"]: r for r in adaptive.rows(a)}
    u, b = rows["uniaxial"], rows["brazilian"]
    assert u["steps_ratio"] == pytest.approx(0.3) and b["steps_ratio"] == pytest.approx(0.5)
    assert u["strength_dev"]["constant"] == pytest.approx(0.01) and u["strength_dev"]["adaptive"] == pytest.approx(
        0.005
    )
    assert u["E_dev"]["adaptive"] == pytest.approx(0.004) and u["nu_dev"]["adaptive"] == pytest.approx(0.0025)
    assert u["fallbacks"] == 1 and u["accurate"] and u["cheap"]  # 0.5 % <= 1 %, 0.4 %, 0.25 % <= 0.5 %; 0.3 <= 1/3
    assert b["E_dev"]["adaptive"] is None and b["strength_dev"]["adaptive"] == pytest.approx(0.02)
    assert not b["accurate"] and not b["cheap"]
    text = adaptive.report(a)
    assert "| uniaxial | 1 | 0.30 (0.30–0.30) |" in text and "| 1 of 1 | 1 of 1 |" in text
    assert "steps default 90000, reference 180000, adaptive 35000 (0.39 of the default's)" in text
    assert "| flexible | brittle | 1 | 0.2000 (+1.00 %) | 0.2000 (+1.00 %) | +0.00 % |" in text  # the nu ranges


@pytest.mark.parametrize(
    "arg, name",
    [
        ("tests=uniaxal", "tests"),
        ("laws=plastic", "laws"),
        ("models=rigd", "models"),
        ("seeds=1,x", "seeds"),
        ("seeds=0", "seeds"),
        ("workers=0", "workers"),
    ],
)
def test_bad_arguments_are_refused_by_name(arg, name):
    with pytest.raises(SystemExit, match=f"bench/adaptive.py: {name} must be"):
        adaptive._args([arg])
