# SPDX-License-Identifier: GPL-2.0-or-later
"""What the Morton numbering of the cells buys: the default flexible rectangle numbered along the
Morton curve (as vgcm.generate makes it) against the same circles in a random order, stepped in
alternating blocks of one process (the ratio survives the host's drift).

    yade [-j T] -n -x bench/order.py [model=flexible] [steps=200] [rounds=15] [seed=7] [out=FILE.json]

seed: the random permutation.  Both scenes are loaded as in bench/steps.py."""

import os
import statistics
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))  # yade -x: the bench folder
from compare import block, vgcm_scene  # noqa: E402

from common import parse_args, write_json  # noqa: E402


def main():
    from yade import O

    import vgcm
    from vgcm import config

    a = parse_args(sys.argv[1:], dict(model="flexible", steps=200, rounds=15, seed=7, out=""), "bench/order.py")
    morton = config.make_specimen(config.parameters("uniaxial", []))
    perm = np.random.default_rng(a["seed"]).permutation(len(morton.circles))
    g = morton.params
    shuffled = vgcm.from_circles(
        morton.circles[perm, :2],
        morton.circles[perm, 2],
        morton.outline,
        thickness=g["thickness"],
        inner_margin=g["inner_margin"],
        snap=g["snap"] * g["dmin"],
        params=g,
    )
    gap = lambda asm: float(np.median(np.abs(asm.edges["a"].astype(int) - asm.edges["b"].astype(int))))
    vgcm_scene(a["model"], morton)
    ids = {"morton": 0, "random": O.addScene()}
    O.switchToScene(ids["random"])
    vgcm_scene(a["model"], shuffled)
    for i in ids.values():
        O.switchToScene(i)
        block(300)
    ms = {k: [] for k in ids}
    for _ in range(a["rounds"]):
        for k, i in ids.items():
            O.switchToScene(i)
            ms[k].append(block(a["steps"]))
    ratio = [r / m for r, m in zip(ms["random"], ms["morton"])]
    res = dict(
        threads=O.numThreads,
        model=a["model"],
        cells=len(morton.cells),
        median_id_gap={"morton": gap(morton), "random": gap(shuffled)},
        ms_per_step={k: statistics.median(v) for k, v in ms.items()},
        random_over_morton=(statistics.median(ratio), min(ratio), max(ratio)),
    )
    print(
        f"order: threads {O.numThreads} {a['model']}: morton {res['ms_per_step']['morton']:.3f} ms/step, random "
        f"{res['ms_per_step']['random']:.3f}; random/morton {res['random_over_morton'][0]:.2f} "
        f"({res['random_over_morton'][1]:.2f} .. {res['random_over_morton'][2]:.2f}); median neighbour id gap "
        f"{res['median_id_gap']['morton']:g} vs {res['median_id_gap']['random']:g}"
    )
    write_json(a["out"], res)


if __name__ == "__main__":
    main()
    os._exit(0)
