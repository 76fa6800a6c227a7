# SPDX-License-Identifier: GPL-2.0-or-later
"""vgcm.jobs and vgcm.executors with a fake yade (tests/fake_yade.py): subprocesses, the journal,
resume, failures, timeouts, the executors' agreement, the Slurm job script; and one
reduced-specimen campaign with the real yade through LocalCluster and yade-batch."""

import json
import os
import textwrap
from pathlib import Path

import pytest

from vgcm import executors, jobs

ROOT = Path(__file__).resolve().parents[1]
FAKE = str(Path(__file__).with_name("fake_yade.py"))
BUILD = Path(os.environ.get("VGCM_BUILD_DIR", ROOT / "build"))


def fake(**kw):
    return jobs.Settings(str(ROOT), yade=FAKE, **kw)


def some_jobs(n=5, test="uniaxial"):
    return [jobs.Job(test, {"mu": 0.1 * (i + 1), "width": 0.02}, seed=1) for i in range(n)]


def log_lines(path):
    return path.read_text().splitlines() if path.exists() else []


def test_job_key_arguments_and_refusals():
    a = jobs.Job("uniaxial", {"mu": 0.1 + 0.2, "model": "rigid"}, seed=3)
    b = jobs.Job("uniaxial", {"model": "rigid", "mu": 0.30000000000000004}, seed=3)
    assert a.key == b.key and len(a.key) == 12
    assert a.key != jobs.Job("uniaxial", {"mu": 0.3, "model": "rigid"}, seed=3).key  # every bit counts
    assert a.key != jobs.Job("uniaxial", a.params, seed=4).key != jobs.Job("tension", a.params, seed=3).key
    assert a.arguments() == ["model='rigid'", "mu=0.30000000000000004", "seed=3"]
    for bad, msg in (
        (dict(test="uniaxial", params={"seed": 2}), "seed is a field"),
        (dict(test="uniaxial", params={"OUT": "x"}), "OUT is a field"),
        (dict(test="../x", params={}), "test must be"),
        (dict(test="uniaxial", seed=1.5), "seed must be"),
    ):
        with pytest.raises(ValueError, match=msg):
            jobs.Job(**bad)
    for bad, msg in ((dict(threads=0), "threads must be"), (dict(timeout=-1), "timeout must be")):
        with pytest.raises(ValueError, match=msg):
            jobs.Settings(**bad)
    for bad, msg in (
        (dict(name="cloud"), "executor must be one of local, slurm, batch, serial"),
        (dict(name="local", workers=0), "workers must be"),
    ):
        with pytest.raises(ValueError, match=msg):
            executors.make(**bad)


def test_run_job_subprocess_and_journal(tmp_path, monkeypatch):
    monkeypatch.setenv("FAKE_YADE_LOG", str(tmp_path / "calls"))
    recs = jobs.run_jobs(some_jobs(3), str(tmp_path / "w"), executors.Serial(), fake(), write=lambda s: None)
    assert [r["status"] for r in recs] == ["ok"] * 3
    r = recs[0]
    assert r["out"] == str(tmp_path / "w" / "jobs" / f"uniaxial-s1-{r['key']}")
    data = json.loads((Path(r["out"]) / "uniaxial.json").read_text())
    assert r["results"]["E"] == data["E"] and r["results"]["cracks"] == {"tensile": 3, "shear": 1}
    assert data["params"]["mu"] == 0.1 and data["params"]["seed"] == 1 and data["params"]["OUT"] == r["out"]
    lines = (tmp_path / "w" / "journal.jsonl").read_text().splitlines()
    assert [json.loads(l)["key"] for l in lines] == [r["key"] for r in recs]
    assert json.loads(lines[1])["params"] == {"mu": "0.2", "width": "0.02"}
    # a rerun runs nothing
    out = []
    again = jobs.run_jobs(some_jobs(3), str(tmp_path / "w"), executors.Serial(), fake(), write=out.append)
    assert again == recs and len(log_lines(tmp_path / "calls")) == 3 and "3 of the jobs already done" in out[0]


def test_resume_after_an_interrupt_repeats_no_job(tmp_path, monkeypatch):
    monkeypatch.setenv("FAKE_YADE_LOG", str(tmp_path / "calls"))
    seen = []

    def interrupt(line):
        seen.append(line)
        if len(seen) == 4:  # two jobs finished (two lines each): Ctrl-C
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        jobs.run_jobs(some_jobs(5), str(tmp_path / "w"), executors.Serial(), fake(), write=interrupt)
    assert len(log_lines(tmp_path / "calls")) == 2
    out = []
    recs = jobs.run_jobs(some_jobs(5), str(tmp_path / "w"), executors.Serial(), fake(), write=out.append)
    calls = log_lines(tmp_path / "calls")
    assert len(calls) == 5 == len(set(calls)) and all(r["status"] == "ok" for r in recs)
    assert "2 of the jobs already done" in out[0] and "[3/3]" in out[-2] and "3 done, 0 failed" in out[-1]


def test_failures_are_recorded_and_the_campaign_goes_on(tmp_path, monkeypatch):
    monkeypatch.setenv("FAKE_YADE_FAIL", "mu > 0.25 and mu < 0.35")
    monkeypatch.setenv("FAKE_YADE_NOPEAK", "mu > 0.45")
    out = []
    recs = jobs.run_jobs(some_jobs(5), str(tmp_path / "w"), executors.Serial(), fake(), write=out.append)
    assert [r["status"] for r in recs] == ["ok", "ok", "failed", "ok", "failed"]
    assert recs[2]["message"] == "exit status 1: ValueError: injected failure (FAKE_YADE_FAIL)"
    assert recs[4]["message"] == "no peak: the run ended on 'step budget 100'"
    assert recs[2]["results"] is None and recs[4]["results"] is None
    assert "3 done, 2 failed" in out[-1]
    # failed jobs stay failed on a rerun unless retry_failed
    monkeypatch.delenv("FAKE_YADE_FAIL")
    monkeypatch.delenv("FAKE_YADE_NOPEAK")
    assert (
        jobs.run_jobs(some_jobs(5), str(tmp_path / "w"), executors.Serial(), fake(), write=out.append)[2]["status"]
        == "failed"
    )
    again = jobs.run_jobs(
        some_jobs(5), str(tmp_path / "w"), executors.Serial(), fake(), write=out.append, retry_failed=True
    )
    assert all(r["status"] == "ok" for r in again)


def test_missing_json_and_non_finite_results(tmp_path):
    job = jobs.Job("uniaxial", {})
    rec = jobs.finish(job, str(tmp_path), 0, 1.0, str(tmp_path / "none.log"))
    assert rec["status"] == "failed" and rec["message"].startswith(f"no {tmp_path}/uniaxial.json")
    (tmp_path / "uniaxial.json").write_text('{"E": NaN, "stop": "load below 0.8 x peak"}')
    assert jobs.finish(job, str(tmp_path), 0, 1.0, "")["message"] == "E = nan (not finite)"
    (tmp_path / "uniaxial.json").write_text('{"E": 1.0, "runs": [{"confinement": 5e6, "stop": "strain limit 0.02"}]}')
    assert (
        jobs.finish(job, str(tmp_path), 0, 1.0, "")["message"]
        == "no peak at confinement 5 MPa: the run ended on 'strain limit 0.02'"
    )


def test_timeout(tmp_path, monkeypatch):
    monkeypatch.setenv("FAKE_YADE_SLEEP", "30")
    rec = jobs.run_jobs(some_jobs(1), str(tmp_path / "w"), executors.Serial(), fake(timeout=1), write=lambda s: None)[0]
    assert rec["status"] == "failed" and rec["message"] == "timed out after 1 s" and rec["wall_time_s"] < 10


def test_local_cluster_and_yade_batch_agree(tmp_path, monkeypatch):
    """The same jobs through LocalCluster (2 workers) and yade-batch -j 2 (the fake yade as its executable)."""
    monkeypatch.setenv("FAKE_YADE_FAIL", "mu > 0.35 and mu < 0.45")
    monkeypatch.setenv("FAKE_YADE_LOG", str(tmp_path / "calls"))
    todo = some_jobs(5) + [jobs.Job("brazilian", {"mu": 0.2, "width": 0.02}, seed=2)]
    runs = {}
    for name, ex in (("local", executors.make("local", 2)), ("batch", executors.make("batch", 2))):
        with ex:
            runs[name] = jobs.run_jobs(todo, str(tmp_path / name), ex, fake(), write=lambda s: None)
    a, b = runs["local"], runs["batch"]
    assert [r["status"] for r in a] == [r["status"] for r in b] == ["ok"] * 3 + ["failed"] + ["ok"] * 2
    assert [r["results"] for r in a] == [r["results"] for r in b]
    assert a[3]["message"] == b[3]["message"] == "exit status 1: ValueError: injected failure (FAKE_YADE_FAIL)"
    assert len(log_lines(tmp_path / "calls")) == 12
    assert (tmp_path / "batch" / "batch").is_dir()  # the yade-batch table and its job logs


def test_slurm_job_script_from_the_config(tmp_path):
    (tmp_path / "slurm.cfg").write_text(
        textwrap.dedent("""\
        # a cluster
        cores = 4
        memory = 8GB
        walltime = 02:30:00
        queue = long     # partition
        account = rock-lab
        jobs = 3
        """)
    )
    cfg = executors.slurm_config(str(tmp_path / "slurm.cfg"), walltime="05:00:00")
    assert (cfg["cores"], cfg["jobs"], cfg["walltime"], cfg["queue"]) == (4, 3, "05:00:00", "long")
    ex = executors.make(
        "slurm", config=str(tmp_path / "slurm.cfg"), walltime="05:00:00", log_directory=str(tmp_path / "logs")
    )
    assert ex.workers == 12
    cluster = executors.slurm_cluster(ex.config)
    try:
        script = cluster.job_script()
    finally:
        cluster.close()
    sbatch = [l for l in script.splitlines() if l.startswith("#SBATCH")]
    for want in (
        "#SBATCH -p long",
        "#SBATCH -A rock-lab",
        "#SBATCH -n 1",
        "#SBATCH --cpus-per-task=4",
        "#SBATCH --mem=",
        "#SBATCH -t 05:00:00",
    ):
        assert any(l.startswith(want) for l in sbatch), (want, sbatch)
    assert "--nthreads 4" in script and "export PYTHONPATH=" in script and "distributed.cli.dask_worker" in script
    for bad, msg in (
        ({"cores": 0}, "cores must be >= 1"),
        ({"gpus": 1}, "unknown Slurm setting 'gpus'"),
        ({"jobs": "many"}, "jobs must be int"),
    ):
        with pytest.raises(ValueError, match=msg):
            executors.slurm_config(None, **bad)


def test_table_jobs_read_a_campaign_table():
    todo = jobs.table_jobs(str(ROOT / "scripts" / "tables" / "table1.txt"))
    assert len(todo) == 12 and [j.test for j in todo[:3]] == ["envelope", "tension", "brazilian"]
    j = todo[3]
    assert j.params == {"model": "flexible", "law": "bilinear", "rate": 3.90625e-8} and j.seed == 1
    assert j.out == "runs/table1/flexible-bilinear/envelope" and j.script == "scripts/envelope.py"


TABLE = """!SCRIPT model law seed width height diameter plots vtk progress rate ramp_steps sample_every control OUT
scripts/uniaxial.py 'rigid' 'bilinear' 2 0.02 0.04 0.03 False False 0 3.90625e-8 200 5 'constant' 'runs/t/rb-uniaxial'
scripts/brazilian.py 'flexible' 'brittle' 1 0.02 0.04 0.03 False False 0 1.5625e-7 200 5 'constant' 'runs/t/fb-brazilian'
"""


def test_campaign_local_cluster_equals_yade_batch_real_yade(tmp_path):
    """A reduced Table-1 campaign (20 x 40 mm specimens, 30 mm disc) with the real yade: LocalCluster(2)
    and yade-batch give the same JSON numbers, to the last bit (~7 s)."""
    (tmp_path / "t.txt").write_text(TABLE)
    root = tmp_path / "repo"
    root.mkdir()
    os.symlink(ROOT / "scripts", root / "scripts")
    settings = jobs.Settings(str(root), yade=str(BUILD / "bin" / "yade"))
    got = {}
    for name in ("local", "batch"):
        todo = [
            jobs.Job(j.test, j.params, j.seed, j.script, j.out.replace("runs/t", f"runs/{name}"))
            for j in jobs.table_jobs(str(tmp_path / "t.txt"))
        ]
        ex = (
            executors.Batch(2, batch=str(BUILD / "bin" / "yade-batch"))
            if name == "batch"
            else executors.make("local", 2)
        )
        with ex:
            got[name] = jobs.run_jobs(todo, str(tmp_path / name), ex, settings, write=print)
    for a, b in zip(got["local"], got["batch"]):
        assert a["status"] == b["status"] == "ok", (a["message"], b["message"])
        da = json.loads((Path(a["out"]) / f"{a['test']}.json").read_text())
        db = json.loads((Path(b["out"]) / f"{b['test']}.json").read_text())
        for k in ("E", "nu", "peak_stress", "peak_strain", "steps", "cracks", "tensile_strength_indirect", "peak_load"):
            assert da.get(k) == db.get(k), k


def test_timeout_through_yade_batch(tmp_path, monkeypatch):
    monkeypatch.setenv("FAKE_YADE_SLEEP", "30")
    with executors.Batch(1) as ex:
        rec = jobs.run_jobs(some_jobs(1), str(tmp_path / "w"), ex, fake(timeout=1), write=lambda s: None)[0]
    assert rec["status"] == "failed" and rec["message"] == "timed out after 1 s" and rec["wall_time_s"] < 20
