# SPDX-License-Identifier: GPL-2.0-or-later
"""Finished lab runs read back from their folders, and the summary table of a batch.

    load_runs(folder)       the result dicts of every OUT/<test>.json below a folder
    read_curves(path)       a run's CSV curves (OUT/<test>.csv) as lists of floats
    STRENGTH_KEY            the JSON key of each lab test's strength
    summary_table(jsons)    a markdown table of finished runs, one row each (SUMMARY_COLUMNS)
    write_summary(folder)   FOLDER/summary.md (scripts/summarize.py)

Standard library only, so that scripts/summarize.py runs under a plain python3: write_summary writes its one
Markdown file itself (vgcm.outputs needs numpy)."""

import csv
import glob
import json
import os

#: (JSON key, column head, scale: the value shown is value / scale; None: as it is)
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

#: the JSON key of each lab test's strength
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


def write_summary(folder):
    """FOLDER/summary.md: the summary table of the runs below folder (sorted by test and OUT); returns the table."""
    runs = [d for d in load_runs(folder) if "test" in d]
    table = summary_table(sorted(runs, key=lambda d: (d["test"], str(d["params"]["OUT"]))))
    with open(os.path.join(folder, "summary.md"), "w") as f:
        f.write(table)
    return table
