# SPDX-License-Identifier: GPL-2.0-or-later
"""The rate-convergence table of a batch run at several rates: per test and loading rate,
the strength over the seeds (the dicts of the runs' OUT/<test>.json).  Standard library only.

    python3 studies/scripts/rate_table.py runs/BATCH [key=KEY]   -> runs/BATCH/rates.md

The summary table of any batch is the library's (vgcm.results, scripts/summarize.py)."""

import os
import statistics

from vgcm.loading import SOURCE_RATE
from vgcm.parameters import default
from vgcm.results import STRENGTH_KEY, load_runs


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
        d["params"].get("model", default("model")),
        (d.get("material") or {}).get("law") or d["params"].get("law", default("law")),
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


def write_rate_table(folder, key=None, more=()):
    """FOLDER/rates.md: the rate-convergence table of the runs below folder and the folders `more`; returns it."""
    table = rate_table([d for f in (folder, *more) for d in load_runs(f)], key)
    with open(os.path.join(folder, "rates.md"), "w") as f:
        f.write(table)
    return table
