# SPDX-License-Identifier: GPL-2.0-or-later
"""docs/validation.md: the model's results at the Table-1 parameters against the source's findings, from the
campaigns scripts/tables/damage-readings.txt and scripts/tables/validation-envelopes.txt (vgcm.studies.validation).

    build/bin/yade -n -x scripts/validation.py [runs=runs] [out=docs/validation.md]
(numpy and scipy, no YADE: PYTHONPATH=py /usr/bin/python3 scripts/validation.py ... works too; from the
repository root)"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "py"))
from vgcm.studies import validation  # noqa: E402

args = validation.parse_args(sys.argv[1:])
dest, text = validation.write_page(args["runs"], args["out"])
print(text)
print(f"wrote {dest}")
