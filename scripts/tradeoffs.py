# SPDX-License-Identifier: GPL-2.0-or-later
"""The speed/accuracy trade-offs, measured: one-knob-at-a-time yade-batch tables and docs/tradeoffs.md from their results.

    python3 scripts/tradeoffs.py runs/tradeoffs-reduced docs/tradeoffs.md [--table scripts/tables/tradeoffs-reduced.txt]
    python3 scripts/tradeoffs.py --tables      # rewrite scripts/tables/tradeoffs.txt and tradeoffs-reduced.txt

Plain python3, standard library only (no YADE, no numpy).
The knobs, their values and the two baselines are defined here (SETUPS, KNOBS); the tables are made
from them.  Each OUT folder (<knob>-<value>-s<seed>, baseline-s<seed>) holds uniaxial.json and
brazilian.json; a run's knob is found from its `params` (the knob parameters that differ from the
baseline's), not from the folder name."""
import glob
import json
import math
import os
import statistics
import sys
from datetime import datetime, timezone

SOURCE_RATE = 6.25e-7            # = vgcm.protocols.SOURCE_RATE (m per step; the source's rate)
RATE = SOURCE_RATE / 64          # = vgcm.protocols.RATE, the library default
SEEDS = (1, 2, 3)
TESTS = ("uniaxial", "brazilian")
QUANTITIES = (  # (key, test, label, scale, decimals)
    ("E", "uniaxial", "E [GPa]", 1e9, 2),
    ("nu", "uniaxial", "ν", 1.0, 3),
    ("peak_stress", "uniaxial", "σ_c [MPa]", 1e6, 1),
    ("tensile_strength_indirect", "brazilian", "σ_t,ind [MPa]", 1e6, 2),
)
#: recommendation profiles: (name, tolerance on the largest |change| of E, nu, sigma_c, sigma_t,ind vs the reference [%])
PROFILES = (("quick screening", 15.0), ("calibration", 5.0), ("publication", 2.0))

BASE = dict(model="flexible", points=3, dmin=0.002, dmax=0.004, mass_scaling=True, damping=0.7, flexible_band=None)
SETUPS = {
    "full": dict(table="scripts/tables/tradeoffs.txt", out="runs/tradeoffs",
                 base=dict(BASE, rate=RATE, width=0.08, height=0.16, diameter=0.08),
                 rates=(SOURCE_RATE / 16, SOURCE_RATE / 64, SOURCE_RATE / 128, SOURCE_RATE / 256)),  # 1/256: near the quasi-static sigma_c (docs/protocols.md)
    "reduced": dict(table="scripts/tables/tradeoffs-reduced.txt", out="runs/tradeoffs-reduced",
                    base=dict(BASE, rate=4 * RATE, width=0.04, height=0.08, diameter=0.04),
                    rates=(SOURCE_RATE / 4, SOURCE_RATE / 16, SOURCE_RATE / 64, SOURCE_RATE / 256)),
}
#: knob -> (parameters it sets, its values (None: the setup's rates), the accuracy reference of the recommendations)
#: reference: a value of the knob, 'baseline', or 'slowest-rate' (the baseline at the slowest rate of the table:
#: the best estimate of the quasi-static answer, for the knobs of the time integration)
KNOBS = {
    "model": (("model",), [("pcm-rigid",), ("rigid",), ("flexible",), ("pcm-flexible",)], ("flexible",)),
    "points": (("points",), [(1,), (2,), (3,), (5,)], (5,)),
    "grain": (("dmin", "dmax"), [(0.0015, 0.003), (0.002, 0.004), (0.003, 0.006)], "baseline"),
    "rate": (("rate",), None, "slowest-rate"),
    "mass_scaling": (("mass_scaling",), [(True,), (False,)], "slowest-rate"),
    "damping": (("damping",), [(0.3,), (0.5,), (0.7,), (0.9,)], "slowest-rate"),
    "flexible_band": (("flexible_band",), [(None,), (0.3,)], (None,)),
}
KNOB_TITLES = {"model": "Model", "points": "Lobatto points per edge", "grain": "Grain size (D_max/D_min = 2)",
               "rate": "Loading rate", "mass_scaling": "Mass scaling", "damping": "Local damping α",
               "flexible_band": "Flexible cells only in a central band (mixed scene)"}
KNOB_SHORT = {"model": "model", "points": "points", "grain": "D_min–D_max", "rate": "rate", "mass_scaling": "mass scaling",
              "damping": "α", "flexible_band": "flexible cells"}
#: the time-integration knobs: every measured run of them is a full setting (rate, alpha, mass scaling) with an error
#: against the same reference (the slowest rate), so they are recommended jointly, as one setting
TIME_KNOBS = ("rate", "damping", "mass_scaling")
KNOB_KEYS = sorted({k for keys, _, _ in KNOBS.values() for k in keys})
#: parameters that must equal the baseline's in every run of a batch (else the run is not one-knob)
FIXED_KEYS = ("law", "width", "height", "diameter", "porosity", "modulus_range", "ramp_steps", "peak_drop", "stop_fraction",
              "post_peak_strain", "max_strain", "sample_every")
COLUMNS = ("model", "points", "dmin", "dmax", "rate", "mass_scaling", "damping", "flexible_band", "width", "height",
           "diameter", "seed", "plots", "vtk")


def knob_values(knob, setup):
    keys, values, _ = KNOBS[knob]
    return [(r,) for r in SETUPS[setup]["rates"]] if values is None else values


def fraction(x):
    """'1/16' for SOURCE_RATE / 16."""
    q = SOURCE_RATE / x
    return f"1/{q:g}" if q >= 1 else f"{1 / q:g}"


def label(knob, value):
    """A human label of a knob value (a tuple of its parameters)."""
    v = value[0]
    if knob == "grain":
        return f"{value[0] * 1e3:g}–{value[1] * 1e3:g} mm"
    if knob == "rate":
        return f"{fraction(v)} × source ({v:.4g} m/step)"
    if knob == "mass_scaling":
        return "on (Gershgorin, Δt = 1)" if v else "off (real masses)"
    if knob == "flexible_band":
        return "everywhere (None)" if v is None else f"band {v:g} × height"
    return str(v)


def slug(knob, value):
    """The OUT folder stem of a knob value: no '/', no spaces."""
    v = value[0]
    if knob == "grain":
        return f"grain-{value[0] * 1e3:g}-{value[1] * 1e3:g}mm"
    if knob == "rate":
        return f"rate-1in{SOURCE_RATE / v:g}"
    if knob == "mass_scaling":
        return "mass-scaled" if v else "mass-real"
    if knob == "flexible_band":
        return "band-all" if v is None else f"band-{v:g}"
    return f"{knob}-{v}"


def table_lines(setup):
    """The (params, OUT) of every run of a setup: the baseline once per seed, then each non-baseline knob value."""
    s = SETUPS[setup]
    base = s["base"]
    base = dict(base, plots=False, vtk=False)          # no PNG/VTK output: not part of the measured run time
    jobs = []
    for seed in SEEDS:
        jobs.append((dict(base, seed=seed), f"{s['out']}/baseline-s{seed}"))
    for knob, (keys, _, _) in KNOBS.items():
        for value in knob_values(knob, setup):
            p = dict(base, **dict(zip(keys, value)))
            if all(_same(p[k], base[k]) for k in keys):
                continue                                  # the baseline
            for seed in SEEDS:
                jobs.append((dict(p, seed=seed), f"{s['out']}/{slug(knob, value)}-s{seed}"))
    return jobs


def _cost(p, test):
    """A rough relative cost of a run (cells x steps, flexible cells 2x a rigid one) to order the table."""
    area = p["width"] * p["height"] if test == "uniaxial" else math.pi * p["diameter"] ** 2 / 4
    cells = area / ((p["dmin"] + p["dmax"]) / 2) ** 2
    length = p["height"] * 0.008 if test == "uniaxial" else p["diameter"] * 0.004
    flex = 2.0 if p["model"] in ("flexible", "pcm-flexible") else 1.0
    return cells * flex * length / p["rate"] * (1 + 0.15 * (p["points"] - 3) * (p["model"] in ("flexible", "rigid")))


def table_text(setup):
    """The yade-batch table of a setup (SETUPS), as text."""
    s = SETUPS[setup]
    rows = [(test, p, out) for p, out in table_lines(setup) for test in TESTS]
    rows.sort(key=lambda r: -_cost(r[1], r[0]))        # the longest jobs first: the batch ends sooner on 2 cores
    b = s["base"]
    head = [
        "# SPDX-License-Identifier: GPL-2.0-or-later",
        f"# The speed/accuracy trade-offs ({setup} specimens): one knob at a time from the baseline, seeds "
        f"{' '.join(map(str, SEEDS))}, uniaxial and Brazilian.",
        "# Generated by `python3 scripts/tradeoffs.py --tables` (edit SETUPS/KNOBS there, not this file).",
        f"# Baseline: flexible, brittle, 3 points, D 2-4 mm, damping 0.7, mass scaling, rate {fraction(b['rate'])} of the "
        f"source's ({b['rate']:g} m/step), {b['width'] * 1e3:g} x {b['height'] * 1e3:g} mm, disc D {b['diameter'] * 1e3:g} mm.",
        f"#   build/bin/yade-batch -j 2 {s['table']}          (from the repository root)",
        f"#   python3 scripts/tradeoffs.py {s['out']} docs/tradeoffs.md --table {s['table']}",
        "!SCRIPT " + " ".join(COLUMNS) + " OUT",
    ]
    lines = [f"scripts/{test}.py " + " ".join(repr(p[c]) for c in COLUMNS) + f" {out!r}" for test, p, out in rows]
    return "\n".join(head + _align(lines)) + "\n"


def write_table(setup):
    """Write the table of a setup to its file (relative to the repository root); returns (path, lines)."""
    text = table_text(setup)
    with open(SETUPS[setup]["table"], "w") as f:
        f.write(text)
    return SETUPS[setup]["table"], sum(1 for ln in text.splitlines() if ln.startswith("scripts/"))


def _align(lines):
    cols = [ln.split(" ") for ln in lines]
    w = [max(len(c[i]) for c in cols) for i in range(len(cols[0]))]
    return [" ".join(c[i].ljust(w[i]) for i in range(len(c))).rstrip() for c in cols]


# ---------------------------------------------------------------- results


def _same(a, b):
    """Parameter equality: lists/tuples elementwise, numbers to 1e-9 relative, booleans only to booleans."""
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=0.0)
    return a == b


def load(folder):
    """The runs under folder/*/: a list of dicts (test, params, the JSON, its folder and file time)."""
    runs = []
    for path in sorted(glob.glob(os.path.join(folder, "*", "*.json"))):
        test = os.path.splitext(os.path.basename(path))[0]
        if test not in TESTS:
            continue
        with open(path) as f:
            d = json.load(f)
        if d.get("test") != test or "params" not in d:
            continue
        d["_folder"] = os.path.basename(os.path.dirname(path))
        d["_mtime"] = os.path.getmtime(path)
        runs.append(d)
    return runs


def classify(runs):
    """Sort runs into (knob, value) groups.  Returns (baseline params, {(knob, value): [runs]}, unclassified).

    The baseline: the runs of folders named baseline-*.  A run whose knob parameters equal the baseline's
    belongs to the baseline (key ('baseline', None)); one that differs in the parameters of exactly one
    knob to that knob's value; anything else (or a fixed parameter that differs) is unclassified."""
    base = [d for d in runs if d["_folder"].startswith("baseline")]
    if not base:
        raise SystemExit("no baseline-* run found (the folders of the baseline are named baseline-s<seed>)")
    bp = base[0]["params"]
    groups, other = {}, []
    for d in runs:
        p = d["params"]
        if any(not _same(p.get(k), bp.get(k)) for k in FIXED_KEYS):
            other.append(d)
            continue
        diff = {k for k in KNOB_KEYS if not _same(p.get(k), bp.get(k))}
        if not diff:
            groups.setdefault(("baseline", None), []).append(d)
            continue
        hits = [kn for kn, (keys, _, _) in KNOBS.items() if diff <= set(keys)]
        if len(hits) != 1:
            other.append(d)
            continue
        keys = KNOBS[hits[0]][0]
        groups.setdefault((hits[0], tuple(p[k] for k in keys)), []).append(d)
    return bp, groups, other


def run_time(d):
    """Seconds of a run without generating (or loading) its specimen: scene, loading, output files.
    CPU seconds (cpu_time_s - specimen_cpu_s) when the JSON has them, else wall seconds."""
    if d.get("cpu_time_s") is not None:
        return d["cpu_time_s"] - d.get("specimen_cpu_s", 0.0)
    return d["wall_time_s"] - d.get("specimen_time_s", 0.0)


def wall_only(runs):
    """Whether some of the runs have no CPU time (older JSON): their run time is wall time."""
    return any(d.get("cpu_time_s") is None for d in runs)


def stats(values):
    """(mean, sample standard deviation (ddof 1; None for one value), n) of the non-missing values."""
    v = [float(x) for x in values if x is not None]
    if not v:
        return None, None, 0
    return statistics.fmean(v), (statistics.stdev(v) if len(v) > 1 else None), len(v)


def group_stats(runs):
    """Per test: n, cells, steps, run time; per quantity: (mean, std, n)."""
    out = {}
    for test in TESTS:
        rs = [d for d in runs if d["test"] == test]
        out[test] = {"n": len(rs), "seeds": sorted(d["params"]["seed"] for d in rs),
                     "time": stats([run_time(d) for d in rs]), "wall": wall_only(rs), "steps": stats([d["steps"] for d in rs]),
                     "cells": stats([d["cells"] for d in rs]),
                     "flexible_cells": stats([d.get("flexible_cells") for d in rs])}
    for key, test, *_ in QUANTITIES:
        out[key] = stats([d.get(key) for d in runs if d["test"] == test])
    return out


def change(s, ref):
    """Relative change [%] of mean s vs mean ref, and whether it exceeds twice the standard error of the
    difference (both with >= 2 seeds), i.e. is resolved by the seeds."""
    (m, sd, n), (m0, sd0, n0) = s, ref
    if m is None or m0 is None or m0 == 0:
        return None, False
    pct = 100.0 * (m - m0) / abs(m0)
    resolved = sd is not None and sd0 is not None and abs(m - m0) > 2 * math.sqrt(sd ** 2 / n + sd0 ** 2 / n0)
    return pct, resolved


def cost(s):
    """Summed mean run time of the uniaxial and the Brazilian test (None if either is missing)."""
    t = [s[test]["time"][0] for test in TESTS]
    return None if any(x is None for x in t) else sum(t)


def error(s, ref):
    """Largest |change| [%] of E, nu, sigma_c, sigma_t,ind vs ref (over the measured ones)."""
    ch = [change(s[k], ref[k])[0] for k, *_ in QUANTITIES]
    ch = [abs(c) for c in ch if c is not None]
    return max(ch) if ch else None


class Analysis:
    """Everything the document needs, from the runs of one batch folder."""

    def __init__(self, runs, setup=None):
        self.runs = runs
        self.bp, groups, self.other = classify(runs)
        self.setup = setup or self._setup()
        self.base = group_stats(groups.get(("baseline", None), []))
        self.knobs = {}
        for knob, (keys, _, _) in KNOBS.items():
            bval = tuple(self.bp[k] for k in keys)
            values = list(knob_values(knob, self.setup)) if self.setup else []
            for v in [v for (kn, v) in groups if kn == knob]:
                if not any(_same(list(v), list(w)) for w in values):
                    values.append(v)
            if not any(_same(list(bval), list(w)) for w in values):
                values.append(bval)
            rows = []
            for v in values:
                is_base = _same(list(v), list(bval))
                rs = groups.get(("baseline", None), []) if is_base else next(
                    (g for (kn, w), g in groups.items() if kn == knob and _same(list(w), list(v))), [])
                rows.append({"value": v, "baseline": is_base, "stats": group_stats(rs), "runs": rs})
            if knob == "rate":
                rows.sort(key=lambda r: -r["value"][0])
            self.knobs[knob] = rows

    def _setup(self):
        for name, s in SETUPS.items():
            if all(_same(self.bp.get(k), v) for k, v in s["base"].items()):
                return name
        return None

    def reference(self, knob):
        """(label, stats) of the accuracy reference of a knob's recommendations."""
        ref = KNOBS[knob][2]
        if ref == "baseline":
            return "the baseline", self.base
        if ref == "slowest-rate":
            rows = [r for r in self.knobs["rate"] if r["stats"]["uniaxial"]["n"] or r["stats"]["brazilian"]["n"]]
            if not rows:
                return "the baseline", self.base
            r = min(rows, key=lambda r: r["value"][0])
            return f"the slowest rate ({fraction(r['value'][0])})", r["stats"]
        r = next((r for r in self.knobs[knob] if _same(list(r["value"]), list(ref)) and r["stats"]["uniaxial"]["n"]), None)
        return (label(knob, ref), r["stats"]) if r else (f"the baseline ({label(knob, ref)} not measured)", self.base)

    def pick(self, knob, tol):
        """The value a profile with tolerance tol [%] should use: the cheapest measured value whose largest
        change vs the reference is within tol (among values within 10 % of that cost, the most accurate);
        if none is within tol, the most accurate one.  Returns (row, error, cost ratio, within tol)."""
        return self._pick(self.knobs[knob], self.reference(knob)[1], tol)

    def pick_time(self, tol):
        """The joint pick of the time-integration knobs (TIME_KNOBS): among all their measured settings
        (each run is a rate, an alpha and a mass scaling), as `pick`, against the slowest rate.
        Returns (row, error, cost ratio, within tol); row['setting'] = {'rate': .., 'damping': .., 'mass_scaling': ..}."""
        rows, seen = [], False
        for knob in TIME_KNOBS:
            for r in self.knobs[knob]:
                if r["baseline"] and seen:
                    continue
                seen |= r["baseline"]
                rows.append(dict(r, setting={k: (r["value"][0] if k == knob else self.bp[k]) for k in TIME_KNOBS}))
        return self._pick(rows, self.reference("rate")[1], tol)

    def _pick(self, rows, ref, tol):
        base_cost = cost(self.base)
        cand = []
        for r in rows:
            e, c = error(r["stats"], ref), cost(r["stats"])
            if e is None or c is None:
                continue
            cand.append((r, e, c / base_cost if base_cost else None, c))
        if not cand:
            return None
        ok = [x for x in cand if x[1] <= tol]
        if not ok:
            r, e, ratio, _ = min(cand, key=lambda x: x[1])
            return r, e, ratio, False
        cheapest = min(x[3] for x in ok)
        r, e, ratio, _ = min((x for x in ok if x[3] <= 1.1 * cheapest), key=lambda x: x[1])
        return r, e, ratio, True


# ---------------------------------------------------------------- the document


def fmt_stat(s, scale, dec):
    m, sd, n = s
    if m is None:
        return "—"
    text = f"{m / scale:.{dec}f}"
    return text + (f" ± {sd / scale:.{dec}f}" if sd is not None else " (1 seed)")


def fmt_change(pct, resolved):
    if pct is None:
        return ""
    return f" ({pct:+.1f} %{'†' if resolved else ''})"


def knob_table(a, knob):
    head = ("| value | seeds (U/B) | cells (U/B) | steps U | run time U [s] | run time B [s] | time × baseline | "
            + " | ".join(q[2] for q in QUANTITIES) + " |")
    rows = [head, "|" + "---|" * (7 + len(QUANTITIES))]
    base_cost = cost(a.base)
    for r in a.knobs[knob]:
        s = r["stats"]
        u, b = s["uniaxial"], s["brazilian"]
        name = label(knob, r["value"]) + (" **(baseline)**" if r["baseline"] else "")
        if u["n"] == 0 and b["n"] == 0:
            rows.append(f"| {name} | **missing** (not run or not finished) |" + " |" * (6 + len(QUANTITIES)))
            continue
        seeds = f"{u['n']}/{b['n']}" + (" **incomplete**" if u["n"] < len(SEEDS) or b["n"] < len(SEEDS) else "")
        cells = "/".join(f"{x['cells'][0]:.0f}" if x["cells"][0] is not None else "—" for x in (u, b))
        if knob == "flexible_band" and not r["baseline"] and u["flexible_cells"][0] is not None:
            cells += " (flex. " + "/".join(f"{x['flexible_cells'][0]:.0f}" if x["flexible_cells"][0] is not None else "—"
                                         for x in (u, b)) + ")"
        steps = f"{u['steps'][0]:.0f}" if u["steps"][0] is not None else "—"
        t = [f"{x['time'][0]:.1f}" + (" ʷ" if x["wall"] else "") if x["time"][0] is not None else "—" for x in (u, b)]
        c = cost(s)
        ratio = f"{c / base_cost:.2f}" if c is not None and base_cost else "—"
        q = []
        for key, _, _, scale, dec in QUANTITIES:
            q.append(fmt_stat(s[key], scale, dec) + ("" if r["baseline"] else fmt_change(*change(s[key], a.base[key]))))
        rows.append(f"| {name} | {seeds} | {cells} | {steps} | {t[0]} | {t[1]} | {ratio} | " + " | ".join(q) + " |")
    return "\n".join(rows)


def time_label(setting):
    return (f"rate {fraction(setting['rate'])}, α = {setting['damping']:g}, mass scaling "
            f"{'on' if setting['mass_scaling'] else 'off'}")


def recommendations(a):
    """The picks of each profile, per knob (the time-integration knobs jointly) and as one combined table,
    as markdown, from the measured figures.  Returns (per-knob table, combined table, picks)."""
    lines = ["| knob | reference | " + " | ".join(f"{name} (≤ {tol:g} %)" for name, tol in PROFILES) + " |",
             "|---|---|" + "---|" * len(PROFILES)]
    combo = {name: {} for name, _ in PROFILES}
    for knob in [k for k in KNOBS if k not in TIME_KNOBS] + ["time"]:
        ref_label = a.reference("rate" if knob == "time" else knob)[0]
        cells = []
        for name, tol in PROFILES:
            p = a.pick_time(tol) if knob == "time" else a.pick(knob, tol)
            if p is None:
                cells.append("— (no data)")
                continue
            r, e, ratio, ok = p
            combo[name][knob] = p
            txt = (time_label(r["setting"]) if knob == "time" else label(knob, r["value"])) + f": {e:.1f} %, {ratio:.2f}× time"
            cells.append(txt if ok else f"none within {tol:g} %; closest: {txt}")
        title = ("Time integration (rate, α, mass scaling: every measured setting of the three)" if knob == "time"
                 else KNOB_TITLES[knob])
        lines.append(f"| {title} | {ref_label} | " + " | ".join(cells) + " |")
    per_knob = "\n".join(lines)
    cols = ["model", "points", "grain", "rate", "damping", "mass_scaling", "flexible_band"]
    rows = ["| profile | " + " | ".join(KNOB_SHORT[k] for k in cols) + " | ≈ time × baseline | largest change vs reference |",
            "|---|" + "---|" * (len(cols) + 2)]
    flagged = False
    for name, tol in PROFILES:
        picks = combo[name]
        vals, ratio, worst = [], 1.0, 0.0
        for k in cols:
            key = "time" if k in TIME_KNOBS else k
            if key not in picks:
                vals.append("—")
                continue
            r, e, rt, ok = picks[key]
            if key == "time":
                v = r["setting"][k]
                vals.append((fraction(v) if k == "rate" else (("on" if v else "off") if k == "mass_scaling" else f"{v:g}"))
                            + ("" if ok else " (!)"))
            else:
                vals.append(label(k, r["value"]) + ("" if ok else " (!)"))
            flagged |= not ok
            if k not in TIME_KNOBS[1:]:
                ratio *= rt if rt else 1.0
                worst = max(worst, e)
        rows.append(f"| **{name}** | " + " | ".join(vals) + f" | {ratio:.2f} | {worst:.1f} % |")
    rows += ["", "≈ time: the product of the time ratios of the picks (the model/points/grain/band picks and the "
             "time-integration setting, each measured with the others at the baseline); largest change: the largest "
             "of their changes against their references — one knob at a time, so check a combined setting once."]
    if flagged:
        rows.append("(!) no measured value within the tolerance: the closest one.")
    return per_knob, "\n".join(rows), combo


def findings(a):
    """Sentences from the measured figures: what each knob buys and costs."""
    out = []
    base_cost = cost(a.base)
    for knob in KNOBS:
        rows = [r for r in a.knobs[knob] if not r["baseline"] and cost(r["stats"]) is not None]
        if not rows or not base_cost:
            continue
        parts = []
        for r in rows:
            s = r["stats"]
            ch = {k: change(s[k], a.base[k]) for k, *_ in QUANTITIES}
            big = max(((k, c) for k, c in ch.items() if c[0] is not None), key=lambda kc: abs(kc[1][0]), default=None)
            if big is None:
                continue
            qlabel = {q[0]: q[2].split(" [")[0] for q in QUANTITIES}[big[0]]
            parts.append(f"{label(knob, r['value'])}: {cost(s) / base_cost:.2f}× the time, largest change "
                         f"{qlabel} {big[1][0]:+.1f} %{' (resolved)' if big[1][1] else ' (within the seed scatter)'}")
        if parts:
            out.append(f"* **{KNOB_TITLES[knob]}** vs the baseline — " + "; ".join(parts) + ".")
    out += rate_findings(a)
    return "\n".join(out)


QLABEL = {q[0]: q[2].split(" [")[0] for q in QUANTITIES}


def rate_findings(a):
    """Sentences on the rate convergence: change between consecutive measured rates, and how far the
    baseline is from the slowest rate (the bias carried by every knob measured at the baseline rate)."""
    rows = [r for r in a.knobs["rate"] if r["stats"]["uniaxial"]["n"] and r["stats"]["brazilian"]["n"]]
    rows.sort(key=lambda r: -r["value"][0])
    out = []
    if len(rows) >= 2:
        steps = []
        for r0, r1 in zip(rows, rows[1:]):
            ch = ", ".join(f"{QLABEL[k]} {change(r1['stats'][k], r0['stats'][k])[0]:+.1f} %" for k in ("peak_stress",
                                                                                                 "tensile_strength_indirect"))
            steps.append(f"{fraction(r0['value'][0])} → {fraction(r1['value'][0])}: {ch}")
        out.append("* **Rate convergence** (between consecutive measured rates): " + "; ".join(steps) + ".")
        slow = rows[-1]
        if not any(r["baseline"] for r in [slow]):
            ch = ", ".join(f"{QLABEL[k]} {change(a.base[k], slow['stats'][k])[0]:+.1f} %" for k, *_ in QUANTITIES)
            out.append(f"* **The baseline's rate bias**: the baseline ({fraction(a.bp['rate'])}) against the slowest rate "
                       f"({fraction(slow['value'][0])}): {ch}.  Every other knob is measured at the baseline rate, so its "
                       "change of a rate-sensitive quantity includes its effect on this bias.")
    return out


def in_short(a):
    """A short paragraph of the main trade-offs, with the measured figures."""
    base_cost = cost(a.base)
    if not base_cost:
        return ""
    parts = []
    rates = [r for r in a.knobs["rate"] if cost(r["stats"]) is not None]
    if len(rates) >= 2:
        fast, slow = max(rates, key=lambda r: r["value"][0]), min(rates, key=lambda r: r["value"][0])
        ch = {k: change(fast["stats"][k], slow["stats"][k])[0] for k in ("peak_stress", "tensile_strength_indirect")}
        parts.append(f"the loading rate dominates both the cost and the error: {fraction(fast['value'][0])} costs "
                     f"{cost(fast['stats']) / cost(slow['stats']):.2f}× the time of {fraction(slow['value'][0])} and "
                     f"changes σ_c by {ch['peak_stress']:+.0f} % and σ_t,ind by {ch['tensile_strength_indirect']:+.0f} %")
    p = a.pick_time(PROFILES[0][1])
    if p is not None and p[3]:
        parts.append(f"the cheapest time-integration setting within {PROFILES[0][1]:g} % of the slowest rate is "
                     f"{time_label(p[0]['setting'])} ({p[1]:.1f} %, {p[2]:.2f}× the baseline's time)")
    for knob in ("model", "grain", "flexible_band", "points"):
        rows = [r for r in a.knobs[knob] if not r["baseline"] and cost(r["stats"]) is not None]
        if not rows:
            continue
        r = min(rows, key=lambda r: cost(r["stats"]))
        ch = [(k, change(r["stats"][k], a.base[k])[0]) for k, *_ in QUANTITIES]
        ch = [(k, c) for k, c in ch if c is not None]
        if not ch:
            continue
        k, c = max(ch, key=lambda kc: abs(kc[1]))
        what = {"model": "model", "grain": "grain size", "flexible_band": "mixed scene", "points": "point count"}[knob]
        parts.append(f"the cheapest {what}, {label(knob, r['value'])}, costs "
                     f"{cost(r['stats']) / base_cost:.2f}× the baseline's time but changes {QLABEL[k]} by {c:+.0f} %")
    return ("**In short** (this batch): " + "; ".join(parts) + ".") if parts else ""


def missing(a, table):
    """The OUT folders of a table file with a test that has no finished JSON ("OUT (tests)"; matched by the
    folder's name, so the table's relative OUT matches a run made from elsewhere)."""
    if not table or not os.path.exists(table):
        return []
    have = {(os.path.basename(str(d["params"]["OUT"]).rstrip("/")), d["test"]) for d in a.runs}
    miss = {}
    cols = None
    for ln in open(table):
        ln = ln.split("#")[0].strip()
        if not ln:
            continue
        parts = ln.split()
        if cols is None:
            cols = parts
            continue
        row = dict(zip(cols, parts))
        test = os.path.splitext(os.path.basename(row["!SCRIPT"]))[0]
        out = row["OUT"].strip("'\"").rstrip("/")
        if (os.path.basename(out), test) not in have:
            miss.setdefault(out, []).append(test)
    return [f"{out} ({', '.join(tests)})" for out, tests in miss.items()]


STATIC_INTRO = """\
Every knob is varied **one at a time** from the baseline; each value runs on seeds {seeds} (three
different specimens of the same statistics), each with the uniaxial test (E, ν, σ_c) and the Brazilian
test (σ_t,ind).  Values are **mean ± sample standard deviation** (ddof = 1) over the seeds; the bracket
is the change of the mean vs the baseline's mean, in %, with † when it exceeds twice the standard
error of the difference (√(s²/n + s₀²/n₀)), i.e. when three seeds resolve it.  Run time: mean over
the seeds of the **CPU seconds** of the run without its specimen (`cpu_time_s − specimen_cpu_s` of
the JSON: scene building, loading, CSV output; generating or loading the assembly, which is cached,
excluded) — CPU rather than wall time because the jobs run two at a time (`-j 2`, one thread each)
on a 2-core machine that others share; ʷ marks a mean that includes wall seconds
(`wall_time_s − specimen_time_s`, from a JSON without CPU time).  "time × baseline": summed
uniaxial + Brazilian run time over the baseline's.  U: uniaxial, B: Brazilian."""

STATIC_BAND = """\
## The mixed scene: `flexible_band`

`flexible_band` (script parameter, `vgcm.cli.PARAMETERS`; default `None`: every cell as the model
says) takes a fraction f in (0, 1]: the cells whose **area centroid** lies within the central horizontal
band of height f × the specimen height, |y − y_mid| ≤ f H/2, are flexible and all others rigid
(`vgcm.cli.flexible_mask`, passed to `vgcm.build(..., flexible=mask)`).  For the Brazilian disc H = D
and the band runs along the horizontal diameter: it holds the disc centre, where the splitting crack
starts, while the cells under the platens (whose contacts with the platens are point contacts anyway)
stay rigid for f < 1.  Anything else than None or a number in (0, 1] is refused before any work with a
ValueError naming `flexible_band`; so is a rigid model (`model='rigid'` or `'pcm-rigid'`): the material
must be valid for both cell kinds, so a mixed scene takes `model='flexible'` (or `'pcm-flexible'`) and
the **flexible Table-1 set**; K_n is then the flexible one (211.56e8 kPa/m) for *all* contacts,
rigid–rigid ones included (the rigid Table-1 set lowers K_n to 109.83e8 kPa/m to make up for the
missing grain deformability, so the rigid parts of a mixed scene are stiffer than a rigid-model
specimen).  The JSON records `flexible_cells`; `yade -n -x scripts/uniaxial.py flexible_band=0.3`
prints the count.  Use: flexible grains where the failure happens, cheap rigid ones elsewhere."""

STATIC_EXPLAIN = """\
How to read the recommendations (and their limits):

* The picks come from one-knob-at-a-time data: "≈ time × baseline" of a profile multiplies the picks'
  time ratios, and its largest change is a lower bound of the combined error — check a combined
  setting once against the publication one.
* The reference of the accuracy: for the *model* and the *mixed scene*, the full flexible model; for
  the Lobatto points, 5 points; for the grain size, the calibrated 2–4 mm (another grain size is
  another material: Table 1 was calibrated at 2–4 mm, so a coarser grain is a screening shortcut, a
  finer one needs a recalibration, not just more cells); for the time integration (rate, damping,
  mass scaling), the baseline at the slowest rate of the table, the best available estimate of the
  quasi-static answer.  The time-integration knobs are picked *jointly*: each of their runs is a full
  setting (e.g. α = 0.3 at the baseline rate) with its own distance from that reference, so the pick
  is a measured setting, not a combination.  Damping and mass scaling cost the same per step; they
  change the step count only through the strain at which the stop rule fires.
* Mass scaling off (real masses) at the same displacement per step is a *faster* loading in wave
  terms, not the same test with other masses: with real masses O.dt is set by the smallest
  triangles (1.25e-8 s measured on a 20 × 40 mm specimen, 0.9 × the stability limit), and a P wave
  (c = √(E/ρ) ≈ 3.1 km/s) needs about 2 000 steps over 80 mm, against ~200 with the scaled masses
  (docs/protocols.md: ~400 over 160 mm).  So real masses need roughly 10× the steps for the same
  distance from quasi-static: they are the costly option, whatever the row above says about time per run.
* The mixed scene has one material, so its rigid–rigid contacts carry the flexible K_n without the
  grain compliance that K_n was calibrated with: expect its E well above the flexible one (table
  above); the strengths, decided in the flexible band, move less.  A usable mixed scene needs the
  rigid K_n on rigid–rigid contacts (a per-contact-kind material), not available yet.
* The rate results carry over to the full-size specimen at the same rate per step (the distance from
  quasi-static depends on the rate per step, not on the size: see the set-up).  The "slowest rate"
  reference is the slowest *measured*, itself not necessarily converged for the flexible model
  (docs/protocols.md: on the full specimen σ_c still drifts by 2–3 % per halving at 1/64–1/128).
* `pcm-flexible` is the flexible model with one Lobatto point per edge: its rows equal those of
  points = 1 (same numbers; the run times differ by the timing noise).
* The rigid models are not approximations of the flexible one with the same answer: with their own
  Table-1 set they are calibrated to the same E, so their change in E is small and their strengths
  differ by what the model is; a screening with a rigid model ranks parameter sets, it does not
  predict the flexible model's strengths.
* **Calibration** runs must use the same settings as the runs they calibrate for: the settings shift
  E, ν and the strengths (tables above), so a set calibrated at a screening setting is calibrated for
  that setting.  The calibration column is the cheapest setting within 5 % of the reference.
* Seeds: three specimens resolve changes of a few per cent in E, ν and σ_c, but σ_t,ind of the small
  disc (160 cells) scatters by ~10 % between seeds: its changes below ~15 % are mostly unresolved
  (no †)."""


def document(a, folder, table=None):
    s = SETUPS.get(a.setup, {})
    bp = a.bp
    per_knob, combined, _ = recommendations(a)
    miss = missing(a, table)
    cpu = sum(run_time(d) for d in a.runs)
    reduced_cmd = ("build/bin/yade-batch -j 2 scripts/tables/tradeoffs-reduced.txt && "
                   "python3 scripts/tradeoffs.py runs/tradeoffs-reduced docs/tradeoffs.md --table scripts/tables/tradeoffs-reduced.txt")
    full_cmd = ("build/bin/yade-batch -j 2 scripts/tables/tradeoffs.txt && "
                "python3 scripts/tradeoffs.py runs/tradeoffs docs/tradeoffs.md --table scripts/tables/tradeoffs.txt")
    out = [
        "<!-- SPDX-License-Identifier: GPL-2.0-or-later -->",
        "<!-- The speed/accuracy trade-offs of the lab tests, generated by scripts/tradeoffs.py: do not edit by hand. -->",
        "# Speed against accuracy: what each knob costs and changes",
        "",
        "Regenerate this page (from the repository root; the batch took 19 min on this 2-core machine, "
        "partly alongside other jobs):",
        "",
        "```sh", reduced_cmd, "```", "",
        "The full-size variant (80 × 160 mm, D 80 mm disc, the compression default rate 1/64 for both tests; an estimated "
        "3 hours on 2 cores at the 2026-12-15 step cost: a flexible uniaxial run at 1/64 takes ~2.5 min, at the slowest "
        "rate 1/256 ~9 min):",
        "",
        "```sh", full_cmd, "```", "",
        "`python3 scripts/tradeoffs.py FOLDER OUTPUT.md [--table TABLE]` only reads the JSON files "
        "(plain python3, standard library only, no YADE); `--table` lists the runs of the table that have not finished.  "
        "`python3 scripts/tradeoffs.py --tables` rewrites both tables from the knob definitions in the script.",
        "",
        "## Set-up",
        "",
        f"This page: **{folder}** ({'the ' + a.setup + ' table' if a.setup else 'an unrecognised baseline'}), "
        f"{len(a.runs)} finished runs"
        + (f", {cpu / 60:.1f} CPU minutes in all (runs without their specimens)" if cpu else "") + ".",
        "",
        f"Baseline (the Table-1 default): model {bp['model']}, law {bp['law']}, {bp['points']} Lobatto points, "
        f"D {bp['dmin'] * 1e3:g}–{bp['dmax'] * 1e3:g} mm, damping α = {bp['damping']:g}, mass scaling "
        f"{'on' if bp['mass_scaling'] else 'off'}, flexible cells everywhere, rate {fraction(bp['rate'])} of the "
        f"source's ({bp['rate']:.4g} m/step; the library default `vgcm.protocols.RATE` is 1/64), specimen "
        f"{bp['width'] * 1e3:g} × {bp['height'] * 1e3:g} mm, Brazilian disc D {bp['diameter'] * 1e3:g} mm.",
        "",
        "The two tables (`scripts/tables/tradeoffs.txt`, full size; `scripts/tables/tradeoffs-reduced.txt`, half size):",
        "",
        "| knob | values | full-size baseline | reduced baseline |",
        "|---|---|---|---|",
    ]
    for knob in KNOBS:
        if knob == "rate":
            vals = "full: " + ", ".join(fraction(r) for r in SETUPS["full"]["rates"]) + "; reduced: " + ", ".join(
                fraction(r) for r in SETUPS["reduced"]["rates"]) + " (× the source's 6.25e-7 m/step)"
        else:
            vals = ", ".join(label(knob, v) for v in knob_values(knob, "full"))
        keys = KNOBS[knob][0]
        fb, rb = (label(knob, tuple(SETUPS[n]["base"][k] for k in keys)) for n in ("full", "reduced"))
        out.append(f"| {KNOB_TITLES[knob]} | {vals} | {fb} | {rb} |")
    out += ["", "The reduced table runs at 4× the default rate on a quarter of the cells.  How far a run is from "
            "quasi-static depends on the rate per step, hardly on the specimen size (the strain added per wave transit "
            "is the rate per step times the steps per metre of a transit, a constant): 1/16 → 1/64 lowers the flexible "
            "σ_c by 6.8 % on the full specimen (docs/protocols.md, 142.8 → 133.0 MPa) and by about as much on the "
            "reduced one (below).  The slowest rate of a table is the reference of the time-integration knobs.  Each table has one line per (knob value, seed, test); "
            "the baseline runs once per seed and serves every knob.  No PNG/VTK output (`plots=False vtk=False`).",
            "", STATIC_INTRO.format(seeds=", ".join(map(str, SEEDS))), ""]
    out += [STATIC_BAND, ""]
    out += ["## Baseline", "", "| test | seeds | cells | steps | run time [s] |", "|---|---|---|---|---|"]
    for test in TESTS:
        t = a.base[test]
        if t["n"]:
            out.append(f"| {test} | {t['n']} | {t['cells'][0]:.0f} | {t['steps'][0]:.0f} | {fmt_stat(t['time'], 1, 1)} |")
        else:
            out.append(f"| {test} | **missing** | | | |")
    out += ["", "| " + " | ".join(q[2] for q in QUANTITIES) + " |", "|" + "---|" * len(QUANTITIES),
            "| " + " | ".join(fmt_stat(a.base[k], sc, dec) for k, _, _, sc, dec in QUANTITIES) + " |", ""]
    for knob in KNOBS:
        out += [f"## {KNOB_TITLES[knob]}", "", knob_table(a, knob), ""]
    out += ["## What the numbers say", "", findings(a) or "(no finished runs besides the baseline)", ""]
    out += ["## Recommendations", "",
            "Generated from the tables above: for each profile and knob, the cheapest measured value whose "
            "largest change of E, ν, σ_c, σ_t,ind against the knob's reference is within the profile's tolerance "
            "(quick screening 15 %, calibration 5 %, publication 2 %, the quasi-static criterion of "
            "`docs/protocols.md`); \"none within\" (and (!) below) when no measured value is.  Figures: that "
            "largest change and the time ratio to the baseline.", "", in_short(a), "", per_knob, "", combined, "",
            STATIC_EXPLAIN, ""]
    if a.other:
        out += ["## Unclassified runs", "", "Runs whose parameters are not one knob away from the baseline (ignored):", ""]
        out += [f"* {d['_folder']}/{d['test']}.json" for d in a.other] + [""]
    if miss:
        out += ["## Missing runs", "", f"{len(miss)} lines of `{table}` have no finished JSON (marked **missing** / "
                "**incomplete** in the tables above):", ""]
        out += [f"* {m}" for m in miss] + [""]
    out += [f"_Generated {datetime.now(timezone.utc).strftime('%Y-%m-%d %H:%M UTC')} by `scripts/tradeoffs.py` from {folder}._", ""]
    return "\n".join(out)


def main(argv):
    if argv and argv[0] == "--tables":
        for setup in SETUPS:
            path, n = write_table(setup)
            print(f"wrote {path} ({n} lines)")
        return 0
    table = None
    if "--table" in argv:
        i = argv.index("--table")
        table = argv[i + 1]
        argv = argv[:i] + argv[i + 2:]
    if len(argv) not in (1, 2):
        print(__doc__)
        return 2
    folder = argv[0]
    dest = argv[1] if len(argv) > 1 else os.path.join(folder, "tradeoffs.md")
    runs = load(folder)
    if not runs:
        raise SystemExit(f"no */uniaxial.json or */brazilian.json under {folder}")
    a = Analysis(runs)
    text = document(a, folder, table)
    os.makedirs(os.path.dirname(dest) or ".", exist_ok=True)
    with open(dest, "w") as f:
        f.write(text)
    print(text)
    print(f"wrote {dest}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
