# SPDX-License-Identifier: GPL-2.0-or-later
"""Where jobs (vgcm.jobs) run: Dask distributed on this machine or on a Slurm cluster, or
YADE's yade-batch (docs/campaigns.md).

    make("local", workers=2)                       # distributed.LocalCluster (the default)
    make("slurm", config="slurm.cfg", jobs=4)      # dask_jobqueue.SLURMCluster, one worker per Slurm job
    make("batch", workers=2)                       # yade-batch -j 2 --no-http

`campaign(argv, root)` is scripts/campaign.py: a yade-batch table's lines as jobs on the executor its
settings name.

Each executor has `workers` and `run(items, settings, done)`: it runs the (job, out) pairs and
calls done(record) in the driver, one record per job, as each finishes.  A Dask executor keeps
its cluster between calls (`with executor:` closes it).  A Dask worker runs one job at a time
per thread: a subprocess, so the workers are threads of the driver (LocalCluster
processes=False) and the jobs themselves run in parallel.

The packages: Debian's python3-dask and python3-distributed, and dask-jobqueue from PyPI in the
venv of tools/install-python-deps.sh ($VGCM_VENV, default ~/.cache/vgcm/venv), whose
site-packages `pydeps()` puts on sys.path after the system ones."""

import glob
import os
import subprocess
import sys
import time

from . import jobs as _jobs

#: Slurm settings (file: `key = value` lines, # comments; flags override): name -> (type, default, what)
SLURM = {
    "cores": (int, 1, "cores of one Slurm job = yade runs at a time in it (each yade -j 1)"),
    "memory": (str, "4GB", "memory of one Slurm job (sbatch --mem)"),
    "walltime": (str, "04:00:00", "wall time of one Slurm job, HH:MM:SS (sbatch -t): longer than the longest run"),
    "queue": (str, None, "partition (sbatch -p)"),
    "account": (str, None, "account (sbatch -A)"),
    "jobs": (int, 1, "Slurm jobs (Dask workers) to start"),
    "python": (str, None, "python on the nodes with distributed (default: the venv's, else this one)"),
    "log_directory": (str, "slurm-logs", "folder of the Slurm jobs' output"),
    "local_directory": (str, None, "scratch folder of the workers on the nodes (default: the job's cwd)"),
    "shared_temp_directory": (
        str,
        None,
        "folder on the shared file system for the workers' temporary TLS "
        "credentials, owner-only files (default: log_directory)",
    ),
}


def pydeps():
    """Put the venv's site-packages (tools/install-python-deps.sh) on sys.path after the system's."""
    venv = os.environ.get("VGCM_VENV", os.path.expanduser("~/.cache/vgcm/venv"))
    for d in sorted(glob.glob(os.path.join(venv, "lib", "python%d.%d" % sys.version_info[:2], "site-packages"))):
        if d not in sys.path:
            sys.path.append(d)


def _need(module, what):
    pydeps()
    try:
        return __import__(module, fromlist=["_"])
    except ImportError as e:
        raise RuntimeError(f"{what} needs {module} ({e}): run tools/install-python-deps.sh") from None


class Dask:
    """Jobs as Dask futures on a cluster made by `factory()` (kept until close())."""

    def __init__(self, factory, workers, scale=None):
        self.factory, self.workers, self.scale = factory, workers, scale
        self.cluster = self.client = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def start(self):
        if self.client is None:
            distributed = _need("distributed", "the Dask executor")
            import logging  # the jobs' own lines are the progress; Dask's INFO lines are noise

            for name in ("distributed", "dask_jobqueue"):
                logging.getLogger(name).setLevel(logging.WARNING)
            self.cluster = self.factory()
            if self.scale:
                self.cluster.scale(jobs=self.scale)
            self.client = distributed.Client(self.cluster)
        return self.client

    def close(self):
        if self.client is not None:
            self.client.close()
            self.cluster.close()
        self.client = self.cluster = None

    def run(self, items, settings, done):
        from distributed import as_completed

        client = self.start()
        futures = {}
        for job, out in items:
            f = client.submit(_jobs.run_job, job, out, settings, pure=False, key=f"{job.name}-{time.time_ns()}")
            futures[f] = (job, out)
        try:
            for f in as_completed(futures):
                job, out = futures.pop(f)
                try:
                    rec = f.result()
                except Exception as e:  # the worker died (a node lost): the job failed, the campaign goes on
                    rec = _jobs.record(job, out, "failed", f"executor: {type(e).__name__}: {e}")
                done(rec)
        finally:
            for f in futures:
                f.cancel()


#: where Dask's HTTP servers listen before `_close_http` closes them (distributed starts one per scheduler and
#: worker, dashboard or not): the loopback interface, never the network
LOOPBACK_HTTP = "127.0.0.1:0"


def _close_http(*nodes):
    """Close the HTTP servers (status routes, metrics, dashboard) of Dask scheduler/worker objects of this
    process: no listening socket is left but the ones the jobs need to reach the scheduler."""
    for node in nodes:
        server = getattr(node, "http_server", None)
        if server is not None:
            server.stop()


def local(workers=2, dashboard=None, processes=False):
    """distributed.LocalCluster with `workers` single-threaded workers, threads of this process
    talking in memory (inproc): no socket listens.  dashboard: an address such as '127.0.0.1:8787' to
    keep the scheduler's dashboard (None: none); processes=True: worker processes on the loopback
    interface."""

    def factory():
        distributed = _need("distributed", "the local executor")
        # memory_limit=0: the jobs' memory is their subprocesses'; a limit would pause the workers on the driver's.
        # host only with processes: in memory (inproc) it is no address, and distributed 2022.12 fails on it
        where = {"host": "127.0.0.1"} if processes else {}
        cluster = distributed.LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=processes,
            dashboard_address=dashboard or LOOPBACK_HTTP,
            **where,
            worker_dashboard_address=LOOPBACK_HTTP,
            memory_limit=0,
        )
        if not processes:
            _close_http(*([] if dashboard else [cluster.scheduler]), *cluster.workers.values())
        return cluster

    return Dask(factory, workers)


def slurm_config(path=None, **flags):
    """The Slurm settings (`SLURM`) from a file of `key = value` lines and flags (not None) over it;
    ValueError naming an unknown key or a bad value."""
    cfg = {k: d for k, (_, d, _) in SLURM.items()}
    given = {}
    if path:
        with open(path) as f:
            for n, line in enumerate(f, 1):
                line = line.split("#", 1)[0].strip()
                if not line:
                    continue
                k, eq, v = line.partition("=")
                if not eq:
                    raise ValueError(f"{path}:{n}: expected key = value, got {line!r}")
                given[k.strip()] = v.strip().strip("'\"")
    given.update({k: v for k, v in flags.items() if v is not None})
    for k, v in given.items():
        if k not in SLURM:
            raise ValueError(f"unknown Slurm setting {k!r}; known: {', '.join(SLURM)}")
        kind = SLURM[k][0]
        try:
            cfg[k] = kind(v)
        except ValueError:
            raise ValueError(f"Slurm setting {k} must be {kind.__name__} ({SLURM[k][2]}), got {v!r}") from None
        if kind is int and cfg[k] < 1:
            raise ValueError(f"Slurm setting {k} must be >= 1, got {v!r}")
    return cfg


def slurm_cluster(cfg, pythonpath=None):
    """The dask_jobqueue.SLURMCluster of `cfg` (slurm_config): one Dask worker of cfg['cores']
    threads per Slurm job; the nodes import vgcm.jobs from `pythonpath` (default: this vgcm's)."""
    jq = _need("dask_jobqueue", "the Slurm executor")
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    venv_python = os.path.join(os.environ.get("VGCM_VENV", os.path.expanduser("~/.cache/vgcm/venv")), "bin", "python")
    python = cfg["python"] or (venv_python if os.path.exists(venv_python) else sys.executable)
    # The scheduler must listen for the workers on the nodes: TLS with temporary credentials (security=True)
    # lets only this campaign's workers in (a bare Dask scheduler runs any pickled task anyone sends it);
    # the HTTP servers (status pages, dashboard) listen on the loopback interface only, and the
    # scheduler's is closed once it runs.
    temp = os.path.abspath(cfg["shared_temp_directory"] or cfg["log_directory"])
    _jobs.private_dir(temp)
    kw = dict(
        cores=cfg["cores"],
        processes=1,
        memory=cfg["memory"],
        walltime=cfg["walltime"],
        queue=cfg["queue"],
        account=cfg["account"],
        python=python,
        log_directory=cfg["log_directory"],
        security=True,
        shared_temp_directory=temp,
        scheduler_options={"dashboard_address": LOOPBACK_HTTP},
        worker_extra_args=["--no-dashboard", "--dashboard-address", LOOPBACK_HTTP],
        job_script_prologue=[
            f"export PYTHONPATH={pythonpath or here}${{PYTHONPATH:+:$PYTHONPATH}}",
            "export OMP_WAIT_POLICY=passive",
            "umask 077",
        ],
    )
    if cfg["local_directory"]:
        kw["local_directory"] = cfg["local_directory"]
    cluster = jq.SLURMCluster(**kw)
    _close_http(cluster.scheduler)
    return cluster


#: words of sbatch's refusals -> the Slurm settings they are about (slurm_check)
SLURM_REFUSALS = (
    ("partition", ("queue",)),
    ("account", ("account",)),
    ("qos", ("account", "queue")),
    ("time limit", ("walltime",)),
    ("memory", ("memory",)),
    ("node configuration", ("cores", "memory")),
    ("cpu", ("cores",)),
    ("processor", ("cores",)),
)


def slurm_check(script, cfg, sbatch="sbatch", timeout=120):
    """Ask Slurm whether it would run the workers' job `script` (sbatch --test-only: nothing is submitted).
    ValueError naming the settings of `cfg` Slurm refuses (an unknown partition or account, a walltime, memory
    or cores over the limits), with sbatch's own words; RuntimeError where Slurm cannot be asked."""
    try:
        p = subprocess.run([sbatch, "--test-only"], input=script, capture_output=True, text=True, timeout=timeout)
    except FileNotFoundError:
        raise RuntimeError(f"executor=slurm needs Slurm's {sbatch} on PATH (is this a Slurm login node?)") from None
    except subprocess.TimeoutExpired:
        raise RuntimeError(f"{sbatch} --test-only did not answer in {timeout} s (is slurmctld reachable?)") from None
    if p.returncode == 0:
        return
    why = " ".join(l.strip() for l in (p.stderr + p.stdout).splitlines() if l.strip()) or f"exit status {p.returncode}"
    low = why.lower()
    if any(w in low for w in ("contact slurm controller", "connection refused", "configuration source", "slurm.conf")):
        raise RuntimeError(f"executor=slurm: Slurm cannot be asked (sbatch --test-only): {why}")
    names = [k for word, keys in SLURM_REFUSALS if word in low for k in keys]
    names = list(dict.fromkeys(names)) or ["queue", "account", "cores", "memory", "walltime"]
    settings = ", ".join(f"{k}={cfg.get(k)!r}" for k in names)
    raise ValueError(
        f"Slurm refuses the workers' job of these Slurm settings: {settings} "
        f"(sbatch --test-only: {why}); no job was submitted"
    )


def slurm(config=None, **flags):
    """Jobs on a Slurm cluster through dask-jobqueue (settings: `SLURM`, slurm_config).  Before any worker
    is submitted, slurm_check asks Slurm whether it takes the job script (a bad setting: ValueError)."""
    cfg = slurm_config(config, **flags)

    def factory():
        cluster = slurm_cluster(cfg)
        try:
            slurm_check(cluster.job_script(), cfg)
        except BaseException:
            cluster.close()
            raise
        return cluster

    ex = Dask(factory, cfg["jobs"] * cfg["cores"], scale=cfg["jobs"])
    ex.config = cfg
    return ex


class _NoResources:
    """An executor that holds nothing to release (a context manager whose exit does nothing)."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        pass

    def close(self):
        pass


class Batch(_NoResources):
    """Jobs through YADE's yade-batch: a table of the jobs (work/batch/batch-N.txt), job logs
    next to it, `yade-batch -j workers --job-threads=threads`; each job's record as its log ends."""

    def __init__(self, workers=2, batch=None, poll=1.0):
        self.workers, self.batch, self.poll, self.n = workers, batch, poll, 0

    def table(self, items, settings):
        """The yade-batch table of (job, out) items: !SCRIPT, every parameter, seed, OUT."""
        cols = sorted({k for j, _ in items for k in j.params})
        rows = ["!SCRIPT " + " ".join(cols + ["seed", "OUT"])]
        for j, out in items:
            missing = [k for k in cols if k not in j.params]
            if missing:
                raise ValueError(f"yade-batch jobs of one call need the same parameters; {j.name} lacks {missing}")
            vals = [repr(j.params[k]) for k in cols] + [repr(j.seed), repr(out)]
            if any(" " in v or "\t" in v for v in vals):
                raise ValueError(f"yade-batch table values cannot hold blanks: {vals}")
            rows.append(" ".join([settings.script(j)] + vals))
        return "\n".join(rows) + "\n"

    def run(self, items, settings, done):
        if not items:
            return
        folder = os.path.join(getattr(self, "work", None) or os.path.dirname(items[0][1]), "batch")
        _jobs.private_dir(folder)
        self.n += 1
        stem = os.path.join(folder, f"batch-{os.getpid()}-{self.n}")
        with _jobs.private_open(stem + ".txt") as f:
            f.write(self.table(items, settings))
        for _, out in items:
            _jobs.private_dir(out)
            for old in glob.glob(os.path.join(out, "*.json")):
                os.remove(old)
        batch = self.batch or os.path.join(settings.root, "build", "bin", "yade-batch")
        # --no-http: no status page (it would serve every job's log to whoever reaches 127.0.0.1)
        cmd = [
            batch,
            "-j",
            str(self.workers),
            f"--job-threads={settings.threads}",
            "--nice=0",
            "--no-http",
            f"--log={stem}.%.log",
            stem + ".txt",
        ]
        if settings.timeout:
            cmd.insert(1, f"--executable=timeout -k 10 {settings.timeout:g} {settings.yade}")
        else:
            cmd.insert(1, f"--executable={settings.yade}")
        env = dict(os.environ)
        env.pop("YADE_BATCH", None)
        t0 = time.time()
        pending = {i + 2: it for i, it in enumerate(items)}  # table line -> (job, out)
        with _jobs.private_open(stem + ".out") as log:
            proc = subprocess.Popen(
                cmd,
                cwd=settings.root,
                env=env,
                stdout=log,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
                start_new_session=True,
                umask=_jobs.UMASK,
            )
            try:
                while pending:
                    ended = proc.poll() is not None
                    for line, (job, out) in list(pending.items()):
                        status = _batch_status(f"{stem}.{line}.log")
                        if status is None and not ended:
                            continue
                        del pending[line]
                        done(self._record(job, out, status, f"{stem}.{line}.log", settings, time.time() - t0))
                    if not ended:
                        time.sleep(self.poll)
            except BaseException:
                _jobs._kill(proc)
                raise
            proc.wait()

    @staticmethod
    def _record(job, out, status, log, settings, wall):
        if status is None:
            return _jobs.record(job, out, "failed", f"yade-batch ended without running it ({log})", wall)
        if status != 0 and settings.timeout and status in (124 << 8, 137 << 8):
            return _jobs.record(job, out, "failed", f"timed out after {settings.timeout:g} s", wall)
        return _jobs.finish(job, out, 0 if status == 0 else status >> 8 or status, _batch_duration(log) or wall, log)


def _batch_status(log):
    """The exit status yade-batch wrote at the end of a job's log (None: not finished)."""
    try:
        with open(log, errors="replace") as f:
            text = f.read()
    except OSError:
        return None
    i = text.rfind("=================== JOB SUMMARY")
    if i < 0 or "\nfinished:" not in text[i:]:
        return None
    for line in text[i:].splitlines():
        if line.startswith("status  :"):
            return int(line.split(":")[1].split()[0])
    return None


def _batch_duration(log):
    """The job's duration from its log summary (HH:MM:SS) [s]."""
    with open(log, errors="replace") as f:
        for line in f:
            if line.startswith("duration:"):
                try:
                    h, m, s = (float(x) for x in line.split(":", 1)[1].strip().split(":"))
                    return 3600 * h + 60 * m + s
                except ValueError:
                    return None
    return None


class Serial(_NoResources):
    """Jobs one after the other in the driver (no Dask): debugging, and exact resume tests."""

    workers = 1

    def run(self, items, settings, done):
        for job, out in items:
            done(_jobs.run_job(job, out, settings))


NAMES = ("local", "slurm", "batch", "serial")
#: the key=value settings of the scripts (campaign.py, calibrate.py) that choose the executor
FLAGS = ("executor", "workers", "slurm") + tuple(k for k in SLURM if k != "python")


def make(name="local", workers=2, config=None, **slurm_flags):
    """The executor `name` (`NAMES`): 'local' (LocalCluster, `workers` workers), 'slurm' (config: the
    Slurm settings file; slurm_flags over it), 'batch' (yade-batch -j workers), 'serial'."""
    if name not in NAMES:
        raise ValueError(f"executor must be one of {', '.join(NAMES)}, got {name!r}")
    if name != "slurm" and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers must be an integer >= 1, got {workers!r}")
    if name == "local":
        return local(workers)
    if name == "batch":
        return Batch(workers)
    if name == "serial":
        return Serial()
    return slurm(config, **slurm_flags)


def from_settings(kv):
    """The executor of the scripts' settings (`FLAGS`: executor, workers, slurm=FILE, cores, memory, ...)."""
    flags = {k: kv[k] for k in SLURM if k in kv and k != "python"}
    return make(kv.get("executor", "local"), kv.get("workers", 2), kv.get("slurm"), **flags)


#: scripts/campaign.py's settings (beside vgcm.executors.FLAGS)
CAMPAIGN = ("work", "timeout", "threads", "retry_failed")


def campaign(argv, root):
    """scripts/campaign.py TABLE [executor=local|slurm|batch|serial] [workers=N] [key=value ...]:
    every line of a yade-batch table as a job; the journal in work= (default runs/campaigns/<table>)."""
    if not argv or "=" in argv[0]:
        raise ValueError("usage: campaign.py TABLE [executor=local|slurm|batch] [workers=N] [timeout=S] [work=DIR] ...")
    table = argv[0]
    kv = _jobs.settings_from(argv[1:], FLAGS + CAMPAIGN)
    work = kv.get("work") or os.path.join("runs", "campaigns", os.path.splitext(os.path.basename(table))[0])
    settings = _jobs.Settings(root, threads=kv.get("threads", 1), timeout=kv.get("timeout"))
    todo = _jobs.table_jobs(table)
    with from_settings(kv) as ex:
        recs = _jobs.run_jobs(todo, os.path.join(root, work), ex, settings, retry_failed=bool(kv.get("retry_failed")))
    failed = [r for r in recs if r["status"] != "ok"]
    for r in failed:
        print(f"FAILED {r['test']} {r['out']}: {r['message']}")
    print(
        f"campaign {table}: {len(recs) - len(failed)} ok, {len(failed)} failed; journal {os.path.join(work, _jobs.JOURNAL)}"
    )
    return 1 if failed else 0
