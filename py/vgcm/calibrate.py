# SPDX-License-Identifier: GPL-2.0-or-later
"""Calibration of micro-parameters to lab targets (docs/calibration.md): the public entry.

    spec = dict(targets={"E": 25.8e9, "sigma_c": {"value": 122.1e6, "weight": 2, "scatter": 6e6}},
                free={"sigma_t": {"bounds": [5e6, 20e6]}, "gfn": {"bounds": [10, 1000], "scale": "log"}},
                fixed={"model": "flexible", "law": "bilinear", "width": 0.04, "height": 0.08},
                budget=64, batch=8, executor="local", workers=2, work="runs/calibration/x")
    result = calibrate(spec, root)             # or: yade -n -x scripts/calibrate.py spec.json [key=value ...]

The parts, one module each:

    calibration_spec     the spec and its checks: TARGETS, UNITS, SPEC_KEYS, BACKENDS, ENERGIES, Problem (the
                         unit cube's transform, the jobs of a point, the misfit), the named SPECS
    calibration_search   the back ends (BACKENDS): 'gp' (default: a scikit-learn Gaussian process per target,
                         batch Thompson sampling) and 'grainlearning' (GrainLearning's iterative Bayesian filter)
    calibration_run      calibrate(): the loop of batches, the best set re-run over `final_seeds`
    calibration_report   the result dict, reproduce(), calibration.md; the files through vgcm.outputs, vgcm.plots
    calibration_cli      main(): scripts/calibrate.py SPEC [key=value ...]

Work folder: journal.jsonl (every job; a rerun resumes from it), calibration.json, calibration.md,
convergence.png, scatter.png."""

from .calibration_cli import main
from .calibration_report import reproduce
from .calibration_run import calibrate
from .calibration_search import GaussianProcess, GrainLearning
from .calibration_spec import BACKENDS, ENERGIES, ENVELOPE_KEYS, SPEC_KEYS, SPECS, TARGETS, UNITS, Problem

__all__ = [
    "BACKENDS",
    "ENERGIES",
    "ENVELOPE_KEYS",
    "GaussianProcess",
    "GrainLearning",
    "Problem",
    "SPECS",
    "SPEC_KEYS",
    "TARGETS",
    "UNITS",
    "calibrate",
    "main",
    "reproduce",
]
