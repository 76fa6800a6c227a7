# SPDX-License-Identifier: GPL-2.0-or-later
"""The Brazilian test with both laws of the platen contacts (docs/studies/brazilian-platens.md, "The law of the
platen contacts"): the campaign of scripts/tables/brazilian-platen-law.txt against the direct-tension strengths of
the same sets and seeds in bench/reference (the default rate's and the quasi-static bracket), and the crack patterns
of seed 1 side by side.

    python3 bench/platen_law.py [runs/platen]      # plain python3 with numpy and matplotlib

A case is <folder>/<platen law>/<model>-<law>/s<seed>/brazilian.json (a missing one reads "-").  Writes
docs/studies/brazilian-platens.json (every case and the means over the seeds) and docs/img/brazilian-platen-law.png
(the seed-1 patterns: a row per platen law, a column per set) and prints the page's tables."""

import glob
import json
import os
import statistics
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SETS = [("flexible", "brittle"), ("rigid", "brittle"), ("flexible", "bilinear"), ("rigid", "bilinear")]
PLATEN_LAWS = ("frictional", "material")
SEEDS = (1, 2, 3)
OUT_JSON = os.path.join(ROOT, "docs", "studies", "brazilian-platens.json")
OUT_PNG = os.path.join(ROOT, "docs", "img", "brazilian-platen-law.png")


def direct(model, law, seed):
    """(sigma_t,dir at the default rate, (lower, upper) of its quasi-static bracket) [Pa] from bench/reference."""
    path = sorted(glob.glob(os.path.join(ROOT, "bench", "reference", f"tension-{model}-{law}-s{seed}*.json")))[0]
    with open(path) as f:
        d = json.load(f)
    default = next(r["strength"] for r in d["runs"] if r["rate_label"] == "1/64" and r["status"] == "ok")
    return default, (d["bracket"]["lower"], d["bracket"]["upper"])


def case(folder, platen, model, law, seed):
    """The figures of one Brazilian run, or None if it has not run."""
    path = os.path.join(folder, platen, f"{model}-{law}", f"s{seed}", "brazilian.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        d = json.load(f)
    if d.get("not_a_strength"):
        return None
    start = d["crack_start"]
    return {
        "sigma_t_ind": d["tensile_strength_indirect"],
        "steps": d["steps"],
        "wall_time_s": d["wall_time_s"],
        "cracks_at_peak": d["cracks_at_peak"],
        "platen_cracks_at_peak": d["platen_cracks_at_peak"],
        "platen_cracks": d["platen_cracks"],
        "crack_start": start,
        "pattern": os.path.join(os.path.dirname(path), "brazilian_pattern.png"),
    }


def mean_std(xs):
    xs = [x for x in xs if x is not None]
    if not xs:
        return None
    return (statistics.mean(xs), statistics.stdev(xs) if len(xs) > 1 else 0.0, len(xs))


def collect(folder):
    out = {"cases": {}, "sets": {}}
    for model, law in SETS:
        name = f"{model}-{law}"
        dirs = {s: direct(model, law, s) for s in SEEDS}
        for platen in PLATEN_LAWS:
            rows = {}
            for s in SEEDS:
                c = case(folder, platen, model, law, s)
                if c is None:
                    continue
                d, (lo, hi) = dirs[s]
                c.update(
                    sigma_t_dir=d,
                    sigma_t_dir_bracket=[lo, hi],
                    ratio=c["sigma_t_ind"] / d,
                    ratio_vs_bracket=c["sigma_t_ind"] / (0.5 * (lo + hi)),
                )
                rows[s] = c
                out["cases"][f"{platen}/{name}/s{s}"] = {k: v for k, v in c.items() if k != "pattern"}
            out["sets"][f"{platen}/{name}"] = {
                "sigma_t_ind": mean_std([r["sigma_t_ind"] for r in rows.values()]),
                "ratio": mean_std([r["ratio"] for r in rows.values()]),
                "seeds": sorted(rows),
                "below_direct": [s for s, r in rows.items() if r["sigma_t_ind"] < r["sigma_t_dir"]],
                "starts": {s: r["crack_start"]["where"] for s, r in rows.items()},
            }
    return out


def montage(folder, png):
    """The seed-1 crack patterns: a row per platen law, a column per set."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 4, figsize=(12, 6.4))
    for i, platen in enumerate(PLATEN_LAWS):
        for j, (model, law) in enumerate(SETS):
            ax = axes[i][j]
            ax.set_axis_off()
            path = os.path.join(folder, platen, f"{model}-{law}", "s1", "brazilian_pattern.png")
            if os.path.exists(path):
                ax.imshow(mpimg.imread(path))
            ax.set_title(f"{platen} platens: {model}, {law}", fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    plt.close(fig)


def mpa(ms):
    return "-" if ms is None else f"{ms[0] / 1e6:.2f} ± {ms[1] / 1e6:.2f} ({ms[2]})"


def page_tables(data):
    lines = [
        "| set | platen law | σ_t,ind [MPa] | σ_t,ind / σ_t,dir | seeds with σ_t,ind < σ_t,dir | crack starts (s1, s2, s3) |",
        "|---|---|---|---|---|---|",
    ]
    for model, law in SETS:
        for platen in PLATEN_LAWS:
            s = data["sets"][f"{platen}/{model}-{law}"]
            r = s["ratio"]
            ratio = "-" if r is None else f"{r[0]:.3f} ± {r[1]:.3f}"
            starts = ", ".join(s["starts"].get(k, "-") for k in SEEDS)
            lines.append(
                f"| {model}, {law} | {platen} | {mpa(s['sigma_t_ind'])} | {ratio} | "
                f"{len(s['below_direct'])} of {len(s['seeds'])} | {starts} |"
            )
    lines += [
        "",
        "| case | σ_t,ind [MPa] | σ_t,dir [MPa] (bracket) | ratio | cracks at the peak (platen) | "
        "depth: first 10, all by the peak | steps | wall [s] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for k, c in data["cases"].items():
        lo, hi = c["sigma_t_dir_bracket"]
        n = c["cracks_at_peak"]["tensile"] + c["cracks_at_peak"]["shear"]
        lines.append(
            f"| {k} | {c['sigma_t_ind'] / 1e6:.3f} | {c['sigma_t_dir'] / 1e6:.2f} ({lo / 1e6:.2f}–{hi / 1e6:.2f}) | "
            f"{c['ratio']:.3f} | {n} ({c['platen_cracks_at_peak']}) | {c['crack_start']['depth']:.2f} "
            f"({c['crack_start']['where']}), {c['crack_start']['depth_at_peak']:.2f} | {c['steps']} | "
            f"{c['wall_time_s']:.0f} |"
        )
    return "\n".join(lines)


def main(argv):
    folder = argv[1] if len(argv) > 1 else os.path.join(ROOT, "runs", "platen")
    data = collect(folder)
    os.makedirs(os.path.dirname(OUT_JSON), exist_ok=True)
    with open(OUT_JSON, "w") as f:
        json.dump(data, f, indent=1, sort_keys=True)
        f.write("\n")
    montage(folder, OUT_PNG)
    print(page_tables(data))
    print(f"wrote {OUT_JSON} and {OUT_PNG}")


if __name__ == "__main__":
    main(sys.argv)
