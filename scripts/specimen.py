# SPDX-License-Identifier: GPL-2.0-or-later
"""Generate a specimen and write its picture, VTK and data file.

    yade -n -x scripts/specimen.py [shape=rectangle] [seed=1] [out=out/specimen] ...

Any `key=value` argument overrides a `vgcm.generate` parameter (numbers are
parsed); from a yade-batch table the same names are read from the table."""
import sys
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


params = dict(shape="rectangle", out="out/specimen")
params.update(parse(sys.argv[1:]))
out = params.pop("out")

import os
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
