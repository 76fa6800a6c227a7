# SPDX-License-Identifier: GPL-2.0-or-later
"""docs/studies/fracture-energy.md, its figure docs/img/fracture-energy.png and its summary file
docs/studies/fracture-energy.json: the bilinear sets' strengths with G_f,n and G_f,s scaled, from the campaign
scripts/tables/fracture-energy.txt (studies.fracture_energy).

    python3 studies/scripts/fracture_energy.py runs=RUNS out=docs/studies/fracture-energy.md code=CODE physics=ID [png=PNG]
(the standard library and matplotlib, no YADE: build/bin/yade -n -x studies/scripts/fracture_energy.py ... works too;
from the repository root)

    runs=RUNS     the runs' root (default runs): RUNS/fracture-energy/<variant>/<model>/<test>/<test>.json
    out=PAGE      the page (default docs/studies/fracture-energy.md); the summary file is PAGE with .json for .md
    code=CODE     the code the runs came from (git describe; tools/freeze.sh writes it to VERSION)
    physics=ID    its physics id (tools/physics-id.sh, 12 hex digits; tools/freeze.sh: PHYSICS)
    png=PNG       the figure (default: img/<page>.png beside the page's folder, docs/img/fracture-energy.png)

The page's first line after its question and answer is its stamp, `Runs: code <code>, physics <id>.`
(tools/stale-pages.sh).  Bad arguments are refused, by name, before anything is read or written."""

import os
import sys

# the repository root (yade -x runs this file as __main__ with __file__ = the yade launcher's): the studies package
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(sys.argv[0]))))
sys.path.insert(0, ROOT)
try:  # under yade: the installed vgcm
    import vgcm  # noqa: F401
except ImportError:  # under python3: the source tree's
    sys.path.insert(0, os.path.join(ROOT, "py"))
from studies import fracture_energy  # noqa: E402

args = fracture_energy.parse_args(sys.argv[1:])
out, png, text = fracture_energy.write_page(**args)
print(text)
print(f"wrote {out}, {fracture_energy.summary_path(out)} and {png}")
