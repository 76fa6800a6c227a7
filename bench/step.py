# SPDX-License-Identifier: GPL-2.0-or-later
"""Benchmark: cost of one step on the default 1630-cell specimen, per model.

    build/bin/yade -j 1 -n -x bench/step.py [steps=1000] [models=rigid,flexible,pcm-rigid,pcm-flexible]
    build/bin/yade -j 2 -n -x bench/step.py

The specimen is generated once and cached in out/bench_specimen.npz.  Each
model is built, loaded by a small random velocity field (so that contacts
carry forces), warmed up for 100 steps, then timed; the table gives ms per
step (wall clock inside the process) and the per-engine split from O.timingEnabled."""
import os
import sys
import time

import numpy as np
import vgcm
from yade.wrapper import Omega

args = dict(a.split("=") for a in sys.argv[1:])
steps = int(args.get("steps", 1000))
models = args.get("models", "rigid,flexible,pcm-rigid,pcm-flexible").split(",")
cache = "out/bench_specimen.npz"
if os.path.exists(cache):
    asm = vgcm.Assembly.load(cache)
else:
    os.makedirs("out", exist_ok=True)
    asm = vgcm.generate()
    asm.save(cache)
O = Omega()
print(f"{len(asm.cells)} cells, {len(asm.edges)} contacts, {O.numThreads} thread(s)")
for model in models:
    flexible = model.endswith("flexible")
    mat = vgcm.material(**vgcm.TABLE1["flexible-brittle" if flexible else "rigid-brittle"])
    vgcm.build(asm, mat, model=model, threads=O.numThreads)
    rng = np.random.default_rng(0)
    for b in O.bodies:
        v = 1e-8 * rng.standard_normal(2)
        if flexible:
            b.shape.nodeVel = [tuple(v)] * len(b.shape.nodes)
        else:
            b.state.vel = (v[0], v[1], 0)
    O.run(100, True)
    O.timingEnabled = True
    for e in O.engines:
        e.execTime = 0
    t0 = time.perf_counter()
    O.run(steps, True)
    dt = (time.perf_counter() - t0) / steps
    split = ", ".join(f"{type(e).__name__} {e.execTime / steps / 1e6:.3f}" for e in O.engines)
    O.timingEnabled = False
    print(f"{model:13s} {1e3 * dt:7.3f} ms/step   ({split} ms)")
