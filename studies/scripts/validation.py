# SPDX-License-Identifier: GPL-2.0-or-later
"""docs/validation.md and its summary file docs/validation.json: the model's results at the Table-1 parameters
against the source's findings, from the campaigns scripts/tables/damage-readings.txt and
scripts/tables/validation-envelopes.txt (studies.validation).

    build/bin/yade -n -x studies/scripts/validation.py runs=RUNS out=docs/validation.md code=CODE physics=ID
        [brazilian_runs=ROOT] [brazilian_code=CODE]
(numpy and scipy, no YADE: /usr/bin/python3 studies/scripts/validation.py ... works too; from the repository root)

    runs=RUNS            the campaigns' root (default runs): RUNS/damage-readings/..., RUNS/validation-envelopes/...
    out=PAGE             the page (default docs/validation.md); the summary file is PAGE with .json for .md
    code=CODE            the code the runs came from (git describe; tools/freeze.sh writes it to VERSION)
    physics=ID           its physics id (tools/physics-id.sh, 12 hex digits; tools/freeze.sh: PHYSICS)
    brazilian_runs=ROOT  the Brazilian runs' root, ROOT/damage-readings/<set>/s<seed>/brazilian/ (default RUNS)
    brazilian_code=CODE  the code of the Brazilian runs, when it is a later one than `code`

The page's first line after its title is its stamp, `Runs: code <code>, physics <id>.` (tools/stale-pages.sh).
With brazilian_code the stamp names that code (give physics=ID of it), and a sentence says that the uniaxial,
biaxial and direct-tension runs came from `code` and that the physics of those tests is the same in both: the
caller's statement, to be checked before (their pins in tests/reference/ unchanged between the two codes:
git diff <code> <brazilian_code> -- tests/reference)."""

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
dest, text = validation.write_page(**args)
print(text)
print(f"wrote {dest} and {validation.summary_path(dest)}")
