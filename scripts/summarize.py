# SPDX-License-Identifier: GPL-2.0-or-later
"""Collect the JSON results under one or more folders into a markdown table.

    yade -n -x scripts/summarize.py runs/table1 [more folders]   -> prints it, writes FOLDER/summary.md"""
import glob
import json
import os
import sys

from vgcm import report

folders = sys.argv[1:] or ["runs"]
for folder in folders:
    files = sorted(glob.glob(os.path.join(folder, "**", "*.json"), recursive=True))
    runs = [json.load(open(f)) for f in files]
    runs = [d for d in runs if "params" in d and "test" in d]
    table = report.summary_table(sorted(runs, key=lambda d: (d["test"], str(d["params"]["OUT"]))))
    with open(os.path.join(folder, "summary.md"), "w") as f:
        f.write(table)
    print(table)
