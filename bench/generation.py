# SPDX-License-Identifier: GPL-2.0-or-later
"""Benchmark: generation of the default 1630-cell specimen.

    build/bin/yade -n -x bench/generation.py [repeats=3]

Prints, per repeat, the packing + relaxation time and the tessellation +
meshing time (wall clock inside the process), then their medians.
Targets: tessellation < 0.5 s, whole generation < 30 s."""

import statistics
import sys
import time

import vgcm

repeats = int(dict(a.split("=") for a in sys.argv[1:]).get("repeats", 3))
pack, tess, total = [], [], []
for k in range(repeats):
    t0 = time.perf_counter()
    a = vgcm.generate(seed=1)
    total.append(time.perf_counter() - t0)
    pack.append(a.info["time_packing"])
    tess.append(a.info["time_tessellation"])
    mesh = a.info["time_mesh"]
    print(
        f"run {k}: {len(a.cells)} cells, packing+relaxation {pack[-1]:.2f} s "
        f"({a.info['relax_steps']} steps), tessellation {tess[-1]:.3f} s, meshes+contacts {mesh:.3f} s, total {total[-1]:.2f} s"
    )
print(
    f"median: packing+relaxation {statistics.median(pack):.2f} s, "
    f"tessellation {statistics.median(tess):.3f} s, total {statistics.median(total):.2f} s"
)
