# SPDX-License-Identifier: GPL-2.0-or-later
"""Every picture vgcm draws (PNG, matplotlib with the Agg backend).

    plot_assembly(asm, png)           a specimen as generated: Laguerre cells and inner triangles
                                      (also Assembly.plot)
    plot_curves(png, result)          stress-strain (axial, lateral, areal strain) or P-delta of a test
    plot_cracks(png, result)          crack counts by type vs strain
    plot_pattern(png, scene)          the cells now, with the cracked contact points coloured by type
    plot_envelope(png, s3, s1, ...)   peak states with the Mohr-Coulomb (free, anchored) and Hoek-Brown fits
    plot_calibration(folder, ...)     a calibration's convergence and parameter-target scatter

`result` is a `vgcm.protocols.Result`, `scene` a `vgcm.Scene`."""

import os

import numpy as np

CRACK_COLOURS = {"tensile": "tab:red", "shear": "tab:blue"}


def _figure(*a, **kw):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt, plt.subplots(*a, **kw)


def plot_curves(png, result, title=""):
    """Stress against the axial, lateral and areal strains (Brazilian: P and 2P/(pi D t) against the platen
    displacement)."""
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
        for key, label, style in (
            ("eps_a", r"axial $\varepsilon_a$", "k-"),
            ("eps_l", r"lateral $\varepsilon_l$", "b-"),
            ("eps_v", r"areal $\varepsilon_a+\varepsilon_l$", "g--"),
        ):
            e = -c[key] if result.name == "tension" else c[key]
            ax.plot(e * 1e3, s, style, label=label)
        ax.axvline(0, color="0.7", lw=0.5)
        ax.set_xlabel(
            "strain [1e-3] (compression > 0)" if result.name != "tension" else "strain [1e-3] (extension > 0)"
        )
        ax.set_ylabel("axial stress [MPa]" if result.name != "tension" else "tensile stress [MPa]")
        ax.legend(fontsize=8)
    ax.set_title(title or result.name, fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=150)
    plt.close(fig)


def plot_cracks(png, result, title=""):
    """The counts of tensile, shear and all cracks (broken contact points) against the strain."""
    plt, (fig, ax) = _figure(figsize=(6.4, 4.0))
    c = result.curves
    e = np.abs(c["eps_a"]) * 1e3
    ax.plot(e, c["cracks_tensile"], color=CRACK_COLOURS["tensile"], label="tensile")
    ax.plot(e, c["cracks_shear"], color=CRACK_COLOURS["shear"], label="shear")
    ax.plot(e, c["cracks_tensile"] + c["cracks_shear"], "k--", label="total")
    ax.set_xlabel("|axial strain| [1e-3]" if result.name != "brazilian" else "platen displacement / D [1e-3]")
    ax.set_ylabel("cracks (broken contact points)")
    ax.legend(fontsize=8)
    ax.set_title(title or result.name, fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=150)
    plt.close(fig)


def plot_assembly(asm, png_path, triangles=True, dpi=200, title=None):
    """Laguerre cells (filled, coloured by cell) with their inner triangles."""
    from matplotlib.collections import LineCollection, PolyCollection

    xy = asm.nodes
    lo, hi = asm.outline.min(axis=0), asm.outline.max(axis=0)
    size = hi - lo
    plt, (fig, ax) = _figure(figsize=(6 * size[0] / size.max() + 1, 6 * size[1] / size.max() + 0.6))
    polys = [asm.cell_vertices(c) for c in range(len(asm.cells))]
    rng = np.random.default_rng(0)
    ax.add_collection(
        PolyCollection(polys, facecolors=plt.cm.Pastel1(rng.integers(0, 9, len(polys))), edgecolors="k", linewidths=0.4)
    )
    if triangles:
        t = asm.triangles
        spokes = np.stack([xy[t[:, 0]], xy[t[:, 2]]], axis=1)  # vertex -> inner node
        ax.add_collection(LineCollection(spokes, colors="0.45", linewidths=0.15))
    ax.plot(*np.vstack([asm.outline, asm.outline[:1]]).T, "k-", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlim(lo[0] - 0.02 * size.max(), hi[0] + 0.02 * size.max())
    ax.set_ylim(lo[1] - 0.02 * size.max(), hi[1] + 0.02 * size.max())
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or f"{len(asm.cells)} Laguerre cells, {len(asm.triangles)} triangles", fontsize=9)
    fig.tight_layout()
    fig.savefig(png_path, dpi=dpi)
    plt.close(fig)
    return png_path


def plot_pattern(png, scene, title=""):
    """The cells of `scene` as they are now; the cracked contact points at their current positions, by type."""
    from matplotlib.collections import PolyCollection

    from .scene import CRACK_TYPES

    asm = scene.assembly
    nodes = scene.node_positions()
    lo, hi = nodes.min(axis=0), nodes.max(axis=0)
    size = hi - lo
    plt, (fig, ax) = _figure(figsize=(6 * size[0] / size.max() + 1.2, 6 * size[1] / size.max() + 0.6))
    polys = [nodes[f : f + k] for f, k in zip(asm.cells["first_node"], asm.cells["n_vertices"])]
    ax.add_collection(PolyCollection(polys, facecolors="0.93", edgecolors="0.6", linewidths=0.2))
    pts = scene.contact_points()
    for code, name in CRACK_TYPES.items():
        at = pts["pos"][pts["crack_type"] == code]
        ax.plot(at[:, 0], at[:, 1], ".", ms=1.5, color=CRACK_COLOURS[name], label=f"{name} ({len(at)})")
    ax.set_aspect("equal")
    ax.set_xlim(lo[0] - 0.02 * size.max(), hi[0] + 0.02 * size.max())
    ax.set_ylim(lo[1] - 0.02 * size.max(), hi[1] + 0.02 * size.max())
    ax.legend(fontsize=7, loc="upper right", markerscale=6)
    ax.set_title(title or "crack pattern", fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=200)
    plt.close(fig)


def plot_envelope(png, sigma3, sigma1, mc=None, hb=None, sigma_c=None, title="", anchored=None, range_fits=()):
    """The peak states (sigma_3, sigma_1) [Pa] with the fits of vgcm.macro: mc the free-intercept
    Mohr-Coulomb fit (`mohr_coulomb`, solid blue), anchored the one through (0, sigma_c)
    (`mohr_coulomb_anchored`, dash-dot green), hb the Hoek-Brown fit (dashed red), and range_fits
    the fits over a range of sigma_3 (`mohr_coulomb_fits`' mc_free_range, mc_anchored_range: thin
    lines over their range only).  A fit that is None or holds an `error` is not drawn."""
    from .macro import hoek_brown_sigma1, mohr_coulomb_sigma1

    plt, (fig, ax) = _figure(figsize=(6.0, 4.4))
    s3, s1 = np.asarray(sigma3) / 1e6, np.asarray(sigma1) / 1e6
    x = np.linspace(0, max(s3.max(), 1) * 1.1, 100) * 1e6
    ax.plot(s3, s1, "ko", label="peaks")
    if mc:
        ax.plot(
            x / 1e6,
            mohr_coulomb_sigma1(x, mc["c"], mc["phi_deg"]) / 1e6,
            "b-",
            label=f"Mohr-Coulomb, free intercept: c = {mc['c'] / 1e6:.1f} MPa, phi = {mc['phi_deg']:.1f} deg",
        )
    if anchored and "error" not in anchored:
        ax.plot(
            x / 1e6,
            (anchored["intercept"] + anchored["k"] * x) / 1e6,
            "g-.",
            label=f"Mohr-Coulomb, anchored at sigma_c: c = {anchored['c'] / 1e6:.1f} MPa, phi = {anchored['phi_deg']:.1f} deg",
        )
    for fit, style, what in zip(range_fits, ("b:", "g:"), ("free", "anchored")):
        if fit and "error" not in fit:
            lo, hi = fit["range"]
            xr = np.linspace(lo, min(hi, x[-1]), 50)
            ax.plot(
                xr / 1e6,
                (fit["intercept"] + fit["k"] * xr) / 1e6,
                style,
                lw=1.2,
                label=f"{what}, {lo / 1e6:g}-{hi / 1e6:g} MPa: c = {fit['c'] / 1e6:.1f} MPa, "
                f"phi = {fit['phi_deg']:.1f} deg",
            )
    if hb and sigma_c:
        ax.plot(
            x / 1e6,
            hoek_brown_sigma1(x, sigma_c, hb["hb_m"]) / 1e6,
            "r--",
            label=f"Hoek-Brown m = {hb['hb_m']:.1f}, sigma_c = {sigma_c / 1e6:.1f} MPa",
        )
    ax.set_xlabel(r"$\sigma_3$ [MPa]")
    ax.set_ylabel(r"$\sigma_1$ at peak [MPa]")
    ax.legend(fontsize=7 if anchored or any(range_fits) else 8)
    ax.set_title(title or "strength envelope", fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=150)
    plt.close(fig)


def plot_calibration(folder, history, names, scales, targets):
    """A calibration's pictures in `folder`: convergence.png (the misfit of each evaluation and the best so far)
    and scatter.png (each target against each free parameter, the target as a line).  history: the evaluations
    (dicts with misfit, params, measured); names: the free parameters; scales: name -> 'log' | 'linear';
    targets: target -> (value, (display factor, unit))."""
    import math

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    m = [h["misfit"] for h in history]
    best = [min(m[: i + 1]) for i in range(len(m))]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.semilogy(
        range(1, len(m) + 1), [x if math.isfinite(x) else float("nan") for x in m], ".", color="0.6", label="evaluation"
    )
    ax.semilogy(range(1, len(m) + 1), best, "-", color="C3", label="best so far")
    ax.set(xlabel="evaluations", ylabel="misfit", title="convergence")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "convergence.png"), dpi=110)
    plt.close(fig)
    keys = list(targets)
    fig, axes = plt.subplots(len(keys), len(names), figsize=(2.2 * len(names) + 1, 1.9 * len(keys) + 1), squeeze=False)
    for j, k in enumerate(names):
        for i, t in enumerate(keys):
            value, (factor, unit) = targets[t]
            pts = [(h["params"][k], h["measured"][t]) for h in history if h["measured"][t] is not None]
            ax = axes[i][j]
            if pts:
                ax.plot([p[0] for p in pts], [p[1] * factor for p in pts], ".", ms=3)
            ax.axhline(value * factor, color="C3", lw=0.8)
            if scales[k] == "log":
                ax.set_xscale("log")
                ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
            ax.xaxis.set_major_locator(
                matplotlib.ticker.MaxNLocator(3) if scales[k] != "log" else matplotlib.ticker.LogLocator(numticks=3)
            )
            ax.tick_params(labelsize=6)
            if i == len(keys) - 1:
                ax.set_xlabel(k, fontsize=8)
            if j == 0:
                ax.set_ylabel(f"{t} {unit}", fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "scatter.png"), dpi=100)
    plt.close(fig)
