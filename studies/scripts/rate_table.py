# SPDX-License-Identifier: GPL-2.0-or-later
"""The rate-convergence table of a finished batch (studies.tables).

    yade -n -x studies/scripts/rate_table.py runs/BATCH [more folders] [key=KEY]   -> prints it, writes FOLDER/rates.md
(more folders: their runs join the first folder's, e.g. the default-rate runs of another campaign; KEY: the JSON key
of the strength; default per test, vgcm.results.STRENGTH_KEY.  Standard library only: python3
studies/scripts/rate_table.py ... works too)"""

import os
import sys

# the repository root (yade -x runs this file as __main__ with __file__ = the yade launcher's): the studies package
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, ROOT)
try:  # under yade: the installed vgcm
    import vgcm  # noqa: F401
except ImportError:  # under python3: the source tree's
    sys.path.insert(0, os.path.join(ROOT, "py"))
from studies import tables  # noqa: E402

folders = [a for a in sys.argv[1:] if not a.startswith("key=")]
if not folders:
    sys.exit("rate_table.py: give the batch folder (runs/BATCH)")
key = next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("key=")), None)
print(tables.write_rate_table(folders[0], key, folders[1:]))
