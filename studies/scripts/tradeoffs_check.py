# SPDX-License-Identifier: GPL-2.0-or-later
"""The trade-off pages' recommended settings run as combined settings, at both sizes (studies.tradeoffs_check).

    python3 studies/scripts/tradeoffs_check.py --table [SOURCE]        # writes scripts/tables/tradeoffs-check.txt
    build/bin/yade-batch -j 2 scripts/tables/tradeoffs-check.txt
    python3 studies/scripts/tradeoffs_check.py runs/tradeoffs-check docs/studies/tradeoffs-check.md [SOURCE]

SOURCE: the one-knob batch whose recommendations are checked (default runs/tradeoffs, the full-size batch).
Plain python3 (standard library only, no YADE), from the repository root."""

import argparse
import os
import sys

# the repository root (yade -x runs this file as __main__ with __file__ = the yade launcher's): the studies package
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, ROOT)
try:  # under yade: the installed vgcm
    import vgcm  # noqa: F401
except ImportError:  # under python3: the source tree's
    sys.path.insert(0, os.path.join(ROOT, "py"))
from studies import tradeoffs_check as check  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--table", nargs="?", const=check.SOURCE, metavar="SOURCE", help=f"write {check.TABLE} from SOURCE")
ap.add_argument("folders", nargs="*", metavar="CHECK PAGE [SOURCE]", help="the check batch, the page to write")
args = ap.parse_args()
if args.table:
    settings = check.write_table(args.table)
    print(f"wrote {check.TABLE}: " + "; ".join(f"{', '.join(n)}: {check.describe(s)}" for n, s, _ in settings))
elif len(args.folders) in (2, 3):
    print(check.write_page(*args.folders))
else:
    ap.error("give CHECK PAGE [SOURCE] or --table [SOURCE]")
