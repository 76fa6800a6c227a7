# SPDX-License-Identifier: GPL-2.0-or-later
"""Lab tests as jobs: one subprocess each, a journal, resume (docs/campaigns.md).

    job = Job("uniaxial", {"model": "flexible", "width": 0.02}, seed=1)
    record = run_job(job, out, Settings(root))     # yade -j 1 -n -x scripts/uniaxial.py key=value ... OUT=out
    records = run_jobs(jobs, work, executor)       # vgcm.executors; journal work/journal.jsonl

A job is (lab test, parameters, seed).  Its key is a hash of those three (values by `repr`, so
a float reaches the script with every bit); its output folder is work/jobs/<test>-s<seed>-<key>
unless the job names one (a campaign table's OUT column).  run_jobs appends one JSON line per
finished job to work/journal.jsonl and, run again, takes every job already recorded there
from the journal instead of running it: an interrupted campaign resumes where it stopped,
and a rerun of a finished one runs nothing.

A record is a dict: key, test, seed, params, out, status ('ok' | 'failed'), message (why it
failed), wall_time_s, results (the scalar entries of OUT/<test>.json and its cracks).  A job
fails on a non-zero exit (its message: the last error line of its log), a timeout, a missing
or unreadable JSON, a run without a confirmed peak (vgcm.stops.no_peak_in) or a non-finite
result; a failed record carries no results, so no failure enters a result as a number.

This module imports only the standard library and vgcm.stops: Dask workers (vgcm.executors) import it
without YADE."""

import hashlib
import json
import math
import os
import re
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field

from . import stops
from .parameters import literal

#: the umask of a job's process: its folder, log and files are its owner's only (inputs and results a
#: user may not want to share on a cluster node)
UMASK = 0o077


def private_dir(path):
    """makedirs(path) with mode 0700 (an existing folder is set to 0700 too); returns path."""
    os.makedirs(path, mode=0o700, exist_ok=True)
    os.chmod(path, 0o700)
    return path


def private_open(path, mode="w"):
    """open(path, mode) for writing, the file created (or reset) to mode 0600."""
    fd = os.open(path, os.O_WRONLY | os.O_CREAT | (os.O_APPEND if "a" in mode else os.O_TRUNC), 0o600)
    os.fchmod(fd, 0o600)
    return os.fdopen(fd, mode)


JOURNAL = "journal.jsonl"


@dataclass
class Job:
    """One lab-test run.

    test    the lab test (vgcm.lab.TESTS): the script scripts/<test>.py writes OUT/<test>.json
    params  script parameters (vgcm.config.parameters), without seed and OUT; Python values
    seed    the packing seed
    script  the script, if not scripts/<test>.py (a campaign table's !SCRIPT)
    out     the output folder, if not the work folder's jobs/<test>-s<seed>-<key>"""

    test: str
    params: dict = field(default_factory=dict)
    seed: int = 1
    script: str = ""
    out: str = ""

    def __post_init__(self):
        if not re.fullmatch(r"[A-Za-z_]\w*", str(self.test)):
            raise ValueError(f"test must be a lab test name (a script in scripts/), got {self.test!r}")
        for k in ("seed", "OUT"):
            if k in self.params:
                raise ValueError(f"{k} is a field of the job, not a parameter (params={self.params!r})")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int):
            raise ValueError(f"seed must be an integer, got {self.seed!r}")

    @property
    def key(self):
        """12 hex digits of the hash of (test, params, seed): the same for the same run."""
        text = json.dumps([self.test, sorted((k, repr(v)) for k, v in self.params.items()), self.seed])
        return hashlib.sha256(text.encode()).hexdigest()[:12]

    @property
    def name(self):
        return f"{self.test}-s{self.seed}-{self.key}"

    def arguments(self):
        """key=value arguments of the script (repr: the script's literal_eval gives the same value)."""
        return [f"{k}={v!r}" for k, v in sorted(self.params.items())] + [f"seed={self.seed!r}"]

    def output(self, work):
        return self.out or os.path.join(work, "jobs", self.name)


@dataclass
class Settings:
    """How a job runs: the repository root (its scripts/ and build/bin/yade), the yade command,
    threads per run (yade -j) and the per-job timeout [s] (None: none)."""

    root: str = "."
    yade: str = ""
    threads: int = 1
    timeout: float = None

    def __post_init__(self):
        self.root = os.path.abspath(self.root)
        self.yade = self.yade or os.environ.get("VGCM_YADE") or os.path.join(self.root, "build", "bin", "yade")
        if isinstance(self.threads, bool) or not isinstance(self.threads, int) or self.threads < 1:
            raise ValueError(f"threads must be an integer >= 1, got {self.threads!r}")
        if self.timeout is not None and not (isinstance(self.timeout, (int, float)) and self.timeout > 0):
            raise ValueError(f"timeout must be a number of seconds > 0 (or None), got {self.timeout!r}")

    def script(self, job):
        s = job.script or os.path.join("scripts", job.test + ".py")
        return s if os.path.isabs(s) else os.path.join(self.root, s)

    def command(self, job, out):
        return [self.yade, "-j", str(self.threads), "-n", "-x", self.script(job)] + job.arguments() + [f"OUT={out}"]


def record(job, out, status, message="", wall=0.0, results=None):
    """The journal record of a finished job."""
    return {
        "key": job.key,
        "test": job.test,
        "seed": job.seed,
        "params": {k: repr(v) for k, v in job.params.items()},
        "script": job.script,
        "out": out,
        "status": status,
        "message": message,
        "wall_time_s": round(wall, 3),
        "results": results if status == "ok" else None,
        "finished": time.strftime("%Y-%m-%dT%H:%M:%S"),
    }


def run_job(job, out, settings):
    """Run one job as a subprocess in the repository root, its output in `out` (log: out/job.log);
    returns its record (never raises for a failed run)."""
    t0 = time.time()
    private_dir(out)
    json_path = os.path.join(out, job.test + ".json")
    if os.path.exists(json_path):  # an interrupted earlier run's: not this run's result
        os.remove(json_path)
    env = dict(os.environ)
    env.pop("YADE_BATCH", None)  # a driver run from yade-batch: its table is not this job's
    log_path = os.path.join(out, "job.log")
    with private_open(log_path) as log:
        proc = subprocess.Popen(
            settings.command(job, out),
            cwd=settings.root,
            env=env,
            stdout=log,
            stderr=subprocess.STDOUT,
            stdin=subprocess.DEVNULL,
            start_new_session=True,
            umask=UMASK,
        )
        try:
            code = proc.wait(timeout=settings.timeout)
        except subprocess.TimeoutExpired:
            _kill(proc)
            return record(job, out, "failed", f"timed out after {settings.timeout:g} s", time.time() - t0)
        except BaseException:  # an interrupt: take the run down with the driver
            _kill(proc)
            raise
    return finish(job, out, code, time.time() - t0, log_path)


def _kill(proc):
    try:
        os.killpg(proc.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    proc.wait()


def finish(job, out, code, wall, log_path):
    """The record of a run that ended with exit status `code`: its results, or why it failed."""
    if code != 0:
        return record(job, out, "failed", f"exit status {code}: {error_line(log_path)}", wall)
    json_path = os.path.join(out, job.test + ".json")
    try:
        with open(json_path) as f:
            data = json.load(f)
    except FileNotFoundError:
        return record(job, out, "failed", f"no {json_path} ({error_line(log_path)})", wall)
    except ValueError as e:
        return record(job, out, "failed", f"unreadable {json_path}: {e}", wall)
    message = failure(data)
    if message:
        return record(job, out, "failed", message, wall)
    return record(job, out, "ok", "", wall, results(data))


def failure(data):
    """Why the JSON of a finished run is not a result ('' if it is): no confirmed peak, a peak
    without a crack (`not_a_strength`, vgcm.lab), a control that could not establish its quasi-static
    evidence (vgcm.evidence), or a non-finite number."""
    for run in [data] + list(data.get("runs") or []):
        if run.get("not_a_strength"):
            where = f" at confinement {run['confinement'] / 1e6:g} MPa" if "confinement" in run else ""
            return f"{run['not_a_strength']}{where}"
        stop = str(run.get("stop", ""))
        if stops.no_peak_in(run):
            where = f" at confinement {run['confinement'] / 1e6:g} MPa" if "confinement" in run else ""
            return f"no peak{where}: the run ended on '{stop}'"
        qs = run.get("quasi_static") or {}
        if qs.get("established") is False:  # vgcm.evidence: a control that could not bracket its strength
            return f"no quasi-static evidence ({qs.get('method')}): {qs.get('why')}"
    for k, v in results(data).items():
        if isinstance(v, float) and not math.isfinite(v):
            return f"{k} = {v} (not finite)"
    return ""


def results(data):
    """The scalar entries of a lab test's JSON and its crack counts (not its inputs or sub-runs)."""
    out = {k: v for k, v in data.items() if v is None or isinstance(v, (bool, int, float, str))}
    if isinstance(data.get("cracks"), dict):
        out["cracks"] = dict(data["cracks"])
    return out


def error_line(log_path, lines=200):
    """The last line of a log that names an error (Python 'XxxError: ...'), else its last line."""
    try:
        with open(log_path, errors="replace") as f:
            tail = f.readlines()[-lines:]
    except OSError:
        return "no log"
    tail = [l.strip() for l in tail if l.strip()]
    for l in reversed(tail):
        if re.match(r"^(\w+\.)*\w*(Error|Exception)\b", l):
            return l
    return tail[-1] if tail else "empty log"


class Journal:
    """work/journal.jsonl: one JSON line per finished job (appended, flushed to disk)."""

    def __init__(self, work):
        private_dir(work)
        self.path = os.path.join(work, JOURNAL)

    def records(self):
        """key -> the last record of that job (a torn last line from a killed driver is skipped)."""
        out = {}
        if os.path.exists(self.path):
            with open(self.path) as f:
                for line in f:
                    try:
                        r = json.loads(line)
                    except ValueError:
                        continue
                    out[r["key"]] = r
        return out

    def append(self, rec):
        with private_open(self.path, "a") as f:
            f.write(json.dumps(rec) + "\n")
            f.flush()
            os.fsync(f.fileno())


class Progress:
    """One line per finished job and a campaign line: done/failed/running, ETA."""

    def __init__(self, total, workers, write=print, label=""):
        self.total, self.workers, self.write, self.label = total, max(1, workers), write, label
        self.done = self.failed = 0
        self.t0 = time.time()

    def __call__(self, rec, fmt=None):
        self.done += 1
        self.failed += rec["status"] != "ok"
        what = fmt(rec) if fmt else summary(rec)
        left = self.total - self.done
        rate = (time.time() - self.t0) / self.done
        eta = f"ETA {_duration(rate * left)}" if left else f"took {_duration(time.time() - self.t0)}"
        self.write(
            f"{self.label}[{self.done}/{self.total}] {rec['status']:6s} {rec['test']} seed {rec['seed']} "
            f"({rec['wall_time_s']:.1f} s, {rec['out']}): {what}"
        )
        self.write(
            f"{self.label}campaign: {self.done - self.failed} done, {self.failed} failed, "
            f"{min(self.workers, left)} running, {left - min(self.workers, left)} waiting; {eta}"
        )
        sys.stdout.flush()


def _duration(s):
    return f"{s:.0f} s" if s < 120 else f"{s / 60:.1f} min" if s < 7200 else f"{s / 3600:.1f} h"


def summary(rec):
    """A few words of a record: its main results, or its message."""
    if rec["status"] != "ok":
        return rec["message"]
    r, words = rec["results"], []
    for k, unit, scale in (
        ("E", "GPa", 1e-9),
        ("nu", "", 1),
        ("peak_stress", "MPa", 1e-6),
        ("c", "MPa", 1e-6),
        ("phi_deg", "deg", 1),
    ):
        if isinstance(r.get(k), (int, float)):
            words.append(f"{k} {r[k] * scale:.4g}{(' ' + unit) if unit else ''}")
    return ", ".join(words) or "ok"


def run_jobs(jobs, work, executor, settings=None, write=print, retry_failed=False, label=""):
    """Run every job not yet in the journal of `work` through `executor` (vgcm.executors); returns
    the records in the order of `jobs` (a job given twice runs once).  Failed jobs recorded in the
    journal are not rerun unless retry_failed."""
    settings = settings or Settings()
    journal = Journal(work)
    known = journal.records()
    todo, seen = [], set()
    out = lambda j: os.path.join(settings.root, j.output(work))  # relative OUT: from the repository root
    for j in jobs:
        r = known.get(j.key)
        if j.key in seen or (
            r
            and (
                r["status"] == "ok"
                and os.path.exists(os.path.join(r["out"], j.test + ".json"))
                or r["status"] != "ok"
                and not retry_failed
            )
        ):
            continue
        seen.add(j.key)
        todo.append(j)
    if len(todo) < len({j.key for j in jobs}):
        write(f"{label}journal {journal.path}: {len({j.key for j in jobs}) - len(todo)} of the jobs already done")
    progress = Progress(len(todo), getattr(executor, "workers", 1), write, label)

    def done(rec):
        journal.append(rec)
        known[rec["key"]] = rec
        progress(rec)

    if todo:
        executor.work = work  # where an executor keeps its own files (yade-batch tables, logs)
        executor.run([(j, out(j)) for j in todo], settings, done)
    return [known[j.key] for j in jobs]


def table_jobs(path):
    """The jobs of a yade-batch table (scripts/tables/*.txt): one per line; !SCRIPT gives the test
    (its script's name), the other columns its parameters (Python literals), seed and OUT its seed
    and output folder.  Needs YADE (yade.utils.TableParamReader reads the table as yade-batch does)."""
    from yade.utils import TableParamReader

    out = []
    for line, row in sorted(TableParamReader(path).paramDict().items()):
        row = dict(row)
        script = row.pop("!SCRIPT", None) or row.pop("SCRIPT", None)
        if not script:
            raise ValueError(f"{path}:{line}: the table needs a !SCRIPT column (the lab test of each line)")
        row.pop("description", None)
        params = {k: literal(v) for k, v in row.items() if not k.startswith("!")}
        seed = params.pop("seed", 1)
        job_out = params.pop("OUT", "")
        out.append(Job(os.path.splitext(os.path.basename(script))[0], params, seed, script, job_out))
    return out


def settings_from(argv, known):
    """key=value arguments (Python literals; bare words strings) -> dict; ValueError for a key not in
    `known` (None: any key): vgcm.parameters.parse."""
    from .parameters import parse

    return parse(argv, known, what="setting", aliases={})
