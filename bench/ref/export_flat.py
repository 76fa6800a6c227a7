# SPDX-License-Identifier: GPL-2.0-or-later
"""Export the current flexible VGCM scene as one flat binary file for bench/ref/kernel.cpp.

    build/bin/yade -n -x bench/ref/export_flat.py OUT.bin [WARMUP_STEPS]
        builds the default flexible specimen (the scripts' assembly cache), loads it with a random velocity field, runs
        WARMUP_STEPS (default 100) steps and writes OUT.bin.
    from export_flat import export; export(path)      # any current flexible, brittle scene

File layout (little-endian, native sizes; i32 = int32, f64 = float64; arrays follow one
another with no padding, in this order):

  char[8]  magic "VGCMREF2"
  i64[8]   C cells, N nodes, T triangles, K contacts, P contact points, L = 2K,
           VgcmIntegrator.blowupWindow, O.iter
  f64[8]   E_fe, nu_fe, thickness, damping alpha, dt, massSafety, massScaling (0/1),
           VgcmIntegrator.blowupFactor
  cells     i32 nodeOff[C+1] (global node index = nodeOff[c] + local; the inner node is the
            last one of a cell), i32 triOff[C+1], f64 radius[C], f64 centerOffset x[C], y[C]
  nodes     f64 x[N], y[N], vx[N], vy[N] (half-step velocity), mass[N], extFx[N], extFy[N],
            refX[N], refY[N] (VgcmCell.refNodes); i32 blocked[N] (bit 0: x, bit 1: y held at the
            stored velocity)
  triangles i32 nodes[3T] (fan triangle k of cell c: local k, k+1 mod nv, nv); the kernel derives
            their reference data from the reference nodes, as VgcmCell does
  contacts  i32 ids[2K] (body 1 = A, body 2 = B; body id = cell index), i32 triNodes[6K]
            (A's triangle triA: 3 global nodes, then B's triB), i32 ptOff[K+1], i32 flags[K]
            (bit 0 laguerre, bit 1 cohesive), f64 dv[K], eta[K], mu[K], sigmaT[K], tau[K]
  points    f64 offset[P], kn[P], area[P], fn[P], fs[P], gap[P]; i32 broken[P]
  per cell  i32 ccOff[C+1], i32 cc[L]: the cell's real contacts in YADE's Body::intrs order
            (by the other body's id), encoded 2 k + (1 if the cell is body 1 of contact k)
"""

import os
import sys

import numpy as np

MAGIC = b"VGCMREF2"


def export(path):
    """Write the current scene (all bodies flexible VgcmCells, brittle law) to `path`."""
    from yade.wrapper import Omega, VgcmIntegrator

    O = Omega()
    integ = [e for e in O.engines if isinstance(e, VgcmIntegrator)]
    if len(integ) != 1:
        raise ValueError("export: the scene needs exactly one VgcmIntegrator")
    integ = integ[0]
    mat = O.materials[0]
    C = len(O.bodies)
    node_off, tri_off = [0], [0]
    radius, cox, coy = [], [], []
    nx, ny, nvx, nvy, nm, fex, fey, rx, ry, blk = [], [], [], [], [], [], [], [], [], []
    tn = []
    for i in range(C):
        b = O.bodies[i]
        s = b.shape
        if b.id != i or not s.flexible or b.material is not mat:
            raise ValueError(f"export: body {i} is not a flexible VgcmCell with O.materials[0] (id = index required)")
        nn, nv = len(s.nodes), len(s.nodes) - 1
        o = node_off[-1]
        node_off.append(o + nn)
        tri_off.append(tri_off[-1] + nv)
        radius.append(s.radius)
        cox.append(s.centerOffset[0])
        coy.append(s.centerOffset[1])
        ext = list(s.nodeExtForce) or [(0.0, 0.0)] * nn
        bl = list(s.nodeBlocked) or [0] * nn
        if len(s.nodeMass) != nn:
            raise ValueError(f"export: body {i} has no node masses (call VgcmIntegrator.refreshMasses())")
        for k in range(nn):
            nx.append(s.nodes[k][0])
            ny.append(s.nodes[k][1])
            nvx.append(s.nodeVel[k][0])
            nvy.append(s.nodeVel[k][1])
            nm.append(s.nodeMass[k])
            fex.append(ext[k][0])
            fey.append(ext[k][1])
            blk.append(bl[k])
            rx.append(s.refNodes[k][0])
            ry.append(s.refNodes[k][1])
        for k in range(nv):
            tn += [o + k, o + (k + 1) % nv, o + nv]
    ids, trin, ptoff, flags = [], [], [0], []
    dv, eta, mu, sig, tau = [], [], [], [], []
    off, kn, parea, fn, fs, gap, broken = [], [], [], [], [], [], []
    per_cell = [[] for _ in range(C)]
    for I in O.interactions:
        if not I.isReal:
            continue
        g, p = I.geom, I.phys
        if p.bilinear:
            raise ValueError("export: the reference kernel implements the brittle law only")
        k = len(ids) // 2
        ids += [I.id1, I.id2]
        for cid, tri in ((I.id1, g.triA), (I.id2, g.triB)):
            o, nv = node_off[cid], node_off[cid + 1] - node_off[cid] - 1
            trin += [o + tri, o + (tri + 1) % nv, o + nv]
        npt = len(g.offsets)
        ptoff.append(ptoff[-1] + npt)
        flags.append(int(g.laguerre) | (int(p.cohesive) << 1))
        dv.append(g.dv)
        eta.append(p.eta)
        mu.append(p.mu)
        sig.append(p.sigmaT)
        tau.append(p.tau)
        off += list(g.offsets)
        kn += list(p.kn)
        parea += list(p.areas)
        fn += list(p.fn)
        fs += list(p.fs)
        gap += list(p.gap)
        broken += [int(x) for x in p.broken]
        per_cell[I.id1].append((I.id2, 2 * k + 1))
        per_cell[I.id2].append((I.id1, 2 * k))
    cc_off, cc = [0], []
    for lst in per_cell:
        cc += [code for _, code in sorted(lst)]
        cc_off.append(len(cc))
    K = len(ids) // 2
    counts = np.array([C, node_off[-1], tri_off[-1], K, ptoff[-1], len(cc), integ.blowupWindow, O.iter], np.int64)
    params = np.array(
        [
            mat.feYoung,
            mat.fePoisson,
            mat.thickness,
            integ.damping,
            O.dt,
            integ.massSafety,
            float(integ.massScaling),
            integ.blowupFactor,
        ],
        np.float64,
    )
    i32 = lambda a: np.asarray(a, np.int32)
    f64 = lambda a: np.asarray(a, np.float64)
    arrays = [
        i32(node_off),
        i32(tri_off),
        f64(radius),
        f64(cox),
        f64(coy),
        f64(nx),
        f64(ny),
        f64(nvx),
        f64(nvy),
        f64(nm),
        f64(fex),
        f64(fey),
        f64(rx),
        f64(ry),
        i32(blk),
        i32(tn),
        i32(ids),
        i32(trin),
        i32(ptoff),
        i32(flags),
        f64(dv),
        f64(eta),
        f64(mu),
        f64(sig),
        f64(tau),
        f64(off),
        f64(kn),
        f64(parea),
        f64(fn),
        f64(fs),
        f64(gap),
        i32(broken),
        i32(cc_off),
        i32(cc),
    ]
    with open(path, "wb") as f:
        f.write(MAGIC)
        f.write(counts.astype("<i8").tobytes())
        f.write(params.astype("<f8").tobytes())
        for a in arrays:
            f.write(a.astype(a.dtype.newbyteorder("<")).tobytes())
    return dict(cells=C, nodes=int(node_off[-1]), triangles=int(tri_off[-1]), contacts=K, points=int(ptoff[-1]))


#: how bench/ref/kernel.cpp is compiled: as YADE compiles the plugin (-O3, the default instruction set: no FMA)
KERNEL_CXX = ["g++", "-O3", "-fopenmp"]


def compile_kernel(exe, defines=()):
    """Compile bench/ref/kernel.cpp to `exe` (KERNEL_CXX; `defines`: e.g. ["VGCM_REF_BARE"])."""
    import subprocess

    src = os.path.join(os.path.dirname(os.path.abspath(__file__)), "kernel.cpp")
    cmd = KERNEL_CXX + [f"-D{d}" for d in defines] + [src, "-o", exe]
    subprocess.run(cmd, check=True)
    return cmd


def node_positions():
    """(N, 2) current node positions of the scene, in the export's global node order."""
    from yade.wrapper import Omega

    O = Omega()
    return np.array([(p[0], p[1]) for b in O.bodies for p in b.shape.nodes])


def read_diag(path):
    """The kernel's diagnostics of its last step (PATH.diag, written by kernel.cpp): {name: value}."""
    with open(path + ".diag") as f:
        return {k: float(v) for k, v in (line.split() for line in f)}


def default_scene(threads=None):
    """The default flexible specimen (from the scripts' assembly cache), built in YADE."""
    from yade.wrapper import Omega

    import vgcm
    from vgcm import config

    O = Omega()
    asm = config.make_specimen(config.parameters("uniaxial", []))
    mat = vgcm.material(**vgcm.TABLE1["flexible-brittle"])
    vgcm.build(asm, mat, model="flexible", threads=O.numThreads if threads is None else threads)
    return asm, mat


if __name__ == "__main__":
    from yade.wrapper import Omega

    if len(sys.argv) < 2:
        sys.exit("usage: yade -n -x bench/ref/export_flat.py OUT.bin [WARMUP_STEPS]")
    O = Omega()
    default_scene()
    rng = np.random.default_rng(0)  # a random velocity field: the contacts carry forces
    for b in O.bodies:
        b.shape.nodeVel = [tuple(1e-8 * rng.standard_normal(2))] * len(b.shape.nodes)
    O.run(int(sys.argv[2]) if len(sys.argv) > 2 else 100, True)
    print("export:", export(sys.argv[1]), "->", sys.argv[1])
