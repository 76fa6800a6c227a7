# SPDX-License-Identifier: GPL-2.0-or-later
"""Run by tests/test_threads.py as `yade -j N -n -x` this script: a flexible
specimen under a random velocity field, saved at step 50 and continued; the
reloaded run is continued too.  Prints the two states' largest differences."""

import tempfile

import numpy as np
from yade.wrapper import Omega

import vgcm

O = Omega()
asm = vgcm.generate(width=0.02, height=0.03, seed=7)
vgcm.build(asm, vgcm.material(**vgcm.TABLE1["flexible-bilinear"]), model="flexible", threads=O.numThreads)
rng = np.random.default_rng(4)
for b in O.bodies:
    b.shape.nodeVel = [tuple(2e-7 * rng.standard_normal(2))] * len(b.shape.nodes)
O.run(50, True)
path = tempfile.mktemp(suffix=".yade.gz")
O.save(path)
O.run(200, True)


def state():
    x = np.concatenate([np.array(b.shape.nodes).ravel() for b in O.bodies])
    f = np.concatenate([np.r_[i.phys.fn, i.phys.fs] for i in O.interactions])
    return x, f


x1, f1 = state()
O.load(path)
O.run(200, True)
x2, f2 = state()
dx = np.abs(x2 - x1).max() / np.abs(x1).max()
df = np.abs(f2 - f1).max() / np.abs(f1).max()
print(f"RESULT threads={O.numThreads} dx={dx:.3e} df={df:.3e} fmax={np.abs(f1).max():.3e}")
