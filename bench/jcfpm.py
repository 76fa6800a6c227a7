# SPDX-License-Identifier: GPL-2.0-or-later
"""Peer benchmark: YADE's own JCFpm bonded-sphere model on a 2D specimen of the default size.

    build/bin/yade [-j T] -n -x bench/jcfpm.py [steps=300] [blocks=7] [out=PATH]

Packing: 1630 disks in an 80 mm x 160 mm rectangle, radii uniform in
[r0, 2 r0] (diameters 1.9-3.8 mm) with r0 chosen so that the disks cover 86 %
of the rectangle (a little above random jamming).  Centres are placed uniformly
at random (seed 0); the radii are then grown from 60 % to 100 % while overlaps
are relaxed by purely geometric push-apart sweeps (scipy cKDTree neighbour
pairs, disks clamped inside the rectangle).  Deterministic, ~3 s; residual
overlaps of a few % of the radii remain (harmless: JCFpm takes the initial gap
of each bond as its equilibrium gap).

Model: every disk is a YADE Sphere in the plane z = 0 with blockedDOFs 'zXY'
(only x, y translation and z rotation free), material JCFpmMat, engines
ForceResetter, InsertionSortCollider[Bo1_Sphere_Aabb], InteractionLoop
[Ig2_Sphere_Sphere_ScGeom, Ip2_JCFpmMat_JCFpmMat_JCFpmPhys,
Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM], NewtonIntegrator.
Bonds: at the first step the interaction range is enlarged (aabbEnlargeFactor =
interactionDetectionFactor = RANGE = 1.5) and every interaction found becomes a
cohesive JCFpm bond (cohesiveTresholdIteration = 1); the factors are then reset
to 1, as in YADE's JCFpm examples.  A random disk packing has only ~4 contacts
per disk; RANGE = 1.5 is what it takes to reach ~5000 bonds (~6 per disk);
1.1 gives ~3900, 1.3 ~4450.

Loading: uniaxial compression; the bottom row of disks (centres within one
maximal radius of y = 0) is fixed, the top row moves down at constant velocity
(all their DOFs blocked).  dt = 0.5 PWaveTimeStep().

Timing: after a warm-up of 200 steps, `blocks` blocks of `steps` steps are
timed with time.perf_counter(); the median, min and max ms per step are
reported (wall clock, O.numThreads threads).  The steps are run by a Python loop
of O.step() rather than O.run(steps, True): the latter waits for the background
run by polling every 40 ms, so its wall time is rounded up to a multiple of
40 ms (up to +0.13 ms/step on a 300-step block); the loop adds < 1 us/step."""

import json
import math
import statistics
import sys
import time

import numpy as np
from scipy.spatial import cKDTree
from yade import utils
from yade.wrapper import (
    Bo1_Sphere_Aabb,
    ForceResetter,
    Ig2_Sphere_Sphere_ScGeom,
    InsertionSortCollider,
    InteractionLoop,
    Ip2_JCFpmMat_JCFpmMat_JCFpmPhys,
    JCFpmMat,
    Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM,
    NewtonIntegrator,
    Omega,
)

W, H, N = 0.080, 0.160, 1630  # specimen width, height [m], number of particles
FILL = 0.86  # area fraction covered by the disks (slightly above random jamming)
ALPHA = 0.3  # relaxation under-step
RANGE = 1.5  # interactionDetectionFactor for the bonding step
VEL = 0.01  # top-row velocity [m/s]
WARMUP = 200


def relax(x, r, sweeps):
    """Jacobi push-apart sweeps: each overlapping pair moves apart by 2*ALPHA of its overlap."""
    lo, hi = r[:, None], np.array([W, H]) - r[:, None]
    for _ in range(sweeps):
        pairs = cKDTree(x).query_pairs(2 * r.max(), output_type="ndarray")
        i, j = pairs[:, 0], pairs[:, 1]
        d = x[j] - x[i]
        dist = np.linalg.norm(d, axis=1)
        ov = r[i] + r[j] - dist
        k = ov > 0
        if not k.any():
            break
        push = (ALPHA * ov[k] / np.maximum(dist[k], 1e-12))[:, None] * d[k]
        dx = np.zeros_like(x)
        np.add.at(dx, i[k], -push)
        np.add.at(dx, j[k], push)
        x = np.clip(x + dx, lo, hi)
    return x


def packing(seed=0):
    """Deterministic dense 2D packing: returns (xy [N,2], radii [N]) in metres."""
    rng = np.random.default_rng(seed)
    u = rng.uniform(1.0, 2.0, N)
    r = u * math.sqrt(FILL * W * H / (math.pi * np.sum(u * u)))
    x = rng.uniform((0, 0), (W, H), (N, 2))
    for s in np.linspace(0.6, 1.0, 30):  # grow the radii from 60 % while relaxing
        x = relax(x, s * r, 15)
    return relax(x, r, 1000), r


def build(x, r):
    """Set up the JCFpm scene; returns the number of bonds after the bonding step."""
    O = Omega()
    O.reset()
    mat = O.materials.append(
        JCFpmMat(
            young=10e9,
            poisson=0.25,
            density=2600,
            frictionAngle=math.radians(30),
            tensileStrength=5e6,
            cohesion=20e6,
            label="rock",
        )
    )
    rmax = r.max()
    bodies = []
    for (px, py), ri in zip(x, r):
        b = utils.sphere((px, py, 0), ri, material=mat)
        b.state.blockedDOFs = "zXY"
        if py < rmax:
            b.state.blockedDOFs = "xyzXYZ"
        elif py > H - rmax:
            b.state.blockedDOFs = "xyzXYZ"
            b.state.vel = (0, -VEL, 0)
        bodies.append(b)
    O.bodies.append(bodies)
    bo1 = Bo1_Sphere_Aabb(aabbEnlargeFactor=RANGE)
    ig2 = Ig2_Sphere_Sphere_ScGeom(interactionDetectionFactor=RANGE)
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([bo1]),
        InteractionLoop(
            [ig2],
            [Ip2_JCFpmMat_JCFpmMat_JCFpmPhys(cohesiveTresholdIteration=1)],
            [Law2_ScGeom_JCFpmPhys_JointedCohesiveFrictionalPM()],
        ),
        NewtonIntegrator(damping=0.2, gravity=(0, 0, 0)),
    ]
    O.dt = 0.5 * utils.PWaveTimeStep()
    O.step()
    bo1.aabbEnlargeFactor = ig2.interactionDetectionFactor = 1.0
    return count_bonds()


def count_bonds():
    return sum(1 for i in Omega().interactions if i.isReal and i.phys.isCohesive)


def main():
    args = dict(a.split("=", 1) for a in sys.argv[1:])
    steps = int(args.get("steps", 300))
    blocks = int(args.get("blocks", 7))
    out = args.get("out", "")
    t0 = time.perf_counter()
    x, r = packing()
    t_pack = time.perf_counter() - t0
    bonds = build(x, r)
    O = Omega()
    print(f"packing {t_pack:.2f} s, diameters {2e3 * r.min():.2f}-{2e3 * r.max():.2f} mm, dt {O.dt:.3e} s")
    O.run(WARMUP, True)
    times = []
    for _ in range(blocks):
        t0 = time.perf_counter()
        for _ in range(steps):
            O.step()
        times.append(1e3 * (time.perf_counter() - t0) / steps)
    med, lo, hi = statistics.median(times), min(times), max(times)
    threads, particles = O.numThreads, len(O.bodies)
    print(f"(bonds intact after timing: {count_bonds()}, top-row displacement {1e6 * VEL * O.time:.1f} um)")
    print(
        f"jcfpm: threads {threads} particles {particles} bonds {bonds}  median {med:.3f} ms/step ({lo:.3f} .. {hi:.3f})"
    )
    if out:
        res = dict(
            model="jcfpm",
            threads=threads,
            particles=particles,
            bonds=bonds,
            ms_per_step_median=med,
            ms_per_step_min=lo,
            ms_per_step_max=hi,
            ns_per_particle_step=1e6 * med / particles,
            blocks=blocks,
            steps_per_block=steps,
        )
        with open(out, "w") as f:
            json.dump(res, f, indent=1)


if __name__ == "__main__":
    main()
