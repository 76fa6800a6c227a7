# SPDX-License-Identifier: GPL-2.0-or-later
"""The speed/accuracy trade-offs, measured: the knobs, the one-knob-at-a-time yade-batch tables made from them,
and the analysis of a finished batch (docs/studies/tradeoffs-reduced.md, docs/studies/tradeoffs-full.md).

    python3 studies/scripts/tradeoffs.py --tables      # rewrite scripts/tables/tradeoffs.txt and tradeoffs-reduced.txt
    build/bin/yade -n -x studies/scripts/tradeoffs.py FOLDER PAGE.md [--table TABLE]   # the page (studies.tradeoffs_page)

Standard library only (no YADE, no numpy).  The knobs, their values and the two baselines are defined here
(SETUPS, KNOBS).  Each OUT folder (<knob>-<value>-s<seed>, baseline-s<seed>) holds uniaxial.json and
brazilian.json; a run's knob is found from its `params` (the knob parameters that differ from the baseline's run
of the same test), not from the folder name.  The baseline runs each test at its library default rate (RATES);
the rate knob is a factor on those rates, so one value moves both tests alike."""

import glob
import json
import math
import os
import statistics

from vgcm.loading import BRAZILIAN_RATE, RATE, SOURCE_RATE

RATES = {"uniaxial": RATE, "brazilian": BRAZILIAN_RATE}  # the baseline's rate of each test
SEEDS = (1, 2, 3)
TESTS = ("uniaxial", "brazilian")
QUANTITIES = (  # (key, test, label, scale, decimals)
    ("E", "uniaxial", "E [GPa]", 1e9, 2),
    ("nu", "uniaxial", "ν", 1.0, 3),
    ("peak_stress", "uniaxial", "σ_c [MPa]", 1e6, 1),
    ("tensile_strength_indirect", "brazilian", "σ_t,ind [MPa]", 1e6, 2),
)
#: the short label of each quantity (its label without the unit)
QLABEL = {q[0]: q[2].split(" [")[0] for q in QUANTITIES}
#: recommendation profiles: (name, tolerance on the largest |change| of E, nu, sigma_c, sigma_t,ind vs the reference [%])
PROFILES = (("quick screening", 15.0), ("calibration", 5.0), ("publication", 2.0))

#: the baseline's settings: the study's design, written out (the runs on disk carry them, and the table is written
#: without YADE, where the plugin's defaults cannot be read); they are the library's defaults when the study was run
BASE = dict(model="flexible", points=3, dmin=0.002, dmax=0.004, mass_scaling=True, damping=0.7, flexible_band=None)
SETUPS = {
    "full": dict(
        table="scripts/tables/tradeoffs.txt",
        out="runs/tradeoffs",
        page="docs/studies/tradeoffs-full.md",
        base=dict(BASE, width=0.08, height=0.16, diameter=0.08),
    ),
    "reduced": dict(
        table="scripts/tables/tradeoffs-reduced.txt",
        out="runs/tradeoffs-reduced",
        page="docs/studies/tradeoffs-reduced.md",
        base=dict(BASE, width=0.04, height=0.08, diameter=0.04),
    ),
}
#: the rate knob: factors on each test's default rate (RATES); 1/4: uniaxial 1/256, Brazilian 1/1024 of the source's,
#: two halvings below the defaults (halving them still moves the strengths: docs/studies/reference.md, "Halving the rate")
RATE_FACTORS = (4.0, 1.0, 0.5, 0.25)
#: knob -> (parameters it sets, its values, the accuracy reference of the recommendations)
#: reference: a value of the knob, 'baseline', or 'slowest-rate' (the baseline at the slowest rate of the table:
#: the best estimate of the quasi-static answer, for the knobs of the time integration)
KNOBS = {
    "model": (("model",), [("pcm-rigid",), ("rigid",), ("flexible",), ("pcm-flexible",)], ("flexible",)),
    "points": (("points",), [(1,), (2,), (3,), (5,)], (5,)),
    "grain": (("dmin", "dmax"), [(0.0015, 0.003), (0.002, 0.004), (0.003, 0.006)], "baseline"),
    "rate": (("rate",), [(f,) for f in RATE_FACTORS], "slowest-rate"),
    "mass_scaling": (("mass_scaling",), [(True,), (False,)], "slowest-rate"),
    "damping": (("damping",), [(0.3,), (0.5,), (0.7,), (0.9,)], "slowest-rate"),
    "flexible_band": (("flexible_band",), [(None,), (0.3,)], (None,)),
}
KNOB_TITLES = {
    "model": "Model",
    "points": "Lobatto points per edge",
    "grain": "Grain size (D_max/D_min = 2)",
    "rate": "Loading rate",
    "mass_scaling": "Mass scaling",
    "damping": "Local damping α",
    "flexible_band": "Flexible cells only in a central band (mixed scene)",
}
KNOB_SHORT = {
    "model": "model",
    "points": "points",
    "grain": "D_min–D_max",
    "rate": "rate",
    "mass_scaling": "mass scaling",
    "damping": "α",
    "flexible_band": "flexible cells",
}
#: the time-integration knobs: every measured run of them is a full setting (rate, alpha, mass scaling) with an error
#: against the same reference (the slowest rate), so they are recommended jointly, as one setting
TIME_KNOBS = ("rate", "damping", "mass_scaling")
#: the knobs a profile picks, in order: each knob outside TIME_KNOBS, then 'time' (the TIME_KNOBS jointly)
PICKED = tuple(k for k in KNOBS if k not in TIME_KNOBS) + ("time",)
KNOB_KEYS = sorted({k for keys, _, _ in KNOBS.values() for k in keys})
#: parameters that must equal the baseline's in every run of a batch (else the run is not one-knob)
FIXED_KEYS = (
    "law",
    "width",
    "height",
    "diameter",
    "porosity",
    "modulus_range",
    "ramp_steps",
    "peak_drop",
    "stop_fraction",
    "post_peak_strain",
    "max_strain",
    "sample_every",
)
COLUMNS = (
    "model",
    "points",
    "dmin",
    "dmax",
    "rate",
    "mass_scaling",
    "damping",
    "flexible_band",
    "width",
    "height",
    "diameter",
    "seed",
    "plots",
    "vtk",
)


def knob_values(knob):
    """The values of a knob (tuples of its parameters), the same in both setups."""
    return KNOBS[knob][1]


def fraction(x):
    """'1/16' for SOURCE_RATE / 16."""
    q = SOURCE_RATE / x
    return f"1/{q:g}" if q >= 1 else f"{1 / q:g}"


def factor_text(f):
    """'×4', '×1/2' for a rate factor."""
    return f"×{f:g}" if f >= 1 else f"×1/{1 / f:g}"


def rates_text(f):
    """The rates a factor gives the two tests: 'U 1/16, B 1/64'."""
    return f"U {fraction(f * RATES['uniaxial'])}, B {fraction(f * RATES['brazilian'])}"


def rate_factor(rate, base):
    """The factor of a run's rate on its baseline's rate, to 9 digits (so 1/4 compares exactly)."""
    return float(f"{rate / base:.9g}")


def label(knob, value):
    """A human label of a knob value (a tuple of its parameters)."""
    v = value[0]
    if knob == "grain":
        return f"{value[0] * 1e3:g}–{value[1] * 1e3:g} mm"
    if knob == "rate":
        return f"{factor_text(v)} the default ({rates_text(v)})"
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
        return f"rate-x{v:g}"
    if knob == "mass_scaling":
        return "mass-scaled" if v else "mass-real"
    if knob == "flexible_band":
        return "band-all" if v is None else f"band-{v:g}"
    return f"{knob}-{v}"


def base_params(setup, test):
    """The baseline's parameters of one test of a setup (its rate: RATES[test])."""
    return dict(SETUPS[setup]["base"], rate=RATES[test])


# ---------------------------------------------------------------- yade-batch tables


def table_lines(setup):
    """The (test, params, OUT) of every run of a setup: the baseline once per seed, then each non-baseline knob
    value; a rate factor f runs each test at f x its default rate."""
    s = SETUPS[setup]
    base = dict(s["base"], rate=1.0, plots=False, vtk=False)  # rate: the factor here; no PNG/VTK (not measured)
    jobs = []
    for seed in SEEDS:
        jobs.append((dict(base, seed=seed), f"{s['out']}/baseline-s{seed}"))
    for knob, (keys, _, _) in KNOBS.items():
        for value in knob_values(knob):
            p = dict(base, **dict(zip(keys, value)))
            if all(same(p[k], base[k]) for k in keys):
                continue  # the baseline
            for seed in SEEDS:
                jobs.append((dict(p, seed=seed), f"{s['out']}/{slug(knob, value)}-s{seed}"))
    return [(test, dict(p, rate=p["rate"] * RATES[test]), out) for p, out in jobs for test in TESTS]


def job_cost(p, test):
    """A rough relative cost of a run (cells x steps, flexible cells 2x a rigid one) to order a table."""
    area = p["width"] * p["height"] if test == "uniaxial" else math.pi * p["diameter"] ** 2 / 4
    cells = area / ((p["dmin"] + p["dmax"]) / 2) ** 2
    length = p["height"] * 0.008 if test == "uniaxial" else p["diameter"] * 0.004
    flex = 2.0 if p["model"] in ("flexible", "pcm-flexible") else 1.0
    return cells * flex * length / p["rate"] * (1 + 0.15 * (p["points"] - 3) * (p["model"] in ("flexible", "rigid")))


def batch_lines(rows):
    """The aligned yade-batch lines of (test, params, OUT) rows, the longest jobs first (the batch ends sooner)."""
    rows = sorted(rows, key=lambda r: -job_cost(r[1], r[0]))
    lines = [f"scripts/{test}.py " + " ".join(repr(p[c]) for c in COLUMNS) + f" {out!r}" for test, p, out in rows]
    cols = [ln.split(" ") for ln in lines]
    w = [max(len(c[i]) for c in cols) for i in range(len(cols[0]))]
    return [" ".join(c[i].ljust(w[i]) for i in range(len(c))).rstrip() for c in cols]


def table_text(setup):
    """The yade-batch table of a setup (SETUPS), as text."""
    s = SETUPS[setup]
    b = s["base"]
    head = [
        "# SPDX-License-Identifier: GPL-2.0-or-later",
        f"# The speed/accuracy trade-offs ({setup} specimens): one knob at a time from the baseline, seeds "
        f"{' '.join(map(str, SEEDS))}, uniaxial and Brazilian.",
        "# Generated by `python3 studies/scripts/tradeoffs.py --tables` (edit SETUPS/KNOBS in studies/tradeoffs.py, "
        "not this file).",
        f"# Baseline: {b['model']}, brittle, {b['points']} points, D {b['dmin'] * 1e3:g}-{b['dmax'] * 1e3:g} mm, "
        f"damping {b['damping']:g}, mass scaling, the default rates "
        f"({rates_text(1.0)} of the source's), {b['width'] * 1e3:g} x {b['height'] * 1e3:g} mm, disc D {b['diameter'] * 1e3:g} mm.",
        f"#   build/bin/yade-batch -j 2 {s['table']}          (from the repository root)",
        f"#   build/bin/yade -n -x studies/scripts/tradeoffs.py {s['out']} {s['page']} --table {s['table']}",
        "!SCRIPT " + " ".join(COLUMNS) + " OUT",
    ]
    return "\n".join(head + batch_lines(table_lines(setup))) + "\n"


def write_tables():
    """Write the table of every setup to its file (relative to the repository root); returns [(path, lines)]."""
    out = []
    for setup, s in SETUPS.items():
        text = table_text(setup)
        with open(s["table"], "w") as f:
            f.write(text)
        out.append((s["table"], sum(1 for ln in text.splitlines() if ln.startswith("scripts/"))))
    return out


# ---------------------------------------------------------------- results


def same(a, b):
    """Parameter equality: lists/tuples elementwise, numbers to 1e-9 relative, booleans only to booleans."""
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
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
    """Sort runs into (knob, value) groups.  Returns ({test: baseline params}, {(knob, value): [runs]}, unclassified).

    The baseline: the runs of folders named baseline-*.  A run whose knob parameters equal the baseline's
    of the same test belongs to the baseline (key ('baseline', None)); one that differs in the parameters
    of exactly one knob to that knob's value (the rate: as a factor on the baseline's rate of the test);
    anything else (or a fixed parameter that differs) is unclassified."""
    bps = {}
    for d in runs:
        if d["_folder"].startswith("baseline"):
            bps.setdefault(d["test"], d["params"])
    if set(bps) != set(TESTS):
        raise SystemExit(
            "no baseline-* run of "
            + " or ".join(t for t in TESTS if t not in bps)
            + " found (the folders of the baseline are named baseline-s<seed>)"
        )
    groups, other = {}, []
    for d in runs:
        p, bp = d["params"], bps[d["test"]]
        if any(not same(p.get(k), bp.get(k)) for k in FIXED_KEYS):
            other.append(d)
            continue
        diff = {k for k in KNOB_KEYS if not same(p.get(k), bp.get(k))}
        if not diff:
            groups.setdefault(("baseline", None), []).append(d)
            continue
        hits = [kn for kn, (keys, _, _) in KNOBS.items() if diff <= set(keys)]
        if len(hits) != 1:
            other.append(d)
            continue
        keys = KNOBS[hits[0]][0]
        value = (rate_factor(p["rate"], bp["rate"]),) if hits[0] == "rate" else tuple(p[k] for k in keys)
        groups.setdefault((hits[0], value), []).append(d)
    return bps, groups, other


def run_time(d):
    """Seconds of a run without generating (or loading) its specimen: scene, loading, output files.
    CPU seconds (cpu_time_s - specimen_cpu_s) when the JSON has them, else wall seconds."""
    if d.get("cpu_time_s") is not None:
        return d["cpu_time_s"] - d.get("specimen_cpu_s", 0.0)
    return d["wall_time_s"] - d.get("specimen_time_s", 0.0)


def wall_only(runs):
    """Whether some of the runs have no CPU time (older JSON): their run time is wall time."""
    return any(d.get("cpu_time_s") is None for d in runs)


def batch_wall(runs):
    """Wall seconds of a batch: the last run's end (its JSON's file time) minus the first run's start
    (file time - wall_time_s); None without runs."""
    if not runs:
        return None
    return max(d["_mtime"] for d in runs) - min(d["_mtime"] - d.get("wall_time_s", 0.0) for d in runs)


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
        out[test] = {
            "n": len(rs),
            "seeds": sorted(d["params"]["seed"] for d in rs),
            "time": stats([run_time(d) for d in rs]),
            "wall": wall_only(rs),
            "steps": stats([d["steps"] for d in rs]),
            "cells": stats([d["cells"] for d in rs]),
            "flexible_cells": stats([d.get("flexible_cells") for d in rs]),
        }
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
    resolved = sd is not None and sd0 is not None and abs(m - m0) > 2 * math.sqrt(sd**2 / n + sd0**2 / n0)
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
    """Everything the page needs, from the runs of one batch folder."""

    def __init__(self, runs, setup=None):
        self.runs = runs
        self.bps, groups, self.other = classify(runs)
        self.bp = dict(self.bps["uniaxial"], rate=1.0)  # the knob values of the baseline (rate: the factor 1)
        self.rates = {t: p["rate"] for t, p in self.bps.items()}
        self.setup = setup or self._setup()
        self.base = group_stats(groups.get(("baseline", None), []))
        self.knobs = {}
        for knob, (keys, _, _) in KNOBS.items():
            bval = tuple(self.bp[k] for k in keys)
            values = list(knob_values(knob)) if self.setup else []
            for v in [v for (kn, v) in groups if kn == knob]:
                if not any(same(list(v), list(w)) for w in values):
                    values.append(v)
            if not any(same(list(bval), list(w)) for w in values):
                values.append(bval)
            rows = []
            for v in values:
                is_base = same(list(v), list(bval))
                rs = (
                    groups.get(("baseline", None), [])
                    if is_base
                    else next((g for (kn, w), g in groups.items() if kn == knob and same(list(w), list(v))), [])
                )
                rows.append({"value": v, "baseline": is_base, "stats": group_stats(rs), "runs": rs})
            if knob == "rate":
                rows.sort(key=lambda r: -r["value"][0])
            self.knobs[knob] = rows

    def _setup(self):
        for name in SETUPS:
            if all(same(self.bps[t].get(k), v) for t in TESTS for k, v in base_params(name, t).items()):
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
            return f"the slowest rate ({factor_text(r['value'][0])}: {rates_text(r['value'][0])})", r["stats"]
        r = next(
            (r for r in self.knobs[knob] if same(list(r["value"]), list(ref)) and r["stats"]["uniaxial"]["n"]), None
        )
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

    def profile_picks(self):
        """Each profile's picks, {profile: {knob: (row, error, cost ratio, within tol)}} over PICKED: a knob by
        `pick`, 'time' by `pick_time`; a knob without measured data is left out."""
        picks = {name: {} for name, _ in PROFILES}
        for knob in PICKED:
            for name, tol in PROFILES:
                p = self.pick_time(tol) if knob == "time" else self.pick(knob, tol)
                if p is not None:
                    picks[name][knob] = p
        return picks
