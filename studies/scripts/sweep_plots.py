# SPDX-License-Identifier: GPL-2.0-or-later
"""Plots of a finished sweep batch (scripts/tables/sweeps.txt; studies.sweeps): macroscopic E and nu against
K_n and eta (rigid and flexible) and against nu_fe (flexible), as Figures 6-7 of the source.

    yade -n -x studies/scripts/sweep_plots.py runs/sweeps   -> runs/sweeps/sweep_kn.png, sweep_eta.png, sweep_nufe.png, sweeps.md"""

import os
import sys

# the repository root (yade -x runs this file as __main__ with __file__ = the yade launcher's): the studies package
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, ROOT)
try:  # under yade: the installed vgcm
    import vgcm  # noqa: F401
except ImportError:  # under python3: the source tree's
    sys.path.insert(0, os.path.join(ROOT, "py"))
from studies import sweeps  # noqa: E402

pngs, table = sweeps.write(sys.argv[1] if len(sys.argv) > 1 else "runs/sweeps")
for path in pngs:
    print("wrote", path)
print(table)
