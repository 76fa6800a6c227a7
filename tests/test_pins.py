# SPDX-License-Identifier: GPL-2.0-or-later
"""Pinned results: the main job (tools/run-main.sh) and one small run of each lab test, compared exactly
with tests/reference/<case>.json.

Results are the same to the last bit on any host and thread count, so any difference is a change of
behaviour: a commit that makes one comes with new pins (rewritten by
`VGCM_UPDATE_PINS=1 tools/run-tests.sh tests/test_pins.py`) and says why in CHANGELOG.md.

Pinned per case: the figures of its JSON (`FIGURES`, where present, and those of each of its `runs`,
compared with ==) and a digest of
each column of every CSV it writes (sha256 of the column's text as written, 12 hex digits; a column
added later is not compared until the pins are rewritten)."""

import csv
import hashlib
import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = Path(os.environ.get("VGCM_BUILD_DIR", ROOT / "build"))
REFERENCE = ROOT / "tests" / "reference"
UPDATE = os.environ.get("VGCM_UPDATE_PINS") == "1"

#: the figures compared, where a case's JSON has them
FIGURES = (
    "cells",
    "steps",
    "stop",
    "cracks",
    "cracks_at_peak",
    "E",
    "nu",
    "peak_stress",
    "peak_strain",
    "peak_deviator",
    "peak_load",
    "tensile_strength_direct",
    "tensile_strength_indirect",
    "iso_steps",
    "flexible_cells",
    "control",
    "sigma_c",
    "sigma1",
    "c",
    "phi_deg",
    "hb_m",
    "mc_anchored",
    "runs",
    "holds",
)
#: the small specimen of the lab scripts' tests (tests/test_lab_scripts.py: a quarter of the height, 4 x the rate)
SMALL = [
    "width=0.02",
    "height=0.04",
    "diameter=0.03",
    "progress=0",
    "vtk=False",
    "plots=False",
    "rate=3.90625e-8",
    "ramp_steps=200",
    "sample_every=5",
]

#: case -> (script, arguments, threads)
CASES = {
    "small-uniaxial": ("uniaxial", SMALL, 1),
    "small-uniaxial-rigid-bilinear": ("uniaxial", SMALL + ["model='rigid'", "law='bilinear'"], 1),
    "small-uniaxial-adaptive": ("uniaxial", SMALL + ["control='adaptive'"], 1),
    "small-uniaxial-constant": ("uniaxial", SMALL + ["control='constant'"], 1),
    "small-biaxial": ("biaxial", SMALL + ["confinement=5e6", "iso_steps=500"], 1),
    "small-tension": ("tension", SMALL, 1),
    "small-brazilian": ("brazilian", SMALL, 1),
    "small-brazilian-frictional": ("brazilian", SMALL + ["platen_law='frictional'"], 1),
    "small-envelope": ("envelope", SMALL + ["model='rigid'", "confinements=(0, 5e6)", "iso_steps=500"], 1),
    "small-holds": ("holds", SMALL + ["levels=(2.4e-3, 2.8e-3)", "hold=4000"], 1),
}


def _digest(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    cols = list(zip(*rows[1:])) if len(rows) > 1 else [()] * len(rows[0])
    return {
        "rows": len(rows) - 1,
        "columns": {k: hashlib.sha256("\n".join(c).encode()).hexdigest()[:12] for k, c in zip(rows[0], cols)},
    }


def pinned(out, test):
    """The pinned view of a finished run in `out`: FIGURES of OUT/<test>.json and the digests of its CSVs."""
    data = json.loads((out / f"{test}.json").read_text())
    return {"figures": _figures(data), "csv": {p.name: _digest(p) for p in sorted(out.glob("*.csv"))}}


def _figures(data):
    """FIGURES of a JSON dict, those of each of its `runs` (the envelope's) likewise."""
    out = {k: data[k] for k in FIGURES if k in data}
    if isinstance(out.get("runs"), list):
        out["runs"] = [_figures(r) for r in out["runs"]]
    return out


def check(case, got):
    path = REFERENCE / f"{case}.json"
    if UPDATE:
        REFERENCE.mkdir(exist_ok=True)
        path.write_text(json.dumps(got, indent=1, sort_keys=True) + "\n")
        return
    assert path.exists(), f"no pin {path}: VGCM_UPDATE_PINS=1 tools/run-tests.sh tests/test_pins.py"
    want = json.loads(path.read_text())
    for k, v in want["figures"].items():
        assert got["figures"].get(k) == v, f"{case}: {k} changed: {got['figures'].get(k)!r}, pinned {v!r}"
    for name, d in want["csv"].items():
        g = got["csv"].get(name)
        assert g is not None, f"{case}: {name} not written"
        assert g["rows"] == d["rows"], f"{case}: {name} has {g['rows']} rows, pinned {d['rows']}"
        changed = [k for k, h in d["columns"].items() if g["columns"].get(k) != h]
        assert not changed, f"{case}: columns {changed} of {name} changed"


def _run(cmd, cwd):
    r = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True, timeout=3600, stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    return r.stdout


@pytest.mark.parametrize("case", sorted(CASES))
def test_small_run_pinned(tmp_path, case):
    script, args, threads = CASES[case]
    _run(
        [str(BUILD / "bin" / "yade"), "-j", str(threads), "-n", "-x", str(ROOT / "scripts" / f"{script}.py")]
        + args
        + [f"OUT={tmp_path}/o"],
        tmp_path,
    )
    check(case, pinned(tmp_path / "o", script))


@pytest.mark.slow
def test_main_job_pinned(tmp_path):
    """tools/run-main.sh as the README gives it (2 threads where the machine has them), into a scratch folder."""
    out = _run([str(ROOT / "tools" / "run-main.sh"), f"OUT={tmp_path}/o", "vtk=False", "plots=False"], ROOT)
    assert "peak_stress = " in out
    check("main", pinned(tmp_path / "o", "uniaxial"))
