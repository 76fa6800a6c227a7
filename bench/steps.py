# SPDX-License-Identifier: GPL-2.0-or-later
"""Step cost of a VGCM2D scene: median wall time per step over blocks of steps.

    yade [-j T] -n -x bench/steps.py [model=flexible] [specimen=rect|disc] [steps=200] [blocks=7] [out=FILE.json]

The specimen is the standard one (rect: 80 x 160 mm, 1630 cells; disc: D 80 mm,
640 cells; D 2-4 mm, seed 1), Table-1 material of the model, under uniaxial
loading at the default rate (so the contacts carry load and the collider sees
moving bodies); after 300 warm-up steps each block of `steps` steps is timed
with time.perf_counter around O.run(steps, True)."""

import os
import statistics
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))  # yade -x: the bench folder
from common import parse_args, write_json  # noqa: E402


def _args(argv):
    return parse_args(
        argv, dict(model="flexible", specimen="rect", steps=200, blocks=7, out="", warmup=300), "bench/steps.py"
    )


def measure(model, specimen, steps, blocks, warmup):
    from yade import O

    from vgcm import boundary, config

    test = "brazilian" if specimen == "disc" else "uniaxial"
    p = config.parameters(test, [f"model={model}", "plots=False", "vtk=False", "progress=0"])
    asm = config.make_specimen(p, disc=specimen == "disc")
    mat, _ = config.make_material(p)
    scene = config.make_scene(asm, mat, p)
    if specimen == "disc":  # platens; the top one moves down
        top, _ = boundary.add_platens(scene)
        O.bodies[top].state.vel = (0, -p["rate"], 0)
    else:  # bottom face fixed, top face moving down
        faces = boundary.Faces(asm, mat.thickness)
        for axis in ("x", "y"):
            faces.prescribe(0, axis, 0.0)
        faces.prescribe(2, "y", -p["rate"])
    O.run(warmup, True)
    # block ends are stamped from inside the engine loop (O.run(n, True) itself polls every 40 ms)
    import builtins

    from yade.wrapper import PyRunner

    marks = []
    builtins._vgcm_bench_mark = lambda: marks.append(time.perf_counter())
    O.engines = O.engines + [PyRunner(command="_vgcm_bench_mark()", iterPeriod=steps, initRun=True)]
    O.run(steps * blocks + 1, True)
    times = [(b - a) / steps for a, b in zip(marks, marks[1:])][:blocks]
    nodes = sum(len(b.shape.nodes) for b in O.bodies if b.shape.flexible)
    return dict(
        model=model,
        specimen=specimen,
        threads=O.numThreads,
        cells=len(asm.cells),
        nodes=nodes,
        contacts=sum(1 for i in O.interactions if i.isReal),
        steps_per_block=steps,
        blocks=blocks,
        ms_per_step_median=1e3 * statistics.median(times),
        ms_per_step_min=1e3 * min(times),
        ms_per_step_max=1e3 * max(times),
    )


if __name__ == "__main__":
    a = _args(sys.argv[1:])
    r = measure(a["model"], a["specimen"], a["steps"], a["blocks"], a["warmup"])
    print(
        f"vgcm {r['model']} {r['specimen']}: threads {r['threads']} cells {r['cells']} nodes {r['nodes']} "
        f"contacts {r['contacts']}  median {r['ms_per_step_median']:.3f} ms/step "
        f"({r['ms_per_step_min']:.3f} .. {r['ms_per_step_max']:.3f})"
    )
    write_json(a["out"], r)
    os._exit(0)
