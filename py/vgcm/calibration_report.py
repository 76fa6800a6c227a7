# SPDX-License-Identifier: GPL-2.0-or-later
"""What a calibration reports (vgcm.calibrate): the result dict and the files of its work folder.

result(...)             the calibration.json dict: best set, targets over the final seeds, posterior, history
reproduce(prob, params) test -> the command that runs it with `params`
fmt(name, value)        a target's value in its unit (calibration_spec.UNITS)
markdown(prob, res)     the text of calibration.md
write(work, prob, res, history)   calibration.json and calibration.md (vgcm.outputs), convergence.png and
                        scatter.png (vgcm.plots)"""

import os
import statistics

from .calibration_spec import UNITS


def result(prob, spec, history, best, per_seed, search, wall):
    """The calibration.json dict of a finished search (`history`, its `best` entry) and the best set's re-runs
    (`per_seed`: the measured targets at each final seed); `wall`: the run time [s]."""
    post, ess = search.posterior()
    targets = {}
    for n, t in prob.targets.items():
        vals = [y[n] for y in per_seed if y[n] is not None]
        mean = statistics.fmean(vals) if vals else None
        targets[n] = {
            "target": t["value"],
            "weight": t["weight"],
            "scatter": t["scatter"],
            "search": best["measured"][n],
            "mean": mean,
            "std": statistics.stdev(vals) if len(vals) > 1 else None,
            "seeds": len(vals),
            "error": None if mean is None else (mean - t["value"]) / t["value"],
        }
    return {
        "best": best["params"],
        "misfit": best["misfit"],
        "targets": targets,
        "posterior": post,
        "posterior_ess": ess,
        "free": {k: {"bounds": list(v["bounds"]), "scale": v["scale"]} for k, v in prob.free.items()},
        "fixed": prob.fixed,
        "tests": prob.tests,
        "seed": prob.seed,
        "final_seeds": prob.final_seeds,
        "backend": prob.backend,
        "evaluations": len(history),
        "failed": sum(bool(h["failed"]) for h in history),
        "runs": (len(history) + len([s for s in prob.final_seeds if s != prob.seed])) * len(prob.tests),
        "wall_time_s": wall,
        "history": history,
        "reproduce": reproduce(prob, best["params"]),
        "command": spec.get("command", ""),
    }


def reproduce(prob, params):
    """Test -> the command that runs it with `params` at the search's seed: each test gets the fixed parameters it
    has (as its jobs do) and the free ones."""
    out = {}
    for t in prob.tests:
        args = " ".join(f"{k}={v!r}" for k, v in sorted(dict(prob.per_test[t], **params).items()))
        out[t] = f"build/bin/yade -j 1 -n -x scripts/{t}.py {args} seed={prob.seed} OUT=runs/best/{t}"
    return out


def fmt(name, v):
    """A target's value in its unit (UNITS), '-' for None."""
    if v is None:
        return "-"
    scale, unit = UNITS[name]
    return f"{v * scale:.4g}{(' ' + unit) if unit else ''}"


def markdown(prob, res):
    """The text of calibration.md: the targets against the search and the final seeds, the posterior, how to
    reproduce the best set."""
    lines = [
        f"# Calibration: {prob.fixed['model']} model, {prob.fixed['law']} law",
        "",
        f"Backend {res['backend']}; {res['evaluations']} evaluations ({res['failed']} failed), {res['runs']} lab-test "
        f"runs ({', '.join(prob.tests)}), {res['wall_time_s'] / 60:.1f} min wall; best misfit {res['misfit']:.4g} "
        f"(search seed {prob.seed}).",
        "",
        "| target | target value | search (seed %d) | mean ± std over seeds %s | error |"
        % (prob.seed, ", ".join(map(str, prob.final_seeds))),
        "|---|---|---|---|---|",
    ]
    for n, t in res["targets"].items():
        err = "-" if t["error"] is None else f"{100 * t['error']:+.1f} %"
        lines.append(
            f"| {n} | {fmt(n, t['target'])} | {fmt(n, t['search'])} | {fmt(n, t['mean'])} ± "
            f"{fmt(n, t['std'])} | {err} |"
        )
    lines += [
        "",
        f"| parameter | best | posterior mean ± std (ESS {res['posterior_ess']:.0f}) | bounds | scale |",
        "|---|---|---|---|---|",
    ]
    for k in prob.names:
        p = res["posterior"][k]
        lines.append(
            f"| {k} | {res['best'][k]:.5g} | {p['mean']:.4g} ± {p['std']:.2g} | {prob.free[k]['bounds'][0]:g} – "
            f"{prob.free[k]['bounds'][1]:g} | {prob.free[k]['scale']} |"
        )
    lines += (
        [
            "",
            "Fixed: " + ", ".join(f"{k}={v!r}" for k, v in prob.fixed.items()),
            "",
            "Reproduce the best set:",
            "",
            "```",
        ]
        + list(res["reproduce"].values())
        + ["```", ""]
    )
    if res["command"]:
        lines += ["The calibration:", "", "```", res["command"], "```", ""]
    return "\n".join(lines)


def write(work, prob, res, history):
    """calibration.json, calibration.md, convergence.png and scatter.png in `work` (vgcm.outputs, vgcm.plots)."""
    from . import outputs, plots

    os.makedirs(work, exist_ok=True)
    outputs.write_json(os.path.join(work, "calibration.json"), res)
    outputs.write_text(os.path.join(work, "calibration.md"), markdown(prob, res))
    scales = {k: prob.free[k]["scale"] for k in prob.names}
    targets = {t: (prob.targets[t]["value"], UNITS[t]) for t in prob.targets}
    plots.plot_calibration(work, history, prob.names, scales, targets)
