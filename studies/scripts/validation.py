# SPDX-License-Identifier: GPL-2.0-or-later
"""docs/validation.md: the model's results at the Table-1 parameters against the source's findings, from the
campaigns scripts/tables/damage-readings.txt and scripts/tables/validation-envelopes.txt (studies.validation).

    build/bin/yade -n -x studies/scripts/validation.py [runs=runs] [out=docs/validation.md]
(numpy and scipy, no YADE: /usr/bin/python3 studies/scripts/validation.py ... works too; from the repository root)"""

import os
import sys

# the repository root (yade -x runs this file as __main__ with __file__ = the yade launcher's): the studies package
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, ROOT)
try:  # under yade: the installed vgcm
    import vgcm  # noqa: F401
except ImportError:  # under python3: the source tree's
    sys.path.insert(0, os.path.join(ROOT, "py"))
from studies import validation  # noqa: E402

args = validation.parse_args(sys.argv[1:])
dest, text = validation.write_page(args["runs"], args["out"])
print(text)
print(f"wrote {dest}")
