# SPDX-License-Identifier: GPL-2.0-or-later
"""Markdown tables of finished runs (the dicts of their OUT/<test>.json): a summary of any batch, and the
rate-convergence table of a quasi-static check (docs/studies/quasi-static.md).  Standard library only.

    yade -n -x scripts/summarize.py runs/table1        -> runs/table1/summary.md
    yade -n -x scripts/rate_table.py runs/quasistatic-seeds [key=KEY]   -> runs/quasistatic-seeds/rates.md"""

import csv
import glob
import json
import os
import statistics

from ..loading import SOURCE_RATE

SUMMARY_COLUMNS = (
    ("test", "test", None),
    ("model", "model", None),
    ("law", "law", None),
    ("seed", "seed", None),
    ("rate", "rate [m/step]", None),
    ("E", "E [GPa]", 1e9),
    ("nu", "nu", 1),
    ("peak_stress", "peak [MPa]", 1e6),
    ("tensile_strength_direct", "sigma_t,dir [MPa]", 1e6),
    ("tensile_strength_indirect", "sigma_t,ind [MPa]", 1e6),
    ("c", "c [MPa]", 1e6),
    ("phi_deg", "phi [deg]", 1),
    ("hb_m", "m_HB", 1),
    ("steps", "steps", None),
    ("wall_time_s", "wall [s]", 1),
)

#: the strength a rate-convergence table follows, per test
STRENGTH_KEY = {
    "uniaxial": "peak_stress",
    "biaxial": "peak_stress",
    "tension": "tensile_strength_direct",
    "brazilian": "tensile_strength_indirect",
}


def read_curves(path):
    """The columns of a run's CSV curves (OUT/<test>.csv) as lists of floats ({} for a file without rows)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def load_runs(folder):
    """The result dicts of every JSON below folder (recursively, in path order) that has run parameters."""
    runs = []
    for path in sorted(glob.glob(os.path.join(folder, "**", "*.json"), recursive=True)):
        with open(path) as f:
            runs.append(json.load(f))
    return [d for d in runs if "params" in d]


def summary_table(jsons):
    """A markdown table of finished runs (the dicts of their OUT/<test>.json), one row each."""
    head = "| OUT | " + " | ".join(h for _, h, _ in SUMMARY_COLUMNS) + " |"
    rows = [head, "|" + "---|" * (len(SUMMARY_COLUMNS) + 1)]
    for d in jsons:
        cells = [str(d["params"]["OUT"])]
        for key, _, scale in SUMMARY_COLUMNS:
            v = d.get(key, d["params"].get(key))
            if v is None:
                cells.append("-")
            elif scale is None:
                cells.append(f"{v:g}" if isinstance(v, float) else str(v))
            else:
                cells.append(f"{v / scale:.4g}")
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows) + "\n"


def rate_table(jsons, key=None, source_rate=SOURCE_RATE):
    """Markdown table of a rate-convergence batch: per test and loading rate, the mean and sample
    standard deviation over the seeds of the strength (`key`, default STRENGTH_KEY of the test), the
    change of the mean from the next faster rate (where both have >= 2 seeds) and, for seed 1 alone,
    the same change (one assembly, no seed scatter).  Runs of more than one (model, law) are grouped by
    model, law and test ("rigid bilinear uniaxial"), else by test.
    jsons: result dicts (OUT/<test>.json) with params 'rate' and 'seed'."""
    groups, steps_of = {}, {}
    # the runs' model and law (the law from the material when params leave it at its default)
    kind = lambda d: (
        d["params"].get("model", "flexible"),
        (d.get("material") or {}).get("law") or d["params"].get("law", "brittle"),
    )
    kinds = {kind(d) for d in jsons}
    for d in jsons:
        k = key or STRENGTH_KEY.get(d.get("test"))
        if k is None or d.get(k) is None:
            continue
        g = " ".join(kind(d)) + " " + d["test"] if len(kinds) > 1 else d["test"]
        groups.setdefault(g, {}).setdefault(d["params"]["rate"], {})[d["params"]["seed"]] = d[k]
        steps_of.setdefault(g, {}).setdefault(d["params"]["rate"], {})[d["params"]["seed"]] = d["steps"]
    lines = [
        "| test | rate (× source) | seeds | mean [MPa] | std [MPa] | Δ mean | seed 1 [MPa] | Δ seed 1 | steps (mean) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for test in sorted(groups):
        prev_mean = prev_one = None
        prev_n = 0
        for rate in sorted(groups[test], reverse=True):
            runs = groups[test][rate]
            vals = [runs[s] / 1e6 for s in sorted(runs)]
            mean = statistics.mean(vals)
            std = statistics.stdev(vals) if len(vals) > 1 else float("nan")
            one = runs[1] / 1e6 if 1 in runs else None
            dm = f"{100 * (mean / prev_mean - 1):+.1f} %" if prev_mean and len(vals) > 1 and prev_n > 1 else ""
            d1 = f"{100 * (one / prev_one - 1):+.1f} %" if one and prev_one else ""
            steps = statistics.mean(steps_of[test][rate].values())
            lines.append(
                f"| {test} | 1/{source_rate / rate:.0f} | {len(vals)} | {mean:.2f} | {'' if std != std else f'{std:.2f}'} | {dm} | "
                f"{'' if one is None else f'{one:.2f}'} | {d1} | {steps:.0f} |"
            )
            prev_mean, prev_one, prev_n = mean, one, len(vals)
    return "\n".join(lines) + "\n"


def write_summary(folder):
    """FOLDER/summary.md: the summary table of the runs below folder (sorted by test and OUT); returns the table."""
    runs = [d for d in load_runs(folder) if "test" in d]
    table = summary_table(sorted(runs, key=lambda d: (d["test"], str(d["params"]["OUT"]))))
    with open(os.path.join(folder, "summary.md"), "w") as f:
        f.write(table)
    return table


def write_rate_table(folder, key=None, more=()):
    """FOLDER/rates.md: the rate-convergence table of the runs below folder and the folders `more`; returns it."""
    table = rate_table([d for f in (folder, *more) for d in load_runs(f)], key)
    with open(os.path.join(folder, "rates.md"), "w") as f:
        f.write(table)
    return table
