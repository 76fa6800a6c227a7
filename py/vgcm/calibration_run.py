# SPDX-License-Identifier: GPL-2.0-or-later
"""The calibration loop (vgcm.calibrate.calibrate): batches of points from the search, their lab-test jobs
through vgcm.jobs and an executor, the best set re-run over the final seeds, the report written.  The packing
seed is fixed during the search (common random numbers); the best set's spread over `final_seeds` is reported."""

import math
import os
import time

from . import calibration_report as report
from . import jobs as _jobs
from .calibration_search import SEARCHES
from .calibration_spec import Problem


def calibrate(spec, root=".", settings=None, write=print):
    """Run the calibration of `spec` (its settings: vgcm.calibration_spec); returns the calibration.json dict.
    Every setting is checked before any job runs (ValueError naming it)."""
    from . import executors

    t0 = time.time()
    prob = Problem({k: v for k, v in spec.items() if k not in ("command",)})
    exec_kv = {k: spec[k] for k in executors.FLAGS if k in spec}
    work = os.path.join(root, spec.get("work") or "runs/calibration")
    settings = settings or _jobs.Settings(root, threads=spec.get("threads", 1), timeout=spec.get("timeout"))
    executor = executors.from_settings(exec_kv)
    search = SEARCHES[prob.backend](prob)
    history = []  # (u, kw, y, misfit) per evaluated point
    with executor:
        while len(history) < prob.budget:
            n = min(prob.batch, prob.budget - len(history))
            batch = [(u, prob.point(u)) for u in search.ask(n)]
            for _, kw in batch:
                prob.check_point(kw)
            todo = [j for _, kw in batch for j in prob.jobs(kw, prob.seed)]
            recs = {r["key"]: r for r in _jobs.run_jobs(todo, work, executor, settings, write=write, label="  ")}
            ys = []
            for u, kw in batch:
                y = prob.measure([recs[j.key] for j in prob.jobs(kw, prob.seed)])
                history.append(
                    {
                        "u": [float(x) for x in u],
                        "params": kw,
                        "measured": y,
                        "misfit": prob.misfit(y),
                        "failed": [
                            r["message"] for j in prob.jobs(kw, prob.seed) for r in [recs[j.key]] if r["status"] != "ok"
                        ],
                    }
                )
                ys.append(y)
            search.tell([u for u, _ in batch], ys)
            write(_progress_line(prob, history, t0))
        best = min(history, key=lambda h: h["misfit"])
        if not math.isfinite(best["misfit"]):
            raise RuntimeError(f"every one of the {len(history)} evaluations failed: {history[-1]['failed']}")
        write(f"re-running the best set over seeds {prob.final_seeds}")
        final = _jobs.run_jobs(
            [j for s in prob.final_seeds for j in prob.jobs(best["params"], s)],
            work,
            executor,
            settings,
            write=write,
            label="final ",
        )
    per_seed = [prob.measure([r for r in final if r["seed"] == s]) for s in prob.final_seeds]
    result = report.result(prob, spec, history, best, per_seed, search, time.time() - t0)
    report.write(work, prob, result, history)
    write(f"wrote {os.path.join(work, 'calibration.json')} and calibration.md")
    return result


def _progress_line(prob, history, t0):
    best = min(history, key=lambda h: h["misfit"])
    n, failed = len(history), sum(bool(h["failed"]) for h in history)
    errs = ", ".join(
        f"{k} {100 * (y / prob.targets[k]['value'] - 1):+.1f} %" for k, y in best["measured"].items() if y is not None
    )
    rate = (time.time() - t0) / n
    return (
        f"calibration: {n}/{prob.budget} evaluations ({failed} failed), best misfit {best['misfit']:.4g} ({errs}); "
        f"ETA {_jobs._duration(rate * (prob.budget - n))}"
    )
