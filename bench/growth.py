# SPDX-License-Identifier: GPL-2.0-or-later
"""Growth of the total uniaxial test time with the specimen size.

    yade [-j T] -n -x bench/growth.py [cells=200,400,800,1600,3200,6400] [model=flexible] [rate=R] [out=FILE.json]

For each target cell count N the 1:2 rectangle is scaled (width 80 mm x sqrt(N/1630), the
grain sizes kept) and the whole default uniaxial test runs (vgcm.lab, no plots/VTK), with the
loading rate R [m/step] (default: vgcm.loading.RATE); recorded: cells, steps to the end of
the test, wall time and the mean step cost.  The fitted exponent b of time ~ N^b is printed:
b = (step cost ~ N) + (steps ~ height / rate ~ N^(1/2))."""

import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(sys.argv[0])))  # yade -x: the bench folder
import numpy as np

from common import parse_args, write_json  # noqa: E402


def _args(argv):
    from vgcm.loading import RATE

    return parse_args(
        argv, dict(cells="200,400,800,1600,3200,6400", model="flexible", rate=RATE, out=""), "bench/growth.py"
    )


def main():
    from vgcm import config, lab

    a = _args(sys.argv[1:])
    rows = []
    for n in [int(x) for x in a["cells"].split(",")]:
        s = math.sqrt(n / 1630)
        p = config.parameters(
            "uniaxial",
            [
                f"model={a['model']}",
                f"rate={a['rate']}",
                f"width={0.08 * s:.6f}",
                f"height={0.16 * s:.6f}",
                "plots=False",
                "vtk=False",
                "progress=0",
                f"OUT=/tmp/vgcm-growth-{n}",
            ],
        )
        config.make_specimen(p)  # generated (and cached) outside the timed run
        d = lab.run("uniaxial", p)
        rows.append(
            dict(
                target=n,
                cells=d["cells"],
                steps=d["steps"],
                wall_s=d["wall_time_s"],
                ms_per_step=1e3 * d["wall_time_s"] / d["steps"],
                sigma_c=d["peak_stress"],
            )
        )
        print(
            "growth: " + " ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in rows[-1].items()),
            flush=True,
        )
    c = np.array([r["cells"] for r in rows], float)
    fit = lambda y: float(np.polyfit(np.log(c), np.log(y), 1)[0]) if len(c) > 1 else float("nan")
    res = dict(
        model=a["model"],
        rate=a["rate"],
        rows=rows,
        exponent_time=fit([r["wall_s"] for r in rows]),
        exponent_step=fit([r["ms_per_step"] for r in rows]),
        exponent_steps=fit([r["steps"] for r in rows]),
    )
    print(
        f"growth: time ~ N^{res['exponent_time']:.2f} = (step cost ~ N^{res['exponent_step']:.2f}) x "
        f"(steps ~ N^{res['exponent_steps']:.2f})"
    )
    write_json(a["out"], res)


if __name__ == "__main__":
    main()
    os._exit(0)
