# SPDX-License-Identifier: GPL-2.0-or-later
"""The rate-convergence table of a finished batch (docs/studies/quasi-static.md; vgcm.studies.tables).

    yade -n -x scripts/rate_table.py runs/quasistatic-seeds [more folders] [key=KEY]   -> prints it, writes FOLDER/rates.md
(more folders: their runs join the first folder's, e.g. the default-rate runs of another campaign; KEY: the JSON key of the strength; default per test, vgcm.studies.tables.STRENGTH_KEY.
Standard library only: python3 scripts/rate_table.py ... works too)"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "py"))
from vgcm.studies import tables  # noqa: E402

folders = [a for a in sys.argv[1:] if not a.startswith("key=")] or ["runs/quasistatic-seeds"]
key = next((a.split("=", 1)[1] for a in sys.argv[1:] if a.startswith("key=")), None)
print(tables.write_rate_table(folders[0], key, folders[1:]))
