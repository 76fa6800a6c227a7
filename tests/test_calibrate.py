# SPDX-License-Identifier: GPL-2.0-or-later
"""vgcm.calibrate: the stand-in simulator (tests/fake_yade.py: analytic macro-properties of the
material keywords behind the lab scripts' interface) with a known optimum, recovered in a fixed
budget; failures during a search; resume; refused settings; and one real calibration step on
a tiny specimen (slow)."""

import json
import os
from pathlib import Path

import pytest

from vgcm import calibrate, jobs
from vgcm.material import TABLE1

ROOT = Path(__file__).resolve().parents[1]
FAKE = str(Path(__file__).with_name("fake_yade.py"))
BUILD = Path(os.environ.get("VGCM_BUILD_DIR", ROOT / "build"))

import importlib.util  # noqa: E402  (the stand-in's own response, for the targets)

_spec = importlib.util.spec_from_file_location("fake_yade", FAKE)
fake_yade = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(fake_yade)

#: the known optimum of the stand-in
TRUE = dict(kn=1.6e13, eta=0.34, mu=0.62, sigma_t=9.0e6, tau=41e6, gfn=150.0)
FREE = {
    "kn": {"bounds": [1e13, 4e13], "scale": "log"},
    "eta": {"bounds": [0.15, 0.45]},
    "mu": {"bounds": [0.2, 0.8]},
    "sigma_t": {"bounds": [6e6, 18e6]},
    "tau": {"bounds": [20e6, 50e6]},
    "gfn": {"bounds": [20, 400], "scale": "log"},
}
KEYS = {
    "E": "E",
    "nu": "nu",
    "sigma_c": "sigma_c",
    "sigma_t_dir": "tensile_strength_direct",
    "sigma_t_ind": "tensile_strength_indirect",
    "c": "c",
    "phi": "phi_deg",
}


def spec(**kw):
    r = fake_yade.response(dict(TRUE, seed=1))
    s = dict(
        targets={t: r[k] for t, k in KEYS.items()},
        free=FREE,
        fixed={"model": "flexible", "law": "bilinear", "width": 0.02, "plots": False},
        budget=96,
        batch=8,
        executor="local",
        workers=2,
        search_seed=0,
    )
    s.update(kw)
    return s


def settings():
    return jobs.Settings(str(ROOT), yade=FAKE)


def test_stand_in_optimum_recovered(tmp_path):
    """Six free parameters, seven targets, 48 evaluations in batches of 8 (search seed 0): every target
    within 1 % and every parameter within 5 % of the optimum (the fracture energy, weakly identified
    by the two tensile strengths: 15 %).  Measured: targets within 0.1 %, parameters 0.5 %."""
    out = []
    res = calibrate.calibrate(spec(work=str(tmp_path / "w"), budget=48), str(ROOT), settings(), write=out.append)
    assert res["evaluations"] == 48 and res["failed"] == 0 and res["tests"] == ["envelope", "tension", "brazilian"]
    for t, v in res["targets"].items():
        assert abs(v["search"] / v["target"] - 1) < 0.01, (t, v)
        assert v["seeds"] == 3 and v["std"] > 0  # the final seeds' spread
    for k, v in TRUE.items():
        assert abs(res["best"][k] / v - 1) < (0.15 if k == "gfn" else 0.05), (k, res["best"][k], v)
        p = res["posterior"][k]
        assert abs(p["mean"] - v) < 3 * p["std"], (k, p, v)  # the optimum within the emulator's posterior
    assert res["misfit"] < 0.01
    for f in ("calibration.json", "calibration.md", "convergence.png", "scatter.png", "journal.jsonl"):
        assert (tmp_path / "w" / f).stat().st_size > 0
    md = (tmp_path / "w" / "calibration.md").read_text()
    assert "| sigma_c |" in md and "build/bin/yade -j 1 -n -x scripts/envelope.py" in md
    assert sum("calibration: " in l and "best misfit" in l for l in out) == 6  # a progress line per batch
    lines = (tmp_path / "w" / "journal.jsonl").read_text().splitlines()
    assert len(lines) == 48 * 3 + 2 * 3  # + the best set at seeds 2 and 3


def test_every_point_is_valid_and_energies_stay_above_the_elastic_energy():
    prob = calibrate.Problem(spec())
    from scipy.stats import qmc

    for u in qmc.Sobol(len(prob.names), seed=3).random(64).tolist() + [[1, 0, 0, 1, 1, 0]]:
        kw = prob.point(u)
        prob.check_point(kw)  # the material validator accepts it
        assert kw["gfn"] >= kw["sigma_t"] ** 2 / (2 * kw["kn"])
    assert prob.names[-1] == "gfn"


def test_failures_recorded_and_the_search_goes_on(tmp_path, monkeypatch):
    monkeypatch.setenv("FAKE_YADE_FAIL", "mu > 0.7")
    res = calibrate.calibrate(spec(work=str(tmp_path / "w"), budget=24), str(ROOT), settings(), write=lambda s: None)
    failed = [h for h in res["history"] if h["failed"]]
    assert res["evaluations"] == 24 and res["failed"] == len(failed) > 0
    assert all(h["params"]["mu"] > 0.7 and h["misfit"] == float("inf") for h in failed)
    assert all(h["measured"]["phi"] is None for h in failed)  # never a number
    assert "injected failure" in failed[0]["failed"][0] and res["best"]["mu"] <= 0.7
    assert json.loads((tmp_path / "w" / "calibration.json").read_text())["failed"] == len(failed)


def test_resume_runs_no_job_twice(tmp_path, monkeypatch):
    monkeypatch.setenv("FAKE_YADE_LOG", str(tmp_path / "calls"))
    s = spec(work=str(tmp_path / "w"), budget=16, executor="serial")

    def interrupt(line):
        if line.startswith("calibration: 8/16"):  # Ctrl-C after the first batch
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        calibrate.calibrate(s, str(ROOT), settings(), write=interrupt)
    assert len((tmp_path / "calls").read_text().splitlines()) == 8 * 3
    res = calibrate.calibrate(s, str(ROOT), settings(), write=lambda x: None)
    calls = (tmp_path / "calls").read_text().splitlines()
    assert len(calls) == len(set(calls)) == 16 * 3 + 2 * 3 and res["evaluations"] == 16


def test_grainlearning_backend_runs(tmp_path):
    """GrainLearning's iterative Bayesian filter, 2 iterations of 24 samples (measured misfit 0.038)."""
    res = calibrate.calibrate(
        spec(work=str(tmp_path / "w"), budget=48, batch=24, backend="grainlearning", executor="serial"),
        str(ROOT),
        settings(),
        write=lambda s: None,
    )
    assert res["evaluations"] == 48 and res["misfit"] < 0.1 and set(res["posterior"]) == set(TRUE)


@pytest.mark.parametrize(
    "change, msg",
    [
        (
            dict(free={"kn_typo": {"bounds": [1, 2]}}),
            "unknown free parameter 'kn_typo'; free parameters are vgcm.material keywords: kn, eta",
        ),
        (
            dict(free={"mu": {"bounds": [0.8, 0.2]}}),
            r"free parameter mu: bounds must be \[low, high\] with low < high, got \[0.8, 0.2\]",
        ),
        (
            dict(free={"mu": {"bounds": [-0.5, 0.2]}}),
            "free parameter mu: bound -0.5 is outside the allowed range: .*>= 0",
        ),
        (
            dict(free={"fe_poisson": {"bounds": [0.1, 0.6]}}),
            r"free parameter fe_poisson: bound 0.6 is outside the allowed range: .*in \[0, 0.5\)",
        ),
        (dict(free={"kn": {"bounds": [0, 1e13], "scale": "log"}}), "free parameter kn: a log scale needs bounds > 0"),
        (
            dict(free={"gfn": {"bounds": [1, 2]}, "sigma_t": {"bounds": [5e6, 20e6]}}),
            "free parameter gfn: upper bound 2 N/m is below the elastic energy at the peak, 9.45.* N/m at sigma_t=2e.07, kn=2.1156e.13",
        ),
        (dict(free={"gfn": {"bounds": [10, 200]}}, fixed={"law": "brittle"}), "gfn applies to law='bilinear' only"),
        (dict(budget=0), "budget must be an integer >= 1, got 0"),
        (dict(budget=None), "budget must be an integer >= 1, got None"),
        (dict(batch=0), "batch must be an integer >= 1"),
        (dict(targets={"UCS": 1e8}), "unknown target 'UCS'; targets: E, nu, sigma_c, sigma_t_dir"),
        (dict(targets={"E": {"value": 2e10, "weight": -1}}), "target E: weight must be a number > 0"),
        (
            dict(fixed={"model": "flexible", "law": "bilinear", "widht": 0.02}),
            r"unknown fixed parameter\(s\) \['widht'\]",
        ),
        (dict(fixed={"model": "flexible", "law": "bilinear", "seed": 2}), "fixed seed: give the packing seed"),
        (dict(backend="optuna"), "backend must be one of gp, grainlearning"),
        (dict(executor="cloud"), "executor must be one of local, slurm, batch, serial"),
        (dict(colour="red"), r"unknown calibration setting\(s\) \['colour'\]"),
    ],
)
def test_bad_settings_refused_before_any_job(tmp_path, monkeypatch, change, msg):
    monkeypatch.setenv("FAKE_YADE_LOG", str(tmp_path / "calls"))
    s = spec(work=str(tmp_path / "w"))
    if "fixed" in change and "model" not in change["fixed"]:
        change = dict(change, fixed=dict(s["fixed"], **change["fixed"]))
    s.update(change)
    with pytest.raises(ValueError, match=msg):
        calibrate.calibrate(s, str(ROOT), settings(), write=lambda x: None)
    assert not (tmp_path / "calls").exists()


@pytest.mark.slow
def test_one_real_calibration_step_on_a_tiny_specimen(tmp_path):
    """The real yade: one batch of 2 evaluations (uniaxial E and sigma_c; the bilinear law with kn,
    sigma_t and G_f,n free, G_f,n kept above the elastic energy) on a 20 x 40 mm specimen, and the
    best set over 3 seeds (~15 s)."""
    fb = TABLE1["flexible-bilinear"]
    s = dict(
        targets={"E": 25.8e9, "sigma_c": 122.1e6},
        free={
            "sigma_t": {"bounds": [8e6, 16e6]},
            "kn": {"bounds": [1.5e13, 3e13], "scale": "log"},
            "gfn": {"bounds": [1.0, 200.0], "scale": "log"},
        },
        fixed={
            "model": "flexible",
            "law": "bilinear",
            "width": 0.02,
            "height": 0.04,
            "plots": False,
            "vtk": False,
            "progress": 0,
            "rate": 3.90625e-8,
            "ramp_steps": 200,
            "sample_every": 5,
        },
        budget=2,
        batch=2,
        executor="local",
        workers=2,
        work=str(tmp_path / "w"),
        timeout=600,
    )
    res = calibrate.calibrate(s, str(ROOT), jobs.Settings(str(ROOT), yade=str(BUILD / "bin" / "yade"), timeout=600))
    assert res["evaluations"] == 2 and res["failed"] == 0, res["history"]
    assert all(8e6 <= h["params"]["sigma_t"] <= 16e6 for h in res["history"])
    assert 5e9 < res["targets"]["E"]["mean"] < 60e9 and res["targets"]["sigma_c"]["seeds"] == 3
    assert all(h["params"]["gfn"] >= h["params"]["sigma_t"] ** 2 / (2 * h["params"]["kn"]) for h in res["history"])
    d = json.loads((tmp_path / "w" / "calibration.json").read_text())
    assert d["fixed"]["law"] == "bilinear" and d["runs"] == 4 and fb["gfs"] > 0  # gfs: the Table-1 value
    assert (tmp_path / "w" / "calibration.md").exists()


def test_named_spec_augig_granite_is_valid():
    """The real calibration's spec: the envelope and the Brazilian test; every point valid."""
    prob = calibrate.Problem(calibrate.SPECS["augig-granite"])
    assert prob.tests == ["envelope", "brazilian"] and prob.fixed["law"] == "bilinear"
    assert prob.names[-2:] == ["gfn", "gfs"] and prob.budget == 48
    from scipy.stats import qmc

    for u in qmc.Sobol(len(prob.names), seed=5).random(32):
        kw = prob.point(u)
        prob.check_point(kw)
        assert kw["gfs"] >= kw["tau"] ** 2 / (2 * 0.285 * kw["kn"]) * (1 - 1e-12)


def test_reproduce_gives_each_test_its_own_parameters():
    """The commands that reproduce the best set pass each script only the fixed parameters it has (the
    envelope's confinements are no Brazilian parameter) and every free one."""
    spec_ = json.loads(json.dumps(calibrate.SPECS["augig-granite"]))
    spec_["fixed"]["confinements"] = (0.0, 5e6, 10e6, 20e6)
    prob = calibrate.Problem(spec_)
    best = prob.point([0.5] * len(prob.names))
    cmd = calibrate.reproduce(prob, best)
    assert set(cmd) == {"envelope", "brazilian"}
    assert "confinements=" in cmd["envelope"] and "confinements=" not in cmd["brazilian"]
    for c in cmd.values():
        assert all(f"{k}={best[k]!r}" in c for k in prob.names) and c.endswith(
            f"OUT=runs/best/{c.split('scripts/')[1].split('.py')[0]}"
        )
