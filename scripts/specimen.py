# SPDX-License-Identifier: GPL-2.0-or-later
"""Generate a specimen and write its picture, VTK and data file.

    yade -n -x scripts/specimen.py [shape=rectangle] [seed=1] [out=out/specimen] ...
    yade-batch table.txt scripts/specimen.py      # columns: any of the names below

Any `key=value` argument overrides a `vgcm.generate` parameter (numbers are
parsed); under yade-batch the same names come from the parameter table."""
import dataclasses
import os
import sys

from yade import utils
import vgcm


def parse(argv):
    kw = {}
    for arg in argv:
        key, _, value = arg.partition("=")
        for conv in (int, float):
            try:
                value = conv(value)
                break
            except ValueError:
                pass
        kw[key] = value
    return kw


defaults = {f.name: f.default for f in dataclasses.fields(vgcm.GenerationParams)}
defaults["out"] = "out/specimen"
utils.readParamsFromTable(noTableOk=True, **defaults)     # yade-batch table line, if any
from yade.params import table
params = {k: getattr(table, k) for k in defaults}
params.update(parse(sys.argv[1:]))
out = params.pop("out")
os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
asm = vgcm.generate(**params)
asm.plot(out + ".png")
asm.to_vtk(out + ".vtk")
asm.save(out + ".npz")
i = asm.info
print(f"{asm!r}")
print(f"hidden seeds: {len(i['hidden'])}, inner nodes moved to the centroid: {i['inner_moved']}, "
      f"relaxation: {i['relax_steps']} steps (unbalanced force {i['relax_unbalanced']:.2g})")
print(f"area {asm.area():.9g} m^2 (outline {asm.outline_area():.9g}), shortest contact edge {i['min_edge']:.3g} m")
print(f"time: packing {i['time_packing']:.2f} s, tessellation {i['time_tessellation']:.3f} s, "
      f"cell meshes and contacts {i['time_mesh']:.3f} s")
print(f"wrote {out}.png {out}.vtk {out}.npz")
