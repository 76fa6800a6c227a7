# SPDX-License-Identifier: GPL-2.0-or-later
"""The shape of a strength envelope from folders of biaxial runs (vgcm.studies.envelope_study): peaks, strains,
cracks and circle contacts at the peak, the cracking onset, the slopes between confinements.

    yade -n -x scripts/envelope_study.py runs/envelope-convexity [more folders]   -> prints, writes FOLDER/envelope.md
(numpy, no YADE: PYTHONPATH=py /usr/bin/python3 scripts/envelope_study.py ... works too)"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "py"))
from vgcm.studies import envelope_study  # noqa: E402

for folder in sys.argv[1:] or ["runs/envelope-convexity"]:
    print(envelope_study.write_table(folder))
