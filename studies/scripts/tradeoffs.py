# SPDX-License-Identifier: GPL-2.0-or-later
"""The speed/accuracy trade-offs (studies.tradeoffs): the yade-batch tables, and the page of a finished batch.

    python3 studies/scripts/tradeoffs.py --tables      # rewrite scripts/tables/tradeoffs.txt and tradeoffs-reduced.txt
    build/bin/yade -n -x studies/scripts/tradeoffs.py runs/tradeoffs-reduced docs/studies/tradeoffs-reduced.md --table scripts/tables/tradeoffs-reduced.txt
    build/bin/yade -n -x studies/scripts/tradeoffs.py runs/tradeoffs docs/studies/tradeoffs-full.md --table scripts/tables/tradeoffs.txt

--tables under a plain python3 (standard library only); the page under YADE (it quotes the Table-1 K_n, which is
the plugin's).  From the repository root."""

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
from studies import tradeoffs, tradeoffs_page  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("folder", nargs="?", help="a finished batch: OUT folders with uniaxial.json and brazilian.json")
ap.add_argument("page", nargs="?", help="the page to write (default FOLDER/tradeoffs.md)")
ap.add_argument("--table", help="the batch's yade-batch table: the page lists its lines that have not finished")
ap.add_argument("--tables", action="store_true", help="rewrite the yade-batch tables of both sizes")
args = ap.parse_args()
if args.tables:
    for path, n in tradeoffs.write_tables():
        print(f"wrote {path} ({n} lines)")
elif args.folder:
    dest, text = tradeoffs_page.write_page(args.folder, args.page, args.table)
    print(text)
    print(f"wrote {dest}")
else:
    ap.error("give FOLDER [PAGE] or --tables")
