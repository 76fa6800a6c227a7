# SPDX-License-Identifier: GPL-2.0-or-later
"""The command line of a calibration: scripts/calibrate.py SPEC [key=value ...] (vgcm.calibrate.main)."""

import json

from . import calibration_report as report
from . import jobs as _jobs
from .calibration_run import calibrate
from .calibration_spec import SPEC_KEYS, SPECS


def main(argv, root):
    """scripts/calibrate.py SPEC [key=value ...]: SPEC a JSON file or a name of SPECS; settings over the
    spec's (budget, batch, work, executor, ...; fixed.KEY=VALUE for a fixed script parameter)."""
    if not argv or "=" in argv[0]:
        raise ValueError(
            f"usage: calibrate.py SPEC.json|{'|'.join(SPECS)} [budget=N] [batch=N] [executor=local|slurm|batch] "
            f"[work=DIR] [fixed.KEY=VALUE] ..."
        )
    if argv[0] in SPECS:
        spec = json.loads(json.dumps(SPECS[argv[0]]))
    else:
        with open(argv[0]) as f:
            spec = json.load(f)
    fixed = [a for a in argv[1:] if a.startswith("fixed.")]
    spec["fixed"] = dict(spec.get("fixed") or {}, **_jobs.settings_from([a[6:] for a in fixed], None))
    spec.update(_jobs.settings_from([a for a in argv[1:] if a not in fixed], SPEC_KEYS))
    spec["command"] = "build/bin/yade -n -x scripts/calibrate.py " + " ".join(argv)
    res = calibrate(spec, root)
    for n, t in res["targets"].items():
        print(
            f"  {n}: target {report.fmt(n, t['target'])}, measured {report.fmt(n, t['mean'])} ± {report.fmt(n, t['std'])}"
            + ("" if t["error"] is None else f" ({100 * t['error']:+.1f} %)")
        )
    print("  best: " + ", ".join(f"{k}={v:.5g}" for k, v in res["best"].items()))
    return 0
