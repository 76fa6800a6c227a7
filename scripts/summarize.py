# SPDX-License-Identifier: GPL-2.0-or-later
"""Collect the JSON results under one or more folders into a markdown table (vgcm.results.write_summary).

    yade -n -x scripts/summarize.py runs/table1 [more folders]   -> prints it, writes FOLDER/summary.md
(standard library only: python3 scripts/summarize.py ... works too)"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "py"))
from vgcm import results  # noqa: E402

for folder in sys.argv[1:] or ["runs"]:
    print(results.write_summary(folder))
