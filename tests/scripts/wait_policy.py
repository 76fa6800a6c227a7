# SPDX-License-Identifier: GPL-2.0-or-later
"""Run by tests/test_threads.py as `yade -j N -n -x` this script: prints the OpenMP
wait policy the process started with, whether vgcm.build warned about it, and a
digest of a small flexible specimen's nodes, forces and energy sums after 300
cracking steps under a random velocity field (the same numbers for any policy and
process: each cell is computed by one thread, whichever it is, and the sums over
contacts do not depend on which thread computed which contact)."""

import hashlib
import os
import warnings

import numpy as np
from yade.wrapper import Omega

import vgcm

O = Omega()
asm = vgcm.generate(width=0.02, height=0.03, seed=7)
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always")
    scene = vgcm.build(asm, vgcm.material(**vgcm.TABLE1["flexible-bilinear"]), model="flexible", threads=O.numThreads)
warned = any("OMP_WAIT_POLICY" in str(w.message) for w in caught)
rng = np.random.default_rng(4)
for b in O.bodies:
    b.shape.nodeVel = [tuple(2e-6 * rng.standard_normal(2))] * len(b.shape.nodes)
O.run(300, True)
x = np.concatenate([np.array(b.shape.nodes).ravel() for b in O.bodies])
f = np.concatenate([np.r_[i.phys.fn, i.phys.fs] for i in O.interactions])
# the sums over contacts too: the unbalanced force ratio (a servo reads it), the dissipated energies
sums = [
    scene.integrator.unbalanced,
    scene.law.dissipatedDamage,
    scene.law.dissipatedFriction,
    scene.integrator.dampingWork,
]
assert sums[1] > 0 and sums[2] > 0, sums
digest = hashlib.sha1(np.r_[x, f, sums].tobytes()).hexdigest()[:16]
print(
    f"RESULT threads={O.numThreads} policy={os.environ.get('OMP_WAIT_POLICY', '(unset)')} warned={warned} "
    f"digest={digest} fmax={np.abs(f).max():.6g}"
)
