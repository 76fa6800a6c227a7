# SPDX-License-Identifier: GPL-2.0-or-later
"""Plots of a finished sweep batch (scripts/tables/sweeps.txt): macroscopic E and nu against
K_n and eta (rigid and flexible) and against nu_fe (flexible), as Figures 6-7 of the source.

    yade -n -x scripts/sweep_plots.py runs/sweeps   -> runs/sweeps/sweep_kn.png, sweep_eta.png, sweep_nufe.png, sweeps.md"""
import glob
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

from vgcm import report

folder = sys.argv[1] if len(sys.argv) > 1 else "runs/sweeps"
runs = [json.load(open(f)) for f in sorted(glob.glob(os.path.join(folder, "*", "uniaxial.json")))]
if not runs:
    raise SystemExit(f"no */uniaxial.json under {folder}")
DEFAULT = {"rigid": 109.83e11, "flexible": 211.56e11}


def series(model, vary):
    """(x, E, nu) of the runs of `model` where only `vary` departs from the defaults."""
    pts = []
    for d in runs:
        m, p = d["material"], d["params"]
        if p["model"] != model:
            continue
        others = {"kn": m["kn"] == DEFAULT[model], "eta": m["eta"] == 0.285, "fe_poisson": m["fe_poisson"] == 0.23}
        if all(ok for k, ok in others.items() if k != vary):
            pts.append((m[vary], d["E"], d["nu"]))
    return sorted(pts)


for vary, label, models in (("kn", "K_n [Pa/m]", ("rigid", "flexible")), ("eta", "eta = k_s/k_n", ("rigid", "flexible")),
                            ("fe_poisson", "nu_fe", ("flexible",))):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
    for model in models:
        s = series(model, vary)
        if not s:
            continue
        x, E, nu = zip(*s)
        a1.plot(x, [e / 1e9 for e in E], "o-", label=model)
        a2.plot(x, nu, "o-", label=model)
    for a, y in ((a1, "E [GPa]"), (a2, "nu")):
        a.set_xlabel(label)
        a.set_ylabel(y)
        a.legend(fontsize=8)
        if vary == "kn":
            a.set_xscale("log")
    fig.tight_layout()
    name = {"kn": "sweep_kn", "eta": "sweep_eta", "fe_poisson": "sweep_nufe"}[vary]
    fig.savefig(os.path.join(folder, name + ".png"), dpi=150)
    plt.close(fig)
    print("wrote", os.path.join(folder, name + ".png"))
with open(os.path.join(folder, "sweeps.md"), "w") as f:
    rows = ["| OUT | model | K_n [Pa/m] | eta | nu_fe | E [GPa] | nu |", "|---|---|---|---|---|---|---|"]
    for d in runs:
        m = d["material"]
        rows.append(f"| {d['params']['OUT']} | {d['params']['model']} | {m['kn']:.4g} | {m['eta']:g} | {m['fe_poisson']:g} | "
                    f"{d['E'] / 1e9:.2f} | {d['nu']:.3f} |")
    f.write("\n".join(rows) + "\n")
print(open(os.path.join(folder, "sweeps.md")).read())
