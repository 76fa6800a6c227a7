# SPDX-License-Identifier: GPL-2.0-or-later
"""The rate-convergence table of a finished batch (docs/protocols.md, "Quasi-static check").

    yade -n -x scripts/rate_table.py runs/quasistatic-seeds [key=KEY]   -> prints it, writes FOLDER/rates.md
(KEY: the JSON key of the strength; default per test, vgcm.report.STRENGTH_KEY)"""
import glob
import json
import os
import sys

from vgcm import report

folder = sys.argv[1] if len(sys.argv) > 1 else "runs/quasistatic-seeds"
key = next((a.split("=", 1)[1] for a in sys.argv[2:] if a.startswith("key=")), None)
runs = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(folder, "**", "*.json"), recursive=True))]
table = report.rate_table([d for d in runs if "params" in d], key)
with open(os.path.join(folder, "rates.md"), "w") as f:
    f.write(table)
print(table)
