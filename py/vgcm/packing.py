# SPDX-License-Identifier: GPL-2.0-or-later
"""Packing of the generating circles (formulation §2, steps 1-3).

1. radii uniform on [dmin/2, dmax/2], count from area and porosity
   (`GenerationParams.particle_count`);
2. random sequential insertion at *half* radius, no overlap, inside the outline;
3. the radii are restored in stages and a cohesionless, frictionless DEM
   relaxation in YADE (spheres in the z = 0 plane, z and rotations blocked,
   fixed facets along the outline, local damping) runs until YADE's unbalanced
   force is below `GenerationParams.unbalanced`;
4. the circles are numbered along a Morton (Z-order) curve of their centres
   (`spatial_order`), so that neighbouring cells get nearby body ids: their
   data then lie close together in memory (docs/studies/performance.md).
"""

import functools
import math
from dataclasses import dataclass

import numpy as np

from .generation import outline

#: the damping of the cohesionless relaxation of the sphere packing (YADE's NewtonIntegrator), not the loading's
RELAXATION_DAMPING = 0.7


@dataclass
class Packing:
    """Circles after relaxation: centres (N, 2), radii (N,), and how it went."""

    centers: np.ndarray
    radii: np.ndarray
    steps: int
    unbalanced: float


def sample_radii(gp, rng):
    """(1) N radii, uniform on [dmin/2, dmax/2]."""
    return rng.uniform(0.5 * gp.dmin, 0.5 * gp.dmax, gp.particle_count())


def _inside(gp, x, y, r):
    """Circle (x, y, r) inside the outline polygon (inscribed for the disc)."""
    if gp.shape == "rectangle":
        return r <= x <= gp.width - r and r <= y <= gp.height - r
    apothem = 0.5 * gp.diameter * math.cos(math.pi / gp.disc_segments())
    return math.hypot(x, y) <= apothem - r


def insert_half_radius(gp, radii, rng, attempts=20000):
    """(2) random non-overlapping positions for circles of radius radii/2."""
    half = 0.5 * radii
    cell = 2 * half.max()
    if gp.shape == "rectangle":
        lo, hi = np.array([0.0, 0.0]), np.array([gp.width, gp.height])
    else:
        lo, hi = np.full(2, -0.5 * gp.diameter), np.full(2, 0.5 * gp.diameter)
    grid = {}
    centers = np.empty((len(radii), 2))
    for i, r in enumerate(half):
        for _ in range(attempts):
            x, y = rng.uniform(lo + r, hi - r)
            if not _inside(gp, x, y, r):
                continue
            gx, gy = int((x - lo[0]) // cell), int((y - lo[1]) // cell)
            ok = True
            for ix in (gx - 1, gx, gx + 1):
                for iy in (gy - 1, gy, gy + 1):
                    for j in grid.get((ix, iy), ()):
                        if (centers[j, 0] - x) ** 2 + (centers[j, 1] - y) ** 2 < (half[j] + r) ** 2:
                            ok = False
                            break
                    if not ok:
                        break
                if not ok:
                    break
            if ok:
                centers[i] = x, y
                grid.setdefault((gx, gy), []).append(i)
                break
        else:
            raise RuntimeError(
                f"vgcm: could not place circle {i} of {len(radii)} at half radius "
                f"after {attempts} attempts; lower 1 - porosity or widen the specimen"
            )
    return centers


def _boundary_facets(gp, material):
    """Fixed facets along the outline sides: vertical triangles whose z = 0
    section covers the side (with a quarter-side overhang at each end)."""
    from yade import utils

    pts = outline(gp)
    half_height = 2 * gp.dmax  # the facets reach from z = -half_height to +half_height
    facets = []
    for k, a in enumerate(pts):
        b = pts[(k + 1) % len(pts)]
        a, b = np.array(a), np.array(b)
        v1, v2, v3 = 2 * a - b, 2 * b - a, 0.5 * (a + b)
        facets.append(
            utils.facet(
                [(v1[0], v1[1], -half_height), (v2[0], v2[1], -half_height), (v3[0], v3[1], half_height)],
                fixed=True,
                material=material,
            )
        )
    return facets


_SCENE = None  # the scene the relaxations run in, created once per process


def _steps(O, n):
    """n steps of the current scene on one OpenMP thread, whatever yade -j says, so that the packing of a seed
    is the same for any thread count.  With more threads YADE adds each contact force to the buffer of the
    thread that computed it (the InteractionLoop hands the contacts out at random, guided schedule) and erases
    the collider's stale candidates in another order (InteractionContainer::conditionalyEraseNonReal): the
    per-body sums round differently, and the same seed gave another specimen in each 2-thread process, and
    another at 1 and 2 threads.  O.step() runs in this (Python) thread, whose OpenMP thread count libgomp's
    omp_set_num_threads sets; O.run would step in YADE's own thread, which keeps the -j count."""
    gomp = _libgomp()
    before = gomp.omp_get_max_threads() if gomp else 1
    if gomp:
        gomp.omp_set_num_threads(1)
    try:
        for _ in range(n):
            O.step()
    finally:
        if gomp:
            gomp.omp_set_num_threads(before)


@functools.lru_cache(maxsize=None)
def _libgomp():
    """The OpenMP runtime YADE runs on (None for a YADE without OpenMP: one thread anyway)."""
    import ctypes

    try:
        return ctypes.CDLL("libgomp.so.1")
    except OSError:
        return None


def relax(gp, centers, radii, stages=8, stage_steps=200, check_every=200):
    """(3) restore the radii in `stages` steps and relax in YADE until at rest.

    Runs in a scene of its own, on one thread (`_steps`); the caller's current scene is left as it was."""
    from yade import utils
    from yade.wrapper import (
        Bo1_Facet_Aabb,
        Bo1_Sphere_Aabb,
        ForceResetter,
        FrictMat,
        Ig2_Facet_Sphere_ScGeom,
        Ig2_Sphere_Sphere_ScGeom,
        InsertionSortCollider,
        InteractionLoop,
        Ip2_FrictMat_FrictMat_FrictPhys,
        Law2_ScGeom_FrictPhys_CundallStrack,
        NewtonIntegrator,
        Omega,
    )

    global _SCENE
    O = Omega()
    caller = O.thisScene
    if _SCENE is None or _SCENE == caller:
        _SCENE = O.addScene()
    O.switchToScene(_SCENE)
    try:
        O.resetThisScene()
        mat = O.materials.append(FrictMat(young=1e9, poisson=0.3, frictionAngle=0.0, density=2600.0))
        O.bodies.append(_boundary_facets(gp, mat))
        ids = []
        for (x, y), r in zip(centers, radii):
            b = utils.sphere((float(x), float(y), 0.0), float(r), material=mat)
            b.state.blockedDOFs = "zXYZ"
            ids.append(O.bodies.append(b))
        O.engines = [
            ForceResetter(),
            InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Facet_Aabb()]),
            InteractionLoop(
                [Ig2_Sphere_Sphere_ScGeom(), Ig2_Facet_Sphere_ScGeom()],
                [Ip2_FrictMat_FrictMat_FrictPhys()],
                [Law2_ScGeom_FrictPhys_CundallStrack()],
            ),
            NewtonIntegrator(damping=RELAXATION_DAMPING, gravity=(0, 0, 0)),
        ]
        O.dt = 0.5 * utils.PWaveTimeStep()
        bodies = [O.bodies[i] for i in ids]
        for s in range(1, stages + 1):  # grow from 1/2 to the full radius
            f = 0.5 + 0.5 * s / stages
            for b, r in zip(bodies, radii):
                b.shape.radius = float(f * r)
            _steps(O, stage_steps)
        unb = utils.unbalancedForce()
        while unb > gp.unbalanced:
            if O.iter >= gp.max_steps:
                raise RuntimeError(
                    f"vgcm: packing relaxation did not reach unbalanced force "
                    f"{gp.unbalanced} within max_steps={gp.max_steps} (now {unb:.3g})"
                )
            _steps(O, check_every)
            unb = utils.unbalancedForce()
        out = np.array([[b.state.pos[0], b.state.pos[1]] for b in bodies])
        steps = O.iter
    finally:
        O.resetThisScene()
        O.switchToScene(caller)
    for i, (x, y) in enumerate(out):
        if not _inside(gp, x, y, 0.0):
            raise RuntimeError(f"vgcm: circle {i} left the specimen during relaxation at ({x:.4g}, {y:.4g})")
    return Packing(out, np.asarray(radii, float), steps, float(unb))


def spatial_order(centers, bits=16):
    """(4) permutation numbering points (N, 2) along a Morton (Z-order) curve: the coordinates are
    scaled to integers in [0, 2^bits) over the bounding box and their bits interleaved; ties keep
    their order."""
    c = np.asarray(centers, float)
    if len(c) == 0:
        return np.zeros(0, int)
    lo, span = c.min(axis=0), np.ptp(c, axis=0)
    q = np.floor((c - lo) / np.where(span > 0, span, 1) * (2**bits - 1)).astype(np.uint64)
    key = np.zeros(len(c), np.uint64)
    for b in range(bits):
        for axis in (0, 1):
            key |= ((q[:, axis] >> np.uint64(b)) & np.uint64(1)) << np.uint64(2 * b + axis)
    return np.argsort(key, kind="stable")


def pack(gp):
    """Steps 1-4 for GenerationParams gp (deterministic for a given gp.seed)."""
    rng = np.random.default_rng(gp.seed)
    radii = sample_radii(gp, rng)
    centers = insert_half_radius(gp, radii, rng)
    pk = relax(gp, centers, radii)
    order = spatial_order(pk.centers)
    pk.centers, pk.radii = pk.centers[order], pk.radii[order]
    return pk
