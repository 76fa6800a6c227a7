# SPDX-License-Identifier: GPL-2.0-or-later
"""The scene scripts end to end, as a user runs them: `yade -n -x scripts/NAME.py key=value`,
`YADE_BATCH=table:line yade -n -x ...` and `yade-batch table script` (small specimens)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = Path(os.environ.get("VGCM_BUILD_DIR", ROOT / "build"))
YADE, BATCH = BUILD / "bin" / "yade", BUILD / "bin" / "yade-batch"
# small specimens (a quarter of the height: a quarter of the wave transit, so 4x the default rate
# keeps the same ratio of loading to transit time)
SMALL = [
    "width=0.02",
    "height=0.04",
    "diameter=0.03",
    "progress=0",
    "vtk=False",
    "rate=3.90625e-8",
    "ramp_steps=200",
    "sample_every=5",
]


def yade(script, args, cwd, env=None, timeout=600):
    e = dict(os.environ, **(env or {}))
    r = subprocess.run(
        [str(YADE), "-n", "-x", str(ROOT / "scripts" / script)] + args,
        cwd=cwd,
        env=e,
        capture_output=True,
        text=True,
        timeout=timeout,
    )
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return r.stdout


@pytest.mark.parametrize("test", ["uniaxial", "tension", "biaxial", "brazilian"])
def test_script_writes_its_json(tmp_path, test):
    extra = ["confinement=5e6", "iso_steps=500"] if test == "biaxial" else []
    if test == "tension":  # at 4 x the small specimen's rate the adaptive fast pass peaks within the start ramp
        extra = ["control=constant"]
    out = yade(f"{test}.py", SMALL + extra + [f"OUT={tmp_path}/o", "seed=4"], tmp_path)
    d = json.loads((tmp_path / "o" / f"{test}.json").read_text())
    assert d["params"]["seed"] == 4 and d["params"]["OUT"] == f"{tmp_path}/o"
    assert d["steps"] > 0 and d["wall_time_s"] > 0
    assert set(d["cracks"]) == {"tensile", "shear"}
    assert d["peak_stress"] > 0 and d["peak_strain"] > 0
    key = {"tension": "tensile_strength_direct", "brazilian": "tensile_strength_indirect"}.get(test, "E")
    assert d[key] > 0
    if test != "brazilian":
        assert 1e9 < d["E"] < 60e9 and 0 < d["nu"] < 0.5 + 0.5 * (test != "tension")
    assert d["material"]["kn"] == pytest.approx(211.56e11)
    for f in (f"{test}.csv", f"{test}_curve.png", f"{test}_cracks.png", f"{test}_pattern.png"):
        assert (tmp_path / "o" / f).stat().st_size > 0
    assert "wrote" in out


def test_envelope_fits(tmp_path):
    from vgcm import macro

    yade(
        "envelope.py",
        SMALL
        + [
            "confinements=(0, 5e6, 10e6)",
            "iso_steps=500",
            "model='rigid'",
            "fit_range=(5e6, 10e6)",
            f"OUT={tmp_path}/e",
        ],
        tmp_path,
    )
    d = json.loads((tmp_path / "e" / "envelope.json").read_text())
    assert d["confinements"] == [0, 5e6, 10e6]
    assert d["sigma1"][0] == d["sigma_c"]
    assert d["sigma1"][0] < d["sigma1"][1] < d["sigma1"][2]  # confinement strengthens
    assert 0 < d["phi_deg"] < 90 and d["c"] > 0 and d["hb_m"] > 0
    # c, phi_deg, mc_k: the free-intercept fit over every confinement, as macro.mohr_coulomb gives it
    free, anchored = d["mc_free"], d["mc_anchored"]
    assert (d["c"], d["phi_deg"], d["mc_k"]) == (free["c"], free["phi_deg"], free["k"])
    assert {k: free[k] for k in ("c", "phi_deg", "k")} == {
        k: macro.mohr_coulomb(d["confinements"], d["sigma1"])[k] for k in ("c", "phi_deg", "k")
    }
    assert free["range"] == [0, 10e6] and free["confinements"] == [0, 5e6, 10e6]
    # the anchored fit goes through (0, sigma_c)
    s3, s1 = d["confinements"][1:], d["sigma1"][1:]
    k = sum(a * (b - d["sigma_c"]) for a, b in zip(s3, s1)) / sum(a * a for a in s3)
    assert anchored["intercept"] == d["sigma_c"] and anchored["k"] == pytest.approx(k, rel=1e-12)
    assert anchored["c"] == pytest.approx(d["sigma_c"] / (2 * k**0.5), rel=1e-12)
    # over fit_range = 5-10 MPa: the free line through the two confined peaks
    r = d["mc_free_range"]
    assert r["confinements"] == [5e6, 10e6] and r["range"] == [5e6, 10e6] and d["params"]["fit_range"] == [5e6, 10e6]
    assert r["k"] == pytest.approx((s1[1] - s1[0]) / 5e6, rel=1e-9) and r["rms"] < 1e-6 * d["sigma_c"]
    assert d["mc_anchored_range"]["k"] == pytest.approx(k, rel=1e-12)  # the uniaxial peak does not change k
    assert d["material"]["kn"] == pytest.approx(109.83e11)  # rigid -> its Table-1 set
    assert (tmp_path / "e" / "envelope.png").stat().st_size > 0
    # its unconfined run is the uniaxial test: OUT/uniaxial.* equal to scripts/uniaxial.py's, to the last bit
    u = json.loads((tmp_path / "e" / "uniaxial.json").read_text())
    yade("uniaxial.py", SMALL + ["model='rigid'", f"OUT={tmp_path}/u"], tmp_path)
    alone = json.loads((tmp_path / "u" / "uniaxial.json").read_text())
    assert u["test"] == "uniaxial" and u["part_of"] == "envelope" and u["peak_stress"] == d["sigma_c"]
    for k in ("E", "nu", "peak_stress", "peak_strain", "steps", "cracks"):
        assert u[k] == alone[k], k
    assert (tmp_path / "e" / "uniaxial.csv").read_text() == (tmp_path / "u" / "uniaxial.csv").read_text()
    assert (tmp_path / "e" / "uniaxial_pattern.png").stat().st_size > 0


TABLE = "model law seed OUT\n'rigid' 'bilinear' 2 'runs/rb2'\n"


def test_table_line_via_environment(tmp_path):
    """A table of model, law, seed and OUT, through YADE_BATCH (argv only shrinks the specimen)."""
    (tmp_path / "table.txt").write_text(TABLE)
    yade("uniaxial.py", SMALL, tmp_path, env={"YADE_BATCH": "table.txt:2"})
    d = json.loads((tmp_path / "runs" / "rb2" / "uniaxial.json").read_text())
    p, m = d["params"], d["material"]
    assert (p["model"], p["law"], p["seed"]) == ("rigid", "bilinear", 2)
    assert (m["kn"], m["mu"], m["sigma_t"], m["gfn"], m["gfs"]) == (pytest.approx(109.83e11), 0.5, 11.5e6, 66.1, 2078.7)


def test_yade_batch(tmp_path):
    """yade-batch runs every line of a table (columns: model, law, seed, OUT, plus a small specimen)."""
    (tmp_path / "table.txt").write_text(
        "model law seed OUT width height progress vtk plots rate ramp_steps\n"
        "'rigid' 'bilinear' 2 'runs/rb2' 0.02 0.04 0 False False 1.5625e-7 200\n"
        "'flexible' 'brittle' 3 'runs/fb3' 0.02 0.04 0 False False 1.5625e-7 200\n"
    )
    r = subprocess.run(
        [str(BATCH), "--job-threads=1", "table.txt", str(ROOT / "scripts" / "uniaxial.py")],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    a = json.loads((tmp_path / "runs" / "rb2" / "uniaxial.json").read_text())
    b = json.loads((tmp_path / "runs" / "fb3" / "uniaxial.json").read_text())
    assert (a["params"]["model"], a["material"]["law"]) == ("rigid", "bilinear")
    assert (b["params"]["seed"], b["material"]["kn"]) == (3, pytest.approx(211.56e11))


def test_the_reference_judges_todays_defaults():
    """The default rates and control are the ones the committed reference judged (bench/reference/: each case's
    run of the default control at its settings, at 1/64 of the source's rate, Brazilian 1/256), and its flexible
    brittle uniaxial one is today's main job to the last bit (tests/reference/main.json): the reference's errors
    are those of this code."""
    from vgcm import config, evidence, loading

    assert config.parameters("brazilian", [])["rate"] == loading.BRAZILIAN_RATE == loading.SOURCE_RATE / 256
    for test in ("uniaxial", "biaxial", "tension", "envelope"):
        assert config.parameters(test, [])["rate"] == loading.RATE == loading.SOURCE_RATE / 64
    case = ROOT / "bench" / "reference" / "uniaxial-flexible-brittle-s1.json"
    if not case.exists():
        pytest.skip("no committed reference case uniaxial-flexible-brittle-s1")
    ref = json.loads(case.read_text())
    p = config.parameters("uniaxial", [])
    default = [
        r
        for r in ref["runs"]
        if r["status"] == "ok"
        and r["rate"] == loading.RATE
        and r["control"] == p["control"]
        and r.get("settings", {}) == evidence.settings(p["control"], p)
    ]
    main = json.loads((ROOT / "tests" / "reference" / "main.json").read_text())["figures"]
    assert len(default) == 1
    assert (default[0]["strength"], default[0]["steps"], default[0]["E"]) == (
        main["peak_stress"],
        main["steps"],
        main["E"],
    )
    lo, hi = ref["bracket"]["interval"]
    v = main["peak_stress"]
    error = (v - hi) / hi if v > hi else (v - lo) / lo if v < lo else 0.0
    assert default[0]["error_vs_bracket"] == pytest.approx(error, rel=1e-12, abs=1e-15)


def test_hold_tests_stable_below_and_failed_near_the_peak(tmp_path):
    """scripts/holds.py (the uniaxial test with control='bracket', vgcm.brackets) on the small specimen (seed 1;
    at this rate it peaks at ~162.5 MPa near 6.7e-3): held at 3e-3 it settles and keeps its load; held at
    6.6e-3, just below the rate peak, it fails without further loading.  The bracket then lies between the
    relaxed load at 3e-3 and the start load at 6.6e-3; the older `hold` sets hold_max."""
    out = yade("holds.py", SMALL + ["levels=3e-3,6.6e-3", "hold=3000", f"OUT={tmp_path}/h"], tmp_path)
    d = json.loads((tmp_path / "h" / "holds.json").read_text())
    low, high = d["control"]["holds"]
    assert d["loading"]["hold_max"] == 3000 and d["control"]["end"] == "the given levels"
    assert low["outcome"] == "stable" and abs(low["end_load"] / low["start_load"] - 1) < 0.01
    assert low["cracks"][1] - low["cracks"][0] < 20
    assert high["outcome"] == "failed" and high["end_load"] < 0.95 * high["start_load"]
    assert high["start_load"] > 1.9 * low["start_load"]
    assert abs(low["strain"] / 3e-3 - 1) < 0.02 and abs(high["strain"] / 6.6e-3 - 1) < 0.02
    b = d["control"]["bracket"]
    assert (b["lower"], b["upper"]) == (low["end_load"], min(high["start_load"], d["control"]["base_peak"][0]))
    assert "quasi-static bracket" in out and ": failed" in out


def test_hold_tests_refuse_bad_levels(tmp_path):
    for args, msg in (
        (["levels=(-1e-3,)"], "levels must be () or increasing"),
        (["levels=4e-3,3e-3"], "levels must be () or increasing"),
        (["levels=3e-3", "hold=0"], "hold_max must be >= 1"),
    ):
        r = subprocess.run(
            [str(YADE), "-n", "-x", str(ROOT / "scripts" / "holds.py")] + SMALL + args + [f"OUT={tmp_path}/x"],
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=300,
        )
        assert r.returncode != 0 and msg in r.stdout + r.stderr


def test_a_refused_parameter_is_one_line_and_status_2(tmp_path):
    """From a script: `uniaxial.py: error: ...` on stderr, exit status 2, no traceback (VGCM_DEBUG=1 shows it)."""
    cmd = [str(YADE), "-n", "-x", str(ROOT / "scripts" / "uniaxial.py"), "rate=-1.0", f"OUT={tmp_path}/x"]
    r = subprocess.run(
        cmd,
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
        env={k: v for k, v in os.environ.items() if k != "VGCM_DEBUG"},
    )
    assert r.returncode == 2, r.stdout[-2000:] + r.stderr[-2000:]
    assert "uniaxial.py: error: rate must be > 0" in r.stderr and "Traceback" not in r.stdout + r.stderr
    assert not (tmp_path / "x").exists()  # refused before any work
    r = subprocess.run(
        cmd, cwd=tmp_path, capture_output=True, text=True, timeout=300, env=dict(os.environ, VGCM_DEBUG="1")
    )
    assert r.returncode != 0 and "Traceback" in r.stdout + r.stderr and "rate must be > 0" in r.stdout + r.stderr


def test_build_follows_the_thread_count_of_yade(tmp_path):
    """vgcm.build's default threads is yade's (yade -j 2 gives 2); an explicit other count is refused."""
    script = tmp_path / "threads.py"
    script.write_text(
        "import vgcm\nfrom yade.wrapper import Omega\n"
        "asm = vgcm.generate(width=0.01, height=0.02)\n"
        "vgcm.build(asm, vgcm.material())\nprint('THREADS', Omega().numThreads)\n"
        "try:\n    vgcm.build(asm, vgcm.material(), threads=1)\nexcept ValueError as e:\n    print('REFUSED', e)\n"
    )
    r = subprocess.run(
        [str(YADE), "-j", "2", "-n", "-x", str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=300
    )
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert "THREADS 2" in r.stdout and "REFUSED threads=1 but yade runs 2 OpenMP thread(s)" in r.stdout


def test_specimen_script_refuses_an_unknown_name(tmp_path):
    r = subprocess.run(
        [str(YADE), "-n", "-x", str(ROOT / "scripts" / "specimen.py"), "widht=0.02", f"out={tmp_path}/s"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 2 and "specimen.py: error: unknown parameter 'widht'" in r.stderr
    assert not list(tmp_path.glob("s.*"))
