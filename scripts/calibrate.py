# SPDX-License-Identifier: GPL-2.0-or-later
"""Calibrate micro-parameters to lab targets (docs/calibration.md).

    yade -n -x scripts/calibrate.py SPEC [key=value ...]
    yade -n -x scripts/calibrate.py augig-granite budget=48 executor=local workers=2

SPEC: a JSON file of vgcm.calibrate's settings, or the name of one in vgcm.calibrate.SPECS.
key=value: any setting over the spec's (budget, batch, seed, final_seeds, backend, work,
timeout, executor, workers, slurm=FILE, cores, memory, walltime, queue, account, jobs), and
fixed.KEY=VALUE for a fixed script parameter (fixed.width=0.04).  Writes work/journal.jsonl
(a rerun resumes from it), calibration.json, calibration.md, convergence.png, scatter.png."""

import os
import sys

from vgcm import calibrate

sys.exit(calibrate.main(sys.argv[1:], os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0])))))
