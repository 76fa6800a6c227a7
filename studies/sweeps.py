# SPDX-License-Identifier: GPL-2.0-or-later
"""The micro-parameter sweeps (scripts/tables/sweeps.txt), as Figures 6-7 of the source: macroscopic E and nu
against K_n and eta (rigid and flexible) and against nu_fe (flexible).  A run belongs to the series of the
parameter it varies when the other two have their defaults (the model's Table-1 set, vgcm.material.TABLE1, and
the inner mesh's FE_DEFAULTS).  The plots need matplotlib (imported when plotting).

    yade -n -x studies/scripts/sweep_plots.py runs/sweeps   -> runs/sweeps/sweep_kn.png, sweep_eta.png, sweep_nufe.png, sweeps.md"""

import glob
import json
import os

from vgcm.material import FE_DEFAULTS, TABLE1

#: (material key varied, axis label, models, PNG name)
SWEEPS = (
    ("kn", "K_n [Pa/m]", ("rigid", "flexible"), "sweep_kn"),
    ("eta", "eta = k_s/k_n", ("rigid", "flexible"), "sweep_eta"),
    ("fe_poisson", "nu_fe", ("flexible",), "sweep_nufe"),
)


def defaults(model):
    """The sweep's defaults of a model: K_n and eta of its brittle Table-1 set, nu_fe of the inner mesh."""
    t = TABLE1[f"{model}-brittle"]
    return {"kn": t["kn"], "eta": t["eta"], "fe_poisson": FE_DEFAULTS["fe_poisson"]}


def load(folder):
    """The uniaxial results of a sweep batch (folder/*/uniaxial.json, in path order)."""
    runs = []
    for path in sorted(glob.glob(os.path.join(folder, "*", "uniaxial.json"))):
        with open(path) as f:
            runs.append(json.load(f))
    if not runs:
        raise SystemExit(f"no */uniaxial.json under {folder}")
    return runs


def series(runs, model, vary):
    """(x, E, nu) of the runs of `model` where only `vary` departs from the defaults, sorted by x."""
    default = defaults(model)
    pts = []
    for d in runs:
        m, p = d["material"], d["params"]
        if p["model"] != model:
            continue
        if all(m[k] == v for k, v in default.items() if k != vary):
            pts.append((m[vary], d["E"], d["nu"]))
    return sorted(pts)


def plot(runs, folder):
    """One PNG per sweep (E and nu side by side) in folder; returns their paths."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    for vary, xlabel, models, name in SWEEPS:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.6))
        for model in models:
            s = series(runs, model, vary)
            if not s:
                continue
            x, E, nu = zip(*s)
            a1.plot(x, [e / 1e9 for e in E], "o-", label=model)
            a2.plot(x, nu, "o-", label=model)
        for a, y in ((a1, "E [GPa]"), (a2, "nu")):
            a.set_xlabel(xlabel)
            a.set_ylabel(y)
            a.legend(fontsize=8)
            if vary == "kn":
                a.set_xscale("log")
        fig.tight_layout()
        path = os.path.join(folder, name + ".png")
        fig.savefig(path, dpi=150)
        plt.close(fig)
        written.append(path)
    return written


def sweep_table(runs):
    """Every run's micro-parameters and E, nu (markdown)."""
    rows = ["| OUT | model | K_n [Pa/m] | eta | nu_fe | E [GPa] | nu |", "|---|---|---|---|---|---|---|"]
    for d in runs:
        m = d["material"]
        rows.append(
            f"| {d['params']['OUT']} | {d['params']['model']} | {m['kn']:.4g} | {m['eta']:g} | {m['fe_poisson']:g} | "
            f"{d['E'] / 1e9:.2f} | {d['nu']:.3f} |"
        )
    return "\n".join(rows) + "\n"


def write(folder):
    """The plots and FOLDER/sweeps.md of the sweep batch under folder; returns (PNG paths, the table)."""
    runs = load(folder)
    pngs = plot(runs, folder)
    table = sweep_table(runs)
    with open(os.path.join(folder, "sweeps.md"), "w") as f:
        f.write(table)
    return pngs, table
