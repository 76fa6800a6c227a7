# SPDX-License-Identifier: GPL-2.0-or-later
"""What a user looks at after a test: JSON, CSV, PNG plots and VTK files of the scene.

    write_json(path, data)            numbers and parameters (numpy values converted)
    write_csv(path, curves)           the full curves, one column per quantity
    plot_curves(png, result)          stress-strain (axial, lateral, areal strain) or P-delta
    plot_cracks(png, result)          crack counts by type vs strain
    plot_pattern(png, asm, law)       deformed cells with the broken points coloured by type
    plot_envelope(png, s3, s1, ...)   peak states with the Mohr-Coulomb and Hoek-Brown fits
    scene_vtk(prefix, asm)            PREFIX_cells.vtk (polygons), PREFIX_triangles.vtk (stress),
                                      PREFIX_points.vtk (contact points: damage, crack type)"""
import csv
import json
import math

import numpy as np

TYPE_NAMES = {1: "tensile", 2: "shear"}
TYPE_COLOURS = {"tensile": "tab:red", "shear": "tab:blue"}


def _plain(x):
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return _plain(x.tolist())
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    return x


def write_json(path, data):
    with open(path, "w") as f:
        json.dump(_plain(data), f, indent=1, sort_keys=True)
        f.write("\n")


def write_csv(path, curves):
    keys = list(curves)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for row in zip(*(curves[k] for k in keys)):
            w.writerow([f"{v:.10g}" for v in row])


def _figure(*a, **kw):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt, plt.subplots(*a, **kw)


def plot_curves(png, result, title=""):
    plt, (fig, ax) = _figure(figsize=(6.4, 4.4))
    c = result.curves
    if result.name == "brazilian":
        ax.plot(c["delta"] * 1e3, c["P"] / 1e3, "k-")
        ax.set_xlabel("platen displacement [mm]")
        ax.set_ylabel("P [kN]")
        ax2 = ax.twinx()
        ax2.plot(c["delta"] * 1e3, c["sigma_t"] / 1e6, alpha=0)
        ax2.set_ylabel(r"$2P/\pi D t$ [MPa]")
    else:
        s = (-c["sigma_a"] if result.name == "tension" else c["sigma_a"]) / 1e6
        for key, label, style in (("eps_a", r"axial $\varepsilon_a$", "k-"), ("eps_l", r"lateral $\varepsilon_l$", "b-"),
                                  ("eps_v", r"areal $\varepsilon_a+\varepsilon_l$", "g--")):
            e = -c[key] if result.name == "tension" else c[key]
            ax.plot(e * 1e3, s, style, label=label)
        ax.axvline(0, color="0.7", lw=0.5)
        ax.set_xlabel("strain [1e-3] (compression > 0)" if result.name != "tension" else "strain [1e-3] (extension > 0)")
        ax.set_ylabel("axial stress [MPa]" if result.name != "tension" else "tensile stress [MPa]")
        ax.legend(fontsize=8)
    ax.set_title(title or result.name, fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=150)
    plt.close(fig)


def plot_cracks(png, result, title=""):
    plt, (fig, ax) = _figure(figsize=(6.4, 4.0))
    c = result.curves
    e = np.abs(c["eps_a"]) * 1e3
    ax.plot(e, c["cracks_tensile"], color=TYPE_COLOURS["tensile"], label="tensile")
    ax.plot(e, c["cracks_shear"], color=TYPE_COLOURS["shear"], label="shear")
    ax.plot(e, c["cracks_tensile"] + c["cracks_shear"], "k--", label="total")
    ax.set_xlabel("|axial strain| [1e-3]" if result.name != "brazilian" else "platen displacement / D [1e-3]")
    ax.set_ylabel("cracks (broken contact points)")
    ax.legend(fontsize=8)
    ax.set_title(title or result.name, fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=150)
    plt.close(fig)


def current_nodes(asm):
    """(Nn, 2) current positions of the assembly's nodes (rigid cells: their vertices moved
    with the body, and the body centre for the inner node)."""
    from yade.wrapper import Omega
    from .boundary import vertices_xy
    O = Omega()
    out = asm.nodes.copy()
    for c in range(len(asm.cells)):
        f, k = asm.cells["first_node"][c], asm.cells["n_vertices"][c]
        b = O.bodies[c]
        if b.shape.flexible:
            out[f:f + k + 1] = [(p[0], p[1]) for p in b.shape.nodes]
        else:
            out[f:f + k] = vertices_xy(b, range(k))
            out[f + k] = (b.state.pos[0], b.state.pos[1])
    return out


def contact_points(law):
    """Current contact points of the scene: dict of arrays pos (n, 2), damage D_c, crack_type
    (0 none, 1 tensile, 2 shear, from the crack log) and cohesive (created on a Laguerre edge)."""
    from yade.wrapper import Omega
    types = {}
    for c in law.cracks:
        types[(c["id1"], c["id2"], c["point"])] = 1 if c["type"] == "tensile" else 2
    pos, dmg, typ, coh = [], [], [], []
    for I in Omega().interactions:
        g, p = I.geom, I.phys
        if not hasattr(p, "broken"):
            continue
        bil = len(p.dn) > 0
        for j, x in enumerate(g.points):
            pos.append((x[0], x[1]))
            dmg.append(min(1.0, p.dn[j] + p.ds[j]) if bil and not p.broken[j] else float(p.broken[j]))
            typ.append(types.get((I.id1, I.id2, j), 0))
            coh.append(int(p.cohesive))
    return {"pos": np.array(pos).reshape(-1, 2), "damage": np.array(dmg), "crack_type": np.array(typ, int),
            "cohesive": np.array(coh, int)}


def plot_pattern(png, asm, law, title=""):
    """Deformed cells; the cracked contact points at their current positions, by type."""
    from matplotlib.collections import PolyCollection
    nodes = current_nodes(asm)
    lo, hi = nodes.min(axis=0), nodes.max(axis=0)
    size = hi - lo
    plt, (fig, ax) = _figure(figsize=(6 * size[0] / size.max() + 1.2, 6 * size[1] / size.max() + 0.6))
    polys = [nodes[f:f + k] for f, k in zip(asm.cells["first_node"], asm.cells["n_vertices"])]
    ax.add_collection(PolyCollection(polys, facecolors="0.93", edgecolors="0.6", linewidths=0.2))
    pts = contact_points(law)
    for code, name in TYPE_NAMES.items():
        p = pts["pos"][pts["crack_type"] == code]
        ax.plot(p[:, 0], p[:, 1], ".", ms=1.5, color=TYPE_COLOURS[name], label=f"{name} ({len(p)})")
    ax.set_aspect("equal")
    ax.set_xlim(lo[0] - 0.02 * size.max(), hi[0] + 0.02 * size.max())
    ax.set_ylim(lo[1] - 0.02 * size.max(), hi[1] + 0.02 * size.max())
    ax.legend(fontsize=7, loc="upper right", markerscale=6)
    ax.set_title(title or "crack pattern", fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=200)
    plt.close(fig)


def plot_envelope(png, sigma3, sigma1, mc=None, hb=None, sigma_c=None, title=""):
    from .macro import mohr_coulomb_sigma1, hoek_brown_sigma1
    plt, (fig, ax) = _figure(figsize=(6.0, 4.4))
    s3, s1 = np.asarray(sigma3) / 1e6, np.asarray(sigma1) / 1e6
    x = np.linspace(0, max(s3.max(), 1) * 1.1, 100) * 1e6
    ax.plot(s3, s1, "ko", label="peaks")
    if mc:
        ax.plot(x / 1e6, mohr_coulomb_sigma1(x, mc["c"], mc["phi_deg"]) / 1e6, "b-",
                label=f"Mohr-Coulomb c = {mc['c'] / 1e6:.1f} MPa, phi = {mc['phi_deg']:.1f} deg")
    if hb and sigma_c:
        ax.plot(x / 1e6, hoek_brown_sigma1(x, sigma_c, hb["hb_m"]) / 1e6, "r--",
                label=f"Hoek-Brown m = {hb['hb_m']:.1f}, sigma_c = {sigma_c / 1e6:.1f} MPa")
    ax.set_xlabel(r"$\sigma_3$ [MPa]")
    ax.set_ylabel(r"$\sigma_1$ at peak [MPa]")
    ax.legend(fontsize=8)
    ax.set_title(title or "strength envelope", fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=150)
    plt.close(fig)


def _vtk_header(f, title):
    f.write("# vtk DataFile Version 3.0\n" + title[:250] + "\nASCII\nDATASET POLYDATA\n")


def _vtk_points(f, pts):
    f.write(f"POINTS {len(pts)} double\n")
    for p in pts:
        f.write(f"{p[0]:.10g} {p[1]:.10g} 0\n")


def scene_vtk(prefix, asm, title="vgcm"):
    """Write the current scene as three legacy VTK polydata files; returns their paths."""
    from yade.wrapper import Omega
    O = Omega()
    nodes = current_nodes(asm)
    cells = asm.cells
    paths = [prefix + "_cells.vtk", prefix + "_triangles.vtk", prefix + "_points.vtk"]
    with open(paths[0], "w") as f:      # cells as polygons
        _vtk_header(f, title + " cells")
        _vtk_points(f, nodes)
        n = len(cells)
        f.write(f"POLYGONS {n} {int((cells['n_vertices'] + 1).sum())}\n")
        for fn, k in zip(cells["first_node"], cells["n_vertices"]):
            f.write(f"{k} " + " ".join(str(fn + i) for i in range(k)) + "\n")
        f.write(f"CELL_DATA {n}\nSCALARS cell int 1\nLOOKUP_TABLE default\n")
        f.write("\n".join(str(i) for i in range(n)) + "\n")
        f.write("SCALARS flexible int 1\nLOOKUP_TABLE default\n")
        f.write("\n".join(str(int(O.bodies[i].shape.flexible)) for i in range(n)) + "\n")
    stress = np.zeros((len(asm.triangles), 3))   # global frame, tension > 0
    from .macro import _rotate
    for c in range(len(cells)):
        sh = O.bodies[c].shape
        if sh.flexible and len(sh.stress):
            f0 = cells["first_triangle"][c]
            for i, (s, a) in enumerate(zip(sh.stress, sh.triangleAngle)):
                stress[f0 + i] = _rotate(tuple(s), a)
    with open(paths[1], "w") as f:      # triangles with their stress
        _vtk_header(f, title + " triangles")
        _vtk_points(f, nodes)
        t = asm.triangles
        f.write(f"POLYGONS {len(t)} {4 * len(t)}\n")
        for a, b, c in t:
            f.write(f"3 {a} {b} {c}\n")
        f.write(f"CELL_DATA {len(t)}\n")
        for i, name in enumerate(("sxx", "syy", "sxy")):
            f.write(f"SCALARS {name} double 1\nLOOKUP_TABLE default\n")
            f.write("\n".join(f"{v:.8g}" for v in stress[:, i]) + "\n")
    cp = contact_points(law_of(O))
    pts, dmg, typ, coh = cp["pos"], cp["damage"], cp["crack_type"], cp["cohesive"]
    with open(paths[2], "w") as f:      # contact points
        _vtk_header(f, title + " contact points (crack_type 0 none, 1 tensile, 2 shear)")
        _vtk_points(f, pts)
        f.write(f"VERTICES {len(pts)} {2 * len(pts)}\n")
        f.write("".join(f"1 {i}\n" for i in range(len(pts))))
        f.write(f"POINT_DATA {len(pts)}\nSCALARS damage double 1\nLOOKUP_TABLE default\n")
        f.write("\n".join(f"{v:.6g}" for v in dmg) + "\n")
        f.write("SCALARS crack_type int 1\nLOOKUP_TABLE default\n" + "\n".join(map(str, typ)) + "\n")
        f.write("SCALARS cohesive int 1\nLOOKUP_TABLE default\n" + "\n".join(map(str, coh)) + "\n")
    return paths


def law_of(O):
    """The VGCM contact law of the current scene."""
    for e in O.engines:
        if hasattr(e, "lawDispatcher"):
            for f in e.lawDispatcher.functors:
                if hasattr(f, "crackCounts"):
                    return f
    raise RuntimeError("no Law2_VgcmGeom_VgcmPhys_Vgcm in O.engines")


SUMMARY_COLUMNS = (("test", "test", None), ("model", "model", None), ("law", "law", None), ("seed", "seed", None),
                   ("rate", "rate [m/step]", None), ("E", "E [GPa]", 1e9), ("nu", "nu", 1),
                   ("peak_stress", "peak [MPa]", 1e6), ("tensile_strength_direct", "sigma_t,dir [MPa]", 1e6),
                   ("tensile_strength_indirect", "sigma_t,ind [MPa]", 1e6), ("c", "c [MPa]", 1e6),
                   ("phi_deg", "phi [deg]", 1), ("hb_m", "m_HB", 1), ("steps", "steps", None),
                   ("wall_time_s", "wall [s]", 1))


def summary_table(jsons):
    """A markdown table of finished runs (the dicts of their OUT/<test>.json), one row each."""
    head = "| OUT | " + " | ".join(h for _, h, _ in SUMMARY_COLUMNS) + " |"
    rows = [head, "|" + "---|" * (len(SUMMARY_COLUMNS) + 1)]
    for d in jsons:
        cells = [str(d["params"]["OUT"])]
        for key, _, scale in SUMMARY_COLUMNS:
            v = d.get(key, d["params"].get(key))
            if v is None:
                cells.append("-")
            elif scale is None:
                cells.append(f"{v:g}" if isinstance(v, float) else str(v))
            else:
                cells.append(f"{v / scale:.4g}")
        rows.append("| " + " | ".join(cells) + " |")
    return "\n".join(rows) + "\n"


#: the strength a rate-convergence table follows, per test
STRENGTH_KEY = {"uniaxial": "peak_stress", "biaxial": "peak_stress", "tension": "tensile_strength_direct",
                "brazilian": "tensile_strength_indirect"}


def rate_table(jsons, key=None, source_rate=6.25e-7):
    """Markdown table of a rate-convergence batch: per test and loading rate, the mean and sample
    standard deviation over the seeds of the strength (`key`, default STRENGTH_KEY of the test), the
    change of the mean from the next faster rate (where both have >= 2 seeds) and, for seed 1 alone,
    the same change (one assembly, no seed scatter).
    jsons: result dicts (OUT/<test>.json) with params 'rate' and 'seed'."""
    import statistics
    groups, steps_of = {}, {}
    for d in jsons:
        k = key or STRENGTH_KEY.get(d.get("test"))
        if k is None or d.get(k) is None:
            continue
        groups.setdefault(d["test"], {}).setdefault(d["params"]["rate"], {})[d["params"]["seed"]] = d[k]
        steps_of.setdefault(d["test"], {}).setdefault(d["params"]["rate"], {})[d["params"]["seed"]] = d["steps"]
    lines = ["| test | rate (× source) | seeds | mean [MPa] | std [MPa] | Δ mean | seed 1 [MPa] | Δ seed 1 | steps (mean) |",
             "|---|---|---|---|---|---|---|---|---|"]
    for test in sorted(groups):
        prev_mean = prev_one = None
        prev_n = 0
        for rate in sorted(groups[test], reverse=True):
            runs = groups[test][rate]
            vals = [runs[s] / 1e6 for s in sorted(runs)]
            mean = statistics.mean(vals)
            std = statistics.stdev(vals) if len(vals) > 1 else float("nan")
            one = runs[1] / 1e6 if 1 in runs else None
            dm = f"{100 * (mean / prev_mean - 1):+.1f} %" if prev_mean and len(vals) > 1 and prev_n > 1 else ""
            d1 = f"{100 * (one / prev_one - 1):+.1f} %" if one and prev_one else ""
            steps = statistics.mean(steps_of[test][rate].values())
            lines.append(f"| {test} | 1/{source_rate / rate:.0f} | {len(vals)} | {mean:.2f} | {'' if std != std else f'{std:.2f}'} | {dm} | "
                         f"{'' if one is None else f'{one:.2f}'} | {d1} | {steps:.0f} |")
            prev_mean, prev_one, prev_n = mean, one, len(vals)
    return "\n".join(lines) + "\n"
