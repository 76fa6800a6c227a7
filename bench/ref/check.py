# SPDX-License-Identifier: GPL-2.0-or-later
"""Check bench/ref/kernel.cpp against the YADE step: same node positions after M steps.

    build/bin/yade -n -x bench/ref/check.py [--steps M] [--warmup W] [--rate V] [--pressure P]
                      [--threads T] [--damping A] [--kernel EXE] [--file PATH]

The default flexible specimen (bench/ref/export_flat.py default_scene) is loaded by
prescribed faces as in vgcm.protocols.compression: bottom face y held, one bottom vertex x
held, top face y moving down at V m per step (default 1e-8, O.dt = 1), plus a constant edge
pressure P on the lateral faces (default 1 MPa, VgcmCell.nodeExtForce).  YADE runs W steps
(default 100) so that the contacts are loaded, the scene is exported, the kernel runs M steps
(default 200, one block; EXE is compiled as export_flat.compile_kernel does if missing or older than
kernel.cpp or the pkg/vgcm headers it includes), YADE runs the same M steps, and the node
positions are compared: the figure is max |x_kernel - x_yade| / max |x_yade(M) - x_yade(0)|.  T: the kernel's OMP_NUM_THREADS (default 1;
the result does not depend on it).  A: damping set after the build (masses kept), to see how the
local damping amplifies round-off in a kernel built with FMA (-march=native -DVGCM_REF_FMA).  What the kernel cannot
follow is reported: contacts created by the collider (they also refresh YADE's masses), cracks."""

import argparse
import glob
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(sys.argv[0]))  # yade -x sets __file__ to yade itself
sys.path.insert(0, HERE)
from export_flat import compile_kernel, default_scene, export, node_positions, read_diag  # noqa: E402


def kernel_exe(path):
    src = os.path.join(HERE, "kernel.cpp")
    headers = glob.glob(os.path.join(HERE, "..", "..", "pkg", "vgcm", "*.hpp"))  # the math it includes
    if not os.path.exists(path) or os.path.getmtime(path) < max(os.path.getmtime(f) for f in [src] + headers):
        print("check: compiling:", " ".join(compile_kernel(path)), flush=True)
    return path


def counts(O):
    real = sum(1 for I in O.interactions if I.isReal)
    return real, len(O.interactions)


def masses():
    from yade.wrapper import Omega

    return np.array([m for b in Omega().bodies for m in b.shape.nodeMass])


def main(argv):
    ap = argparse.ArgumentParser(prog="check.py")
    ap.add_argument("--steps", type=int, default=200)
    ap.add_argument("--warmup", type=int, default=100)
    ap.add_argument("--rate", type=float, default=1e-8)
    ap.add_argument("--pressure", type=float, default=1e6)
    ap.add_argument("--damping", type=float, default=None, help="set VgcmIntegrator.damping after the build")
    ap.add_argument("--threads", type=int, default=1, help="OMP_NUM_THREADS of the kernel")
    ap.add_argument("--kernel", default="/tmp/vgcm_ref_kernel")
    ap.add_argument("--file", default="/tmp/vgcm_ref_check.bin")
    a = ap.parse_args(argv)
    from yade.wrapper import Omega

    from vgcm.boundary import BOTTOM, LEFT, RIGHT, TOP, Faces, bottom_anchor

    exe = kernel_exe(a.kernel)
    O = Omega()
    asm, mat = default_scene()
    if a.damping is not None:  # the masses stay those of the default damping (refreshMasses not called)
        O.engines[-1].damping = a.damping
    faces = Faces(asm, mat.thickness)
    faces.prescribe(BOTTOM, "y", 0.0)
    faces.prescribe(BOTTOM, "x", 0.0, vertices=bottom_anchor(faces))
    faces.prescribe(TOP, "y", -a.rate / O.dt)
    if a.pressure:
        faces.set_pressure({LEFT: a.pressure, RIGHT: a.pressure})
    O.run(a.warmup, True)
    info = export(a.file)
    x0, m0, c0 = node_positions(), masses(), counts(O)
    law = [e for e in O.engines if type(e).__name__ == "InteractionLoop"][0].lawDispatcher.functors[0]
    cr0 = sum(law.crackCounts())
    print(f"check: exported after {a.warmup} YADE steps: {info}", flush=True)
    env = dict(os.environ, OMP_NUM_THREADS=str(a.threads))  # yade sets it to its own -j count
    out = subprocess.run([exe, a.file, str(a.steps), "1"], check=True, capture_output=True, text=True, env=env).stdout
    print(out.strip())
    xk = np.fromfile(a.file + ".out", np.float64).reshape(-1, 2)
    O.run(a.steps, True)
    xy, m1, c1 = node_positions(), masses(), counts(O)
    cr1 = sum(law.crackCounts())
    disp = np.abs(xy - x0).max()
    diff = np.abs(xk - xy)
    print(
        f"check: {a.steps} steps; YADE max node displacement {disp:.6e} m; interactions real/total "
        f"{c0[0]}/{c0[1]} -> {c1[0]}/{c1[1]}; cracks {cr1 - cr0}; "
        f"node masses {'changed (mass refresh)' if not np.array_equal(m0, m1) else 'unchanged'}"
    )
    integ = O.engines[-1]
    diag = read_diag(a.file)
    rel = {k: abs(diag[k] - getattr(integ, k)) / abs(getattr(integ, k)) for k in ("kinetic", "elastic", "unbalanced")}
    print(
        "check: diagnostics of the last step, relative difference to YADE's: "
        + ", ".join(f"{k} {v:.1e}" for k, v in rel.items()),
        flush=True,
    )
    print(
        f"check: max |x_kernel - x_yade| = {diff.max():.3e} m, relative to the max displacement "
        f"{diff.max() / disp:.3e}; bit-identical coordinates {np.count_nonzero(diff == 0)}/{diff.size}"
    )
    return diff.max() / disp


if __name__ == "__main__":
    main(sys.argv[1:])
