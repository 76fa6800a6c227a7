# SPDX-License-Identifier: GPL-2.0-or-later
"""Step-cost ratios that hold on a drifting host: the VGCM scenes and YADE's JCFpm peer in one
process, stepped in alternating blocks.

    yade [-j T] -n -x bench/compare.py [steps=200] [rounds=15] [models=rigid,flexible] [out=FILE.json]
                                       [kernel=EXE kernel_data=FILE]

Scene 0 is bench/jcfpm.py's (1630 bonded spheres, 2D); then one scene per VGCM model on the
default rectangle, loaded as in bench/steps.py.  Each round runs `steps` steps of every scene
(O.step() in a loop, timed with time.perf_counter); the ratios model/JCFpm and flexible/rigid
are taken within each round, and their medians (with min-max) reported: a slow spell of the
host hits both sides of a ratio alike.

With `kernel` (the compiled bench/ref/kernel.cpp) and `kernel_data` (its input, written by
bench/ref/export_flat.py from the default flexible scene), every round also runs the flat-array
reference kernel for `steps` steps (a subprocess with as many OpenMP threads; this process waits
meanwhile), and the ratio flexible/kernel is taken within each round as well."""

import os
import re
import statistics
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))  # yade -x: the bench folder
import jcfpm  # noqa: E402
from common import parse_args, write_json  # noqa: E402


def vgcm_scene(model, asm=None):
    """The current scene: `model` on the default rectangle (or on `asm`), bottom held, top moving down."""
    import vgcm
    from vgcm import config

    p = config.parameters("uniaxial", [f"model={model}", "plots=False", "vtk=False", "progress=0"])
    asm = asm if asm is not None else config.make_specimen(p)
    mat, _ = config.make_material(p)
    config.make_scene(asm, mat, p)
    faces = vgcm.boundary.Faces(asm, mat.thickness)
    for axis in ("x", "y"):
        faces.prescribe(0, axis, 0.0)
    faces.prescribe(2, "y", -p["rate"])


def block(steps):
    from yade import O

    t = time.perf_counter()
    for _ in range(steps):
        O.step()
    return 1e3 * (time.perf_counter() - t) / steps


def kernel_block(exe, data, steps, threads):
    """ms/step of the reference kernel over one timed block of `steps` (after as many warm-up steps)."""
    out = subprocess.run(
        [exe, data, str(steps), "1"],
        capture_output=True,
        text=True,
        check=True,
        env=dict(os.environ, OMP_NUM_THREADS=str(threads)),
    ).stdout
    m = re.search(r"median ([0-9.]+) ms/step", out)
    if not m:
        raise RuntimeError(f"bench/compare.py: no timing in the kernel's output: {out!r}")
    return float(m.group(1))


def main():
    from yade import O

    a = parse_args(
        sys.argv[1:],
        dict(steps=200, rounds=15, models="rigid,flexible", out="", kernel="", kernel_data=""),
        "bench/compare.py",
    )
    models = a["models"].split(",")
    jcfpm.build(*jcfpm.packing())  # scene 0 (O.reset inside: first)
    scenes = {"jcfpm": 0}
    for m in models:
        scenes[m] = O.addScene()
        O.switchToScene(scenes[m])
        vgcm_scene(m)
    for i in scenes.values():  # warm-up
        O.switchToScene(i)
        block(300)
    ms = {name: [] for name in scenes}
    if a["kernel"]:
        ms["kernel"] = []
    for _ in range(a["rounds"]):
        for name, i in scenes.items():
            O.switchToScene(i)
            ms[name].append(block(a["steps"]))
        if a["kernel"]:
            ms["kernel"].append(kernel_block(a["kernel"], a["kernel_data"], a["steps"], O.numThreads))
    med = lambda v: (statistics.median(v), min(v), max(v))
    res = dict(
        threads=O.numThreads,
        steps=a["steps"],
        rounds=a["rounds"],
        ms_per_step={k: med(v) for k, v in ms.items()},
        ratio_to_jcfpm={m: med([x / j for x, j in zip(ms[m], ms["jcfpm"])]) for m in models},
    )
    if "flexible" in ms and "rigid" in ms:
        res["flexible_over_rigid"] = med([f / r for f, r in zip(ms["flexible"], ms["rigid"])])
    if "flexible" in ms and "kernel" in ms:
        res["flexible_over_kernel"] = med([f / k for f, k in zip(ms["flexible"], ms["kernel"])])
    for k, (m, lo, hi) in res["ms_per_step"].items():
        print(f"compare: threads {O.numThreads} {k}: {m:.3f} ms/step ({lo:.3f} .. {hi:.3f})")
    for k, (m, lo, hi) in res["ratio_to_jcfpm"].items():
        print(f"compare: threads {O.numThreads} {k}/jcfpm: {m:.2f} ({lo:.2f} .. {hi:.2f})")
    if "flexible_over_rigid" in res:
        print(
            "compare: threads {} flexible/rigid: {:.2f} ({:.2f} .. {:.2f})".format(
                O.numThreads, *res["flexible_over_rigid"]
            )
        )
    if "flexible_over_kernel" in res:
        print(
            "compare: threads {} flexible/kernel: {:.2f} ({:.2f} .. {:.2f})".format(
                O.numThreads, *res["flexible_over_kernel"]
            )
        )
    write_json(a["out"], res)


if __name__ == "__main__":
    main()
    os._exit(0)
