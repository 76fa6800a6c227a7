# SPDX-License-Identifier: GPL-2.0-or-later
"""The shape of a strength envelope from folders of biaxial runs (studies.envelope_study): peaks, strains,
cracks and circle contacts at the peak, the cracking onset, the slopes between confinements.

    yade -n -x studies/scripts/envelope_study.py runs/envelope-convexity [more folders]   -> prints, writes FOLDER/envelope.md
(numpy, no YADE: /usr/bin/python3 studies/scripts/envelope_study.py ... works too)"""

import os
import sys

# the repository root (yade -x runs this file as __main__ with __file__ = the yade launcher's): the studies package
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, ROOT)
try:  # under yade: the installed vgcm
    import vgcm  # noqa: F401
except ImportError:  # under python3: the source tree's
    sys.path.insert(0, os.path.join(ROOT, "py"))
from studies import envelope_study  # noqa: E402

for folder in sys.argv[1:] or ["runs/envelope-convexity"]:
    print(envelope_study.write_table(folder))
