# SPDX-License-Identifier: GPL-2.0-or-later
"""Plots of a finished sweep batch (scripts/tables/sweeps.txt; vgcm.studies.sweeps): macroscopic E and nu against
K_n and eta (rigid and flexible) and against nu_fe (flexible), as Figures 6-7 of the source.

    yade -n -x scripts/sweep_plots.py runs/sweeps   -> runs/sweeps/sweep_kn.png, sweep_eta.png, sweep_nufe.png, sweeps.md"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "py"))
from vgcm.studies import sweeps  # noqa: E402

pngs, table = sweeps.write(sys.argv[1] if len(sys.argv) > 1 else "runs/sweeps")
for path in pngs:
    print("wrote", path)
print(table)
