# SPDX-License-Identifier: GPL-2.0-or-later
"""Hold tests of the uniaxial compression (docs/protocols.md, "Quasi-static check"): load at the
test's rate to each strain of `levels`, stop the top face for `hold` steps, record whether the
specimen stays (stable) or fails while held; the quasi-static strength lies between the highest
stable and the lowest failed level.  Every uniaxial parameter applies (vgcm.cli).

    yade -n -x scripts/holds.py levels=5.3e-3,5.4e-3 [hold=20000] [model=flexible] [OUT=out] [key=value ...]

Writes OUT/holds.json (the holds and every input)."""
import os

from vgcm import cli, protocols, report

p = cli.parameters("holds")
cli.check(p)
levels = protocols.check_holds(p["levels"] if isinstance(p["levels"], (tuple, list)) else (p["levels"],), p["hold"])
mat, matkw = cli.make_material(p)
asm = cli.specimen(p)
h = cli.scene(asm, mat, p)
rows = protocols.hold_tests(asm, h, mat, levels, p["hold"], cli.loading(p))
os.makedirs(p["OUT"], exist_ok=True)
report.write_json(os.path.join(p["OUT"], "holds.json"), {"test": "holds", "holds": rows, "cells": len(asm.cells),
                                                          "material": matkw, "params": p})
for r in rows:
    print(f"holds: strain {r['strain']:.4e}: {r['before'] / 1e6:.3f} -> {r['after'] / 1e6:.3f} MPa after {p['hold']} "
          f"steps, cracks {r['cracks_before']} -> {r['cracks_after']}: {'stable' if r['stable'] else 'FAILED'}")
