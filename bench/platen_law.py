# SPDX-License-Identifier: GPL-2.0-or-later
"""The Brazilian test with both laws of the platen contacts (docs/studies/brazilian-platens.md, "The law of the
platen contacts"): the campaign of scripts/tables/brazilian-platen-law.txt against the direct-tension strengths of
the same sets and seeds in bench/reference (the default rate's and the quasi-static bracket), and the crack patterns
of seed 1 side by side.

    python3 bench/platen_law.py [runs/platen]      # plain python3 with numpy and matplotlib

A case is <folder>/<platen law>/<model>-<law>/s<seed>/brazilian.json (a missing one reads "-").  Writes
docs/studies/brazilian-platens.json (every case and the means over the seeds) and docs/img/brazilian-platen-law.png
(the seed-1 patterns: a row per platen law, a column per set) and prints the page's tables."""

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


sys.path.insert(0, os.path.join(ROOT, "bench"))
import reference  # noqa: E402  (bench/reference.py)


def _case(test, model, law, seed):
    with open(os.path.join(ROOT, "bench", "reference", f"{test}-{model}-{law}-s{seed}.json")) as f:
        return json.load(f)


def direct(model, law, seed):
    """(sigma_t,dir by today's default control, (low, high) of its quasi-static bracket) [Pa] from bench/reference."""
    c = _case("tension", model, law, seed)
    return reference.default_run(c)["strength"], reference.interval(c["bracket"])


def brazilian_reference(model, law, seed):
    """sigma_t,ind of the frictional default-control run of bench/reference [Pa] (a frictional case of the campaign
    reproduces it to the last bit)."""
    return reference.default_run(_case("brazilian", model, law, seed))["strength"]


def case(folder, platen, model, law, seed):
    """The figures of one Brazilian run, or None if it has not run."""
    path = os.path.join(folder, platen, f"{model}-{law}", f"s{seed}", "brazilian.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        d = json.load(f)
    if d.get("not_a_strength"):
        return None
    return {
        "sigma_t_ind": d["tensile_strength_indirect"],
        "steps": d["steps"],
        "wall_time_s": d["wall_time_s"],
        "cracks_at_peak": d["cracks_at_peak"],
        "platen_cracks_at_peak": d["platen_cracks_at_peak"],
        "platen_cracks": d["platen_cracks"],
        "crack_start": d["crack_start"],
    }


def mean_std(xs):
    xs = [x for x in xs if x is not None]
    if not xs:
        return None
    return [statistics.mean(xs), statistics.stdev(xs) if len(xs) > 1 else 0.0, len(xs)]


def collect(folder):
    """{cases: {'<platen law>/<set>/s<seed>': figures}, sets: {'<platen law>/<set>': over the seeds}, pairs}: a
    frictional case not run takes its strength from bench/reference (`from_reference`)."""
    out = {"cases": {}, "sets": {}, "pairs": {}}
    for model, law in SETS:
        name = f"{model}-{law}"
        rows = {platen: {} for platen in PLATEN_LAWS}
        for s in SEEDS:
            d, (lo, hi) = direct(model, law, s)
            for platen in PLATEN_LAWS:
                c = case(folder, platen, model, law, s)
                if c is None and platen == "frictional":
                    c = {"sigma_t_ind": brazilian_reference(model, law, s), "from_reference": True}
                if c is None:
                    continue
                c.update(sigma_t_dir=d, sigma_t_dir_bracket=[lo, hi], ratio=c["sigma_t_ind"] / d)
                rows[platen][s] = c
                out["cases"][f"{platen}/{name}/s{s}"] = c
            f, m = rows["frictional"].get(s), rows["material"].get(s)
            if f and m:
                out["pairs"][f"{name}/s{s}"] = m["sigma_t_ind"] / f["sigma_t_ind"] - 1
        for platen in PLATEN_LAWS:
            r = rows[platen]
            out["sets"][f"{platen}/{name}"] = {
                "sigma_t_ind": mean_std([c["sigma_t_ind"] for c in r.values()]),
                "ratio": mean_std([c["ratio"] for c in r.values()]),
                "seeds": sorted(r),
                "below_direct": [k for k, c in r.items() if c["sigma_t_ind"] < c["sigma_t_dir"]],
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
            path = os.path.join(folder, platen, f"{model}-{law}", "s1", "brazilian_pattern.png")  # seed 1
            if os.path.exists(path):
                ax.imshow(mpimg.imread(path))
            ax.set_title(f"{platen} platens: {model}, {law}", fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=85)
    plt.close(fig)


def mpa(ms):
    return "-" if ms is None else f"{ms[0] / 1e6:.2f} ± {ms[1] / 1e6:.2f} ({ms[2]})"


def _start(c):
    if c is None:
        return "-"
    if c.get("from_reference"):
        return "(not run)"
    s = c["crack_start"]
    return f"{s['where']} {s['depth']:.2f}, {s['depth_at_peak']:.2f}"


def page_tables(data):
    """The page's two tables: per set (over the seeds) and per case (paired by seed)."""
    lines = [
        "| set | platen law | σ_t,ind [MPa] | σ_t,ind / σ_t,dir | σ_t,ind < σ_t,dir |",
        "|---|---|---|---|---|",
    ]
    for model, law in SETS:
        for platen in PLATEN_LAWS:
            s = data["sets"][f"{platen}/{model}-{law}"]
            r = s["ratio"]
            ratio = "-" if r is None else f"{r[0]:.3f} ± {r[1]:.3f}"
            lines.append(
                f"| {model}, {law} | {platen} | {mpa(s['sigma_t_ind'])} | {ratio} | "
                f"{len(s['below_direct'])} of {len(s['seeds'])} seeds |"
            )
    lines += [
        "",
        "| set | seed | σ_t,dir [MPa] (bracket) | frictional: σ_t,ind [MPa] (ratio) | material: σ_t,ind [MPa] (ratio) | "
        "change | start, frictional: where, depth of the first 10, by the peak | start, material |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for model, law in SETS:
        for seed in SEEDS:
            f = data["cases"].get(f"frictional/{model}-{law}/s{seed}")
            m = data["cases"].get(f"material/{model}-{law}/s{seed}")
            d, (lo, hi) = direct(model, law, seed)
            cell = lambda c: "-" if c is None else f"{c['sigma_t_ind'] / 1e6:.3f} ({c['ratio']:.3f})"
            pair = data["pairs"].get(f"{model}-{law}/s{seed}")
            change = "-" if pair is None else f"{100 * pair:+.2f} %"
            lines.append(
                f"| {model}, {law} | {seed} | {d / 1e6:.2f} ({lo / 1e6:.2f}–{hi / 1e6:.2f}) | {cell(f)} | {cell(m)} | "
                f"{change} | {_start(f)} | {_start(m)} |"
            )
    return "\n".join(lines)


def journal(folder):
    """{jobs, ok, wall_s, cpu_s}: the campaign's journal (vgcm.jobs) in `folder`, summed over its jobs."""
    path = os.path.join(folder, "journal.jsonl")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        recs = [json.loads(line) for line in f if line.strip()]
    return {
        "jobs": len(recs),
        "ok": sum(r["status"] == "ok" for r in recs),
        "wall_s": sum(r["wall_time_s"] for r in recs),
        "cpu_s": sum(r["results"].get("cpu_time_s", 0) for r in recs if r["status"] == "ok"),
    }


def main(argv):
    folder = argv[1] if len(argv) > 1 else os.path.join(ROOT, "runs", "platen")
    data = collect(folder)
    data["campaign"] = journal(folder)
    os.makedirs(os.path.dirname(OUT_JSON), exist_ok=True)
    with open(OUT_JSON, "w") as f:
        json.dump(data, f, indent=1, sort_keys=True)
        f.write("\n")
    montage(folder, OUT_PNG)
    print(page_tables(data))
    j = data["campaign"]
    if j:
        print(
            f"\njournal: {j['ok']} of {j['jobs']} jobs ok, {j['wall_s'] / 60:.1f} min of job wall time, "
            f"{j['cpu_s'] / 60:.1f} min of job CPU time"
        )
    print(f"wrote {OUT_JSON} and {OUT_PNG}")


if __name__ == "__main__":
    main(sys.argv)
