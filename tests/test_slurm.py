# SPDX-License-Identifier: GPL-2.0-or-later
"""The Slurm executor against a real Slurm: a single-node cluster of this host (tools/local-slurm.sh:
munged, slurmctld and slurmd in a temporary folder; stopped by PID when this module ends, also when a
test fails).  A reduced campaign through executor=slurm gives the local executor's journal, bit for
bit (the real yade); a worker's Slurm job cancelled mid-campaign loses no job and runs none twice; a
job over its timeout is failed; an unknown partition is refused, naming it, before any job is
submitted; one calibration runs through executor=slurm (the fake yade, tests/fake_yade.py); a batch job
left running goes with the cluster.  Without a cluster: slurm_check's messages (a stand-in sbatch).

Where Slurm cannot start here (not root, slurm-wlm or munge not installed, a daemon that fails) the
tests are skipped with the reason; with VGCM_REQUIRE_SLURM=1 (.ci/run) that is an error instead.
VGCM_SLURM_DIR: the cluster's folder (default: a new /tmp/vgcm-slurm.*, removed at the end).  The
scheduler and the workers use the loopback interface (dask-jobqueue's `interface`, set to lo)."""

import json
import os
import re
import shlex
import shutil
import stat
import subprocess
import tempfile
import time
from pathlib import Path

import pytest

from vgcm import executors, jobs

ROOT = Path(__file__).resolve().parents[1]
BUILD = Path(os.environ.get("VGCM_BUILD_DIR", ROOT / "build"))
FAKE = str(Path(__file__).with_name("fake_yade.py"))
LOCAL_SLURM = ROOT / "tools" / "local-slurm.sh"
#: the Slurm settings of the tests: the cluster's one partition, small jobs
SLURM = dict(memory="1GB", walltime="00:10:00", queue="debug")
#: a campaign record's fields that are the run's own, not its result: when and how long, where
PER_RUN = ("wall_time_s", "finished", "out")
#: the entries of a lab test's JSON that are timings
TIMING = re.compile(r".*(time|cpu)_s$")


def _unavailable(reason):
    if os.environ.get("VGCM_REQUIRE_SLURM") == "1":
        pytest.fail(f"VGCM_REQUIRE_SLURM=1 but {reason}", pytrace=False)
    pytest.skip(reason)


def _alive(pid):
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    return True


def job_processes(conf):
    """PIDs of the processes of a cluster's jobs: SLURM_CONF=conf and SLURM_JOB_ID in their environment, or a
    slurmstepd with that SLURM_CONF (as tools/local-slurm.sh finds them)."""
    want, out = b"SLURM_CONF=" + conf.encode(), []
    for p in filter(str.isdigit, os.listdir("/proc")):
        try:
            env = Path(f"/proc/{p}/environ").read_bytes().split(b"\0")
            comm = Path(f"/proc/{p}/comm").read_text().strip()
        except OSError:
            continue
        if want in env and (comm == "slurmstepd" or any(e.startswith(b"SLURM_JOB_ID=") for e in env)):
            out.append(int(p))
    return out


class LocalSlurm:
    """The running cluster: its folder, its daemons' PIDs, and its commands (SLURM_CONF is set)."""

    def __init__(self, folder):
        self.folder = Path(folder)
        self.conf = str(self.folder / "slurm.conf")

    def pids(self):
        """daemon -> PID (its pid file: tools/local-slurm.sh)."""
        out = {}
        for name in ("munged", "slurmctld", "slurmd"):
            f = self.folder / f"{name}.pid"
            if f.exists():
                out[name] = int(f.read_text())
        return out

    def run(self, *cmd):
        return subprocess.run(cmd, capture_output=True, text=True, timeout=60, check=True).stdout

    def queued(self):
        """The ids of the jobs in the queue (pending, running, completing)."""
        return self.run("squeue", "-h", "-o", "%i").split()

    def known(self):
        """The ids of every job slurmctld knows (finished ones too, MinJobAge = 300 s)."""
        return set(re.findall(r"^JobId=(\d+)", self.run("scontrol", "-o", "show", "jobs"), re.M))

    def state(self, job_id):
        return re.search(r"JobState=(\w+)", self.run("scontrol", "show", "job", str(job_id))).group(1)

    def wait_empty(self, timeout=60):
        """Wait until the queue is empty (the workers' jobs ended with their clusters)."""
        t0 = time.time()
        while self.queued() and time.time() - t0 < timeout:
            time.sleep(0.2)
        assert not self.queued(), f"Slurm jobs left in the queue: {self.queued()}"


@pytest.fixture(scope="module")
def slurm():
    """A single-node Slurm of this host for the module; every daemon it started is stopped (by PID) at
    the end, and the teardown fails if one is left."""
    given = os.environ.get("VGCM_SLURM_DIR")
    folder = given or tempfile.mkdtemp(prefix="vgcm-slurm.", dir="/tmp")
    try:
        p = subprocess.run([str(LOCAL_SLURM), "start", folder], capture_output=True, text=True, timeout=300)
    except subprocess.TimeoutExpired as e:
        p = subprocess.CompletedProcess(e.cmd, -1, "", f"no answer in {e.timeout} s")
    cluster = LocalSlurm(folder)
    pids = cluster.pids()
    saved = {k: os.environ.get(k) for k in ("SLURM_CONF", "DASK_JOBQUEUE__SLURM__INTERFACE")}
    dask_config = None
    try:
        if p.returncode != 0:
            _unavailable(
                f"a local Slurm cannot start here (tools/local-slurm.sh start: exit {p.returncode}): "
                f"{p.stderr.strip()[-1500:]}"
            )
        # this process (the scheduler) and its subprocesses (scripts/campaign.py): the cluster, the loopback interface
        os.environ["SLURM_CONF"] = cluster.conf
        os.environ["DASK_JOBQUEUE__SLURM__INTERFACE"] = "lo"
        executors.pydeps()
        import dask

        dask_config = dask.config.set({"jobqueue.slurm.interface": "lo"})
        yield cluster
    finally:
        if dask_config is not None:
            dask_config.__exit__(None, None, None)
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
        stop = subprocess.run([str(LOCAL_SLURM), "stop", folder], capture_output=True, text=True, timeout=300)
        left = {n: pid for n, pid in pids.items() if _alive(pid)}
        jobs_left = job_processes(cluster.conf)
        if not given:
            shutil.rmtree(folder, ignore_errors=True)
        assert stop.returncode == 0 and not left and not jobs_left, (stop.stderr, left, jobs_left)


def folders(tmp_path):
    """The workers' Slurm logs (and TLS credentials) and scratch folders: the test's own."""
    return dict(log_directory=str(tmp_path / "logs"), local_directory=str(tmp_path / "scratch"))


def fake(yade=FAKE, **kw):
    return jobs.Settings(str(ROOT), yade=yade, **kw)


def wrapper(path, **env):
    """An executable that runs the fake yade with `env` (FAKE_YADE_SLEEP, ...) and logs each call with its PID:
    a worker's jobs get the environment of the worker's Slurm job, so a test's own settings go through the
    yade command."""
    sets = " ".join(f"{k}={shlex.quote(str(v))}" for k, v in env.items())
    path.write_text(f'#!/bin/sh\necho "$$ $*" >> {path}.calls\n{sets} exec {FAKE} "$@"\n')
    path.chmod(0o755)
    return str(path)


def calls(path):
    f = Path(str(path) + ".calls")
    return f.read_text().splitlines() if f.exists() else []


def some_jobs(n=6):
    return [jobs.Job("uniaxial", {"mu": 0.1 * (i + 1), "width": 0.02}, seed=1) for i in range(n)]


def journal(work):
    return [json.loads(l) for l in (Path(work) / jobs.JOURNAL).read_text().splitlines()]


def comparable(rec):
    """A journal record without its per-run fields and timings."""
    r = {k: v for k, v in rec.items() if k not in PER_RUN}
    if r["results"] is not None:
        r["results"] = {k: v for k, v in r["results"].items() if not TIMING.match(k)}
    return r


def registered(log_directory):
    """The scheduler addresses the workers' logs say they registered to."""
    return {m for f in Path(log_directory).glob("*.err") for m in re.findall(r"Registered to:\s+(\S+)", f.read_text())}


TABLE = "!SCRIPT model seed width height progress vtk plots rate ramp_steps sample_every\n" + "".join(
    f"scripts/uniaxial.py '{model}' {seed} 0.01 0.02 0 False False 3.90625e-8 200 5\n"
    for model in ("rigid", "flexible")
    for seed in (1, 2, 3)
)


@pytest.mark.slurm
def test_campaign_through_slurm_equals_local_bit_for_bit(slurm, tmp_path):
    """scripts/campaign.py with executor=slurm (one Slurm job of 2 cores) and executor=local (2 workers): six
    reduced uniaxial tests (10 x 20 mm, the real yade), the same journal records to the last bit but the
    run's own fields (wall time, finish time, output folder) and the timings in the results."""
    (tmp_path / "t.txt").write_text(TABLE)
    logs = tmp_path / "slurm-logs"
    argv = {
        "slurm": [
            "executor=slurm",
            "cores=2",
            "jobs=1",
            f"log_directory={logs}",
            f"local_directory={tmp_path / 'scratch'}",
        ]
        + [f"{k}={v}" for k, v in SLURM.items()],
        "local": ["executor=local", "workers=2"],
    }
    for name, args in argv.items():
        r = subprocess.run(
            [
                str(BUILD / "bin" / "yade"),
                "-n",
                "-x",
                str(ROOT / "scripts" / "campaign.py"),
                str(tmp_path / "t.txt"),
                f"work={tmp_path / name}",
            ]
            + args,
            cwd=tmp_path,
            capture_output=True,
            text=True,
            timeout=900,
        )
        assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
        assert "6 ok, 0 failed" in r.stdout
    a, b = journal(tmp_path / "slurm"), journal(tmp_path / "local")
    assert len(a) == len(b) == 6 and all(r["status"] == "ok" for r in a + b)
    assert sorted(map(comparable, a), key=lambda r: r["key"]) == sorted(map(comparable, b), key=lambda r: r["key"])
    assert all(isinstance(r["results"]["E"], float) and r["results"]["steps"] > 0 for r in a)
    for ra in a:  # the JSON files too, but their timings and paths
        rb = next(r for r in b if r["key"] == ra["key"])
        da, db = (json.loads((Path(r["out"]) / "uniaxial.json").read_text()) for r in (ra, rb))
        drop = lambda d: {k: v for k, v in d.items() if not TIMING.match(k) and k != "params"}
        assert drop(da) == drop(db)
    # the jobs ran on the Slurm worker, which reached the scheduler over TLS on the loopback interface
    assert registered(logs) and all(re.fullmatch(r"tls://127\.0\.0\.1:\d+", s) for s in registered(logs))
    assert stat.S_IMODE(logs.stat().st_mode) == 0o700
    slurm.wait_empty()


@pytest.mark.slurm
def test_failures_through_slurm_equal_the_local_executor(slurm, tmp_path):
    """The fake yade with one failing job, through Slurm and LocalCluster: the same records."""
    yade = wrapper(tmp_path / "yade", FAKE_YADE_FAIL="mu > 0.35 and mu < 0.45")
    got = {}
    for name in ("slurm", "local"):
        ex = (
            executors.make("slurm", cores=2, jobs=1, **folders(tmp_path), **SLURM)
            if name == "slurm"
            else executors.make("local", 2)
        )
        with ex:
            got[name] = jobs.run_jobs(some_jobs(), str(tmp_path / name), ex, fake(yade), write=lambda s: None)
    a, b = got["slurm"], got["local"]
    assert [r["status"] for r in a] == ["ok"] * 3 + ["failed"] + ["ok"] * 2
    assert a[3]["message"] == "exit status 1: ValueError: injected failure (FAKE_YADE_FAIL)"
    assert list(map(comparable, a)) == list(map(comparable, b))
    assert len(calls(tmp_path / "yade")) == 12 and registered(tmp_path / "logs")
    slurm.wait_empty()


@pytest.mark.slurm
def test_cancelled_worker_job_mid_campaign_loses_no_job(slurm, tmp_path):
    """Two Slurm jobs (workers) of 1 core, six jobs of 2 s; `scancel` of one worker's Slurm job while both
    run: every job ends ok, once in the journal; the cancelled job's work is done again on the other."""
    yade = wrapper(tmp_path / "yade", FAKE_YADE_SLEEP=2)
    ex = executors.make("slurm", cores=1, jobs=2, **folders(tmp_path), **SLURM)
    cancelled, lines = [], []

    def write(line):
        lines.append(line)
        if line.startswith("[1/6]") and not cancelled:
            time.sleep(0.7)  # the next two jobs are running
            running = slurm.queued()
            assert len(running) == 2, running
            subprocess.run(["scancel", running[0]], check=True, timeout=60)
            cancelled.append((running[0], sum(l.startswith("[") for l in lines)))

    with ex:
        ex.start().wait_for_workers(2, timeout=120)
        t0 = time.time()
        recs = jobs.run_jobs(some_jobs(), str(tmp_path / "w"), ex, fake(yade), write=write)
        wall = time.time() - t0
    assert cancelled and cancelled[0][1] == 1  # cancelled after the first of six
    assert slurm.state(cancelled[0][0]) == "CANCELLED"
    assert [r["status"] for r in recs] == ["ok"] * 6, [r["message"] for r in recs]
    keys = [r["key"] for r in journal(tmp_path / "w")]
    assert sorted(keys) == sorted(j.key for j in some_jobs())  # each job once
    assert all((Path(r["out"]) / "uniaxial.json").exists() for r in recs)
    assert len(calls(tmp_path / "yade")) >= 6 and wall < 120
    slurm.wait_empty()


@pytest.mark.slurm
def test_job_over_its_timeout_is_failed(slurm, tmp_path):
    yade = wrapper(tmp_path / "yade", FAKE_YADE_SLEEP=60)
    with executors.make("slurm", cores=1, jobs=1, **folders(tmp_path), **SLURM) as ex:
        rec = jobs.run_jobs(some_jobs(1), str(tmp_path / "w"), ex, fake(yade, timeout=2), write=lambda s: None)[0]
    assert rec["status"] == "failed" and rec["message"] == "timed out after 2 s" and rec["wall_time_s"] < 20
    assert rec["results"] is None and journal(tmp_path / "w")[0]["status"] == "failed"
    pid = int(calls(tmp_path / "yade")[0].split()[0])
    assert not _alive(pid)  # the run was killed on the node
    slurm.wait_empty()


@pytest.mark.slurm
def test_unknown_partition_refused_before_any_job(slurm, tmp_path):
    """queue=no-such-partition: a ValueError naming the setting and Slurm's words, in seconds, with nothing
    submitted (sbatch --test-only); scripts/campaign.py ends on the same message."""
    before = slurm.known()
    yade = wrapper(tmp_path / "yade")
    ex = executors.make("slurm", cores=1, jobs=1, **folders(tmp_path), **dict(SLURM, queue="no-such-partition"))
    t0 = time.time()
    with pytest.raises(ValueError, match=r"Slurm setting.*queue='no-such-partition'") as e, ex:
        jobs.run_jobs(some_jobs(2), str(tmp_path / "w"), ex, fake(yade), write=lambda s: None)
    assert "invalid partition specified: no-such-partition" in str(e.value) and time.time() - t0 < 30
    assert not calls(tmp_path / "yade") and not slurm.queued()
    (tmp_path / "t.txt").write_text("!SCRIPT mu\nscripts/uniaxial.py 0.3\n")
    r = subprocess.run(
        [
            str(BUILD / "bin" / "yade"),
            "-n",
            "-x",
            str(ROOT / "scripts" / "campaign.py"),
            str(tmp_path / "t.txt"),
            f"work={tmp_path / 'cli'}",
            "executor=slurm",
            "queue=nosuch",
            "memory=1GB",
            f"log_directory={tmp_path / 'logs'}",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
        env=dict(os.environ, VGCM_YADE=yade),
    )
    assert r.returncode != 0 and "queue='nosuch'" in r.stdout + r.stderr, r.stdout[-2000:] + r.stderr[-2000:]
    assert not calls(tmp_path / "yade")
    assert slurm.known() == before and not slurm.queued()  # no Slurm job was submitted


@pytest.mark.slurm
def test_calibration_through_slurm(slurm, tmp_path):
    """A calibration (gp, 4 evaluations in batches of 2, the best set over 2 seeds) through executor=slurm
    with the settings in a slurm= file; the fake yade on reduced specimens."""
    from vgcm import calibrate

    (tmp_path / "slurm.cfg").write_text(
        "".join(f"{k} = {v}\n" for k, v in dict(SLURM, cores=2, jobs=1, **folders(tmp_path)).items())
    )
    spec = dict(
        targets={"E": 25.8e9, "sigma_c": 122.1e6},
        free={"mu": {"bounds": [0.2, 0.8]}, "tau": {"bounds": [20e6, 50e6]}},
        fixed={"model": "flexible", "width": 0.02, "height": 0.04},
        budget=4,
        batch=2,
        final_seeds=[1, 2],
        executor="slurm",
        slurm=str(tmp_path / "slurm.cfg"),
        work=str(tmp_path / "w"),
        search_seed=0,
    )
    res = calibrate.calibrate(spec, str(ROOT), fake(), write=lambda s: None)
    assert res["evaluations"] == 4 and res["failed"] == 0 and res["misfit"] < 1
    assert len(journal(tmp_path / "w")) == 5  # 4 evaluations + the best set on seed 2 (seed 1: one of the 4)
    assert (tmp_path / "w" / "calibration.json").exists() and registered(tmp_path / "logs")
    slurm.wait_empty()


@pytest.mark.slurm
def test_a_job_left_running_goes_with_the_cluster(slurm, tmp_path):
    """A batch job still running when the module ends: the fixture's `tools/local-slurm.sh stop` cancels it,
    and its teardown fails if a process of it, or a daemon, is left."""
    out = slurm.run("sbatch", "--parsable", "-p", "debug", "-o", str(tmp_path / "sleep.out"), "--wrap", "sleep 600")
    job = out.strip().split(";")[0]
    t0 = time.time()
    while slurm.state(job) != "RUNNING" and time.time() - t0 < 60:
        time.sleep(0.2)
    assert slurm.state(job) == "RUNNING" and job_processes(slurm.conf)


def test_slurm_check_names_the_refused_setting(tmp_path):
    """slurm_check without a cluster: a stand-in sbatch answering as Slurm 22.05 does."""
    cfg = executors.slurm_config(None, queue="short", walltime="99:00:00", memory="900GB", cores=4)
    sbatch = tmp_path / "sbatch"
    for said, names in (
        ("sbatch: error: invalid partition specified: short", "queue='short'"),
        ("sbatch: error: Requested time limit is invalid (missing or exceeds some limit)", "walltime='99:00:00'"),
        ("sbatch: error: Memory specification can not be satisfied", "memory='900GB'"),
        ("sbatch: error: Requested node configuration is not available", "cores=4, memory='900GB'"),
    ):
        sbatch.write_text(f"#!/bin/sh\ncat > /dev/null\necho '{said}' >&2\nexit 1\n")
        sbatch.chmod(0o755)
        with pytest.raises(ValueError, match=re.escape(f"Slurm settings: {names} (sbatch --test-only: {said})")):
            executors.slurm_check("#!/bin/sh\n", cfg, sbatch=str(sbatch))
    sbatch.write_text(
        "#!/bin/sh\necho 'sbatch: error: Batch job submission failed: Unable to contact slurm "
        "controller (connect failure)' >&2\nexit 1\n"
    )
    with pytest.raises(RuntimeError, match="Slurm cannot be asked"):
        executors.slurm_check("#!/bin/sh\n", cfg, sbatch=str(sbatch))
    with pytest.raises(RuntimeError, match="needs Slurm's /no/sbatch on PATH"):
        executors.slurm_check("#!/bin/sh\n", cfg, sbatch="/no/sbatch")
    sbatch.write_text("#!/bin/sh\ncat > /dev/null\necho 'sbatch: Job 3 to start at now' >&2\n")
    executors.slurm_check("#!/bin/sh\n", cfg, sbatch=str(sbatch))  # accepted: no error
