# SPDX-License-Identifier: GPL-2.0-or-later
"""The measured part of the validation page (studies.validation): the runs of the two campaigns, read and
checked against their paths, their curve measures (post-peak ratio, pre-peak slopes), the seed statistics, the
envelope points and each seed's fits, the two readings' differences, the sweep table of studies/elastic-sweeps.md,
the wall times, the runs' loading, moduli and evidence described, and the records of the summary file.  Needs numpy
and scipy (vgcm.macro), not YADE.

Inputs, one folder per job, each with <test>.json and <test>.csv:
    RUNS/damage-readings/<set>/s<seed>/<test>/        SETS and PLASTIC, TESTS, SEEDS (biaxial at 10 MPa)
    BRAZILIAN/damage-readings/<set>/s<seed>/brazilian/ the Brazilian runs (BRAZILIAN: RUNS unless given)
    RUNS/validation-envelopes/<model>-<law>/s<seed>/biaxial-<MPa>/   the envelope's other confinements
Missing runs are left out and counted (n per cell); so are the runs that are no strength (`not_strength`).

The curves of a run of the adaptive control (vgcm.adaptive) are its fast pass up to the hold's snapshot, the
hold, the slow pass from the JSON's control.peak_from row on, and the loading after the confirmed peak at
after_peak x the rate: the peak is sought from peak_from on (as vgcm.protocols does), the slopes are measured on
the curve below it."""

import collections
import dataclasses
import json
import math
import os
import re
import statistics
from types import SimpleNamespace

from vgcm import macro
from vgcm.loading import peak_skip
from vgcm.parameters import ELASTIC_RANGE, SOURCE_RATE
from vgcm.results import read_curves
from vgcm.stops import no_peak_in

TESTS = ("uniaxial", "biaxial", "tension", "brazilian")
SEEDS = (1, 2, 3)
#: (model, law, folder under damage-readings): the validated sets; the bilinear law read with damage='current'
SETS = (
    ("flexible", "brittle", "flexible-brittle"),
    ("rigid", "brittle", "rigid-brittle"),
    ("flexible", "bilinear", "flexible-bilinear-current"),
    ("rigid", "bilinear", "rigid-bilinear-current"),
)
#: the other damage reading of the bilinear law, compared with the default one
PLASTIC = (("flexible", "bilinear", "flexible-bilinear-plastic"), ("rigid", "bilinear", "rigid-bilinear-plastic"))
BIAXIAL_MPA = 10
ENVELOPE_MPA = (5, 20, 30)
#: the envelope's confinements [MPa]: 0 the uniaxial run, BIAXIAL_MPA the biaxial run, the others the envelope runs
CONFINEMENTS_MPA = tuple(sorted((0, BIAXIAL_MPA) + ENVELOPE_MPA))
#: the ranges of sigma_3 each seed's envelope is fitted over [MPa]
FIT_RANGES = ((0, 30), (0, 10))
CAMPAIGNS = (
    ("damage-readings", "scripts/tables/damage-readings.txt"),
    ("validation-envelopes", "scripts/tables/validation-envelopes.txt"),
)
#: (name, test, JSON key, scale, decimals, column head)
QUANTITIES = (
    ("E", "uniaxial", "E", 1e9, 2, "E [GPa]"),
    ("nu", "uniaxial", "nu", 1, 3, "ν"),
    ("E_5_25", "uniaxial", "E_5_25", 1e9, 2, "E(5–25 %) [GPa]"),
    ("nu_5_25", "uniaxial", "nu_5_25", 1, 3, "ν(5–25 %)"),
    ("sigma_c", "uniaxial", "peak_stress", 1e6, 1, "σ_c [MPa]"),
    ("sigma_t_dir", "tension", "tensile_strength_direct", 1e6, 2, "σ_t,dir [MPa]"),
    ("sigma_t_ind", "brazilian", "tensile_strength_indirect", 1e6, 2, "σ_t,ind [MPa]"),
    ("sigma_1", "biaxial", "peak_stress", 1e6, 1, f"σ_1 at {BIAXIAL_MPA} MPa [MPa]"),
)
MODULI = ("E", "nu", "E_5_25", "nu_5_25")
STRENGTH = {q[1]: q for q in QUANTITIES if q[0] not in MODULI}
#: the post-peak ratio's load level (the lab tests' Loading.stop_fraction: the deepest drop they record)
FRACTION = 0.7
#: a post-peak ratio below this is a sudden drop: 30 % of the load lost within a quarter of the peak strain
SUDDEN = 0.25
#: the pre-peak slopes: regression ranges (fractions of the peak load), and the change below which it is one slope
SLOPE_RANGES = ((0.05, 0.25), (0.25, 0.60))
SINGLE_SLOPE = 0.05
#: the elastic sweeps' page (relative to the page's folder) and the change of E that counts as none (nu_fe sweep)
SWEEP_PAGE = "studies/elastic-sweeps.md"
E_FLAT = 0.05


@dataclasses.dataclass
class Run:
    """One finished job: its JSON, and the measures of its CSV curve."""

    path: str
    campaign: str
    folder: str  # the set's folder name
    model: str
    law: str
    seed: int
    test: str
    result: dict
    post_peak: float = None  # macro.post_peak_ratio at FRACTION; None: no CSV or never that low
    post_peak_above: float = None  # never that low: the ratio is larger than this (the curve's end)
    slopes: tuple = None  # uniaxial: the regression moduli over SLOPE_RANGES on the curve below the peak [Pa]
    slopes_fast: bool = None  # every sample of the slopes lies before control.peak_from (the fast pass)
    peak_in_curve: bool = False  # the CSV shows the first-peak rule's drop after a maximum (a confirmed peak)
    root: str = "runs"  # the root it was read from: 'runs' or 'brazilian_runs'
    not_strength: str = ""  # why the run is no strength ('' if it is): left out of every statistic

    @property
    def params(self):
        return self.result.get("params", {})


@dataclasses.dataclass
class Validation:
    """The runs found under the roots, and the expected JSON paths that are missing."""

    root: str
    runs: list = dataclasses.field(default_factory=list)
    missing: list = dataclasses.field(default_factory=list)
    brazilian_root: str = None  # None: root

    def select(self, folder=None, test=None, seed=None, campaign="damage-readings", every=False):
        """The runs that match (None: any); the strengths only unless `every`."""
        return [
            r
            for r in self.runs
            if r.campaign == campaign
            and (folder is None or r.folder == folder)
            and (test is None or r.test == test)
            and (seed is None or r.seed == seed)
            and (every or not r.not_strength)
        ]

    def excluded(self):
        return [r for r in self.runs if r.not_strength]


def read_curve(path, test):
    """(strain, load) of a CSV curve: eps_a and load (tension: -eps_a), Brazilian: eps_a and P."""
    c = read_curves(path)
    if not c:
        return [], []
    sign = -1.0 if test == "tension" else 1.0
    return [sign * e for e in c["eps_a"]], c["P" if test == "brazilian" else "load"]


def curve_measures(strain, load, loading, with_slopes=False, peak_from=0):
    """{post_peak, post_peak_above, slopes, slopes_fast, peak_in_curve} of a curve; loading: the run's peak_drop,
    ramp_steps and sample_every (the peak rule, vgcm.loading.peak_skip), peak_from: the first row where the peak
    is sought (the adaptive control's slow pass; 0: the whole curve, past the ramp)."""
    drop, k = loading["peak_drop"], peak_from or 0
    skip = 0 if k else peak_skip(SimpleNamespace(**{key: loading[key] for key in ("ramp_steps", "sample_every")}))
    s, y = strain[k:], load[k:]
    fp = macro.FirstPeak(drop, skip)
    out = dict(peak_in_curve=any(fp.add(v, abs(e)) for v, e in zip(y, s)), slopes=None, slopes_fast=None)
    out["post_peak"] = macro.post_peak_ratio(s, y, FRACTION, drop, skip)
    out["post_peak_above"] = None
    if out["post_peak"] is None:
        e_p = macro.peak(s, y, drop, skip)[1]
        out["post_peak_above"] = (s[-1] - e_p) / e_p if e_p else None
    if not with_slopes:
        return out
    ip = k + fp.max_index  # the peak's row: below it, the curve the slopes are measured on (its largest load)
    below_s, below = list(strain[: ip + 1]), list(load[: ip + 1])
    top = max(below)
    slopes, rows = [], []
    for lo, hi in SLOPE_RANGES:
        try:
            slopes.append(macro.elastic_moduli(below_s, below, lo=lo, hi=hi, skip=ip + 1, drop=drop)[0])
        except ValueError:
            slopes.append(None)
        rows += [i for i, v in enumerate(below[: below.index(top) + 1]) if lo * top <= v <= hi * top]
    out["slopes"] = tuple(slopes)
    out["slopes_fast"] = bool(k) and bool(rows) and max(rows) < k
    return out


def not_a_strength(d):
    """Why a lab JSON is no strength ('' if it is): its quasi-static evidence not established, or its
    not_a_strength (a peak without a crack, vgcm.summary)."""
    qs = d.get("quasi_static") or {}
    why = [f"quasi-static evidence not established: {qs.get('why')}"] if qs.get("established") is False else []
    return "; ".join(why + ([d["not_a_strength"]] if d.get("not_a_strength") else []))


def load_run(path, campaign, folder, model, law, seed, test, confinement, root="runs"):
    """The Run of one JSON (and its CSV, if there); ValueError if the JSON is not the job its path says."""
    with open(path) as f:
        d = json.load(f)
    p = d.get("params", {})
    got = (d.get("test"), p.get("model"), p.get("law"), p.get("seed"))
    if got != (test, model, law, seed):
        raise ValueError(f"{path}: JSON is test/model/law/seed {got}, the path says {(test, model, law, seed)}")
    damage = folder.rsplit("-", 1)[1] if folder.endswith(("-current", "-plastic")) else "current"
    if law == "bilinear" and p.get("damage") != damage:
        raise ValueError(f"{path}: damage {p.get('damage')!r}, the path says {damage!r}")
    if confinement is not None and not math.isclose(d.get("confinement", -1.0), confinement):
        raise ValueError(f"{path}: confinement {d.get('confinement')!r}, the path says {confinement!r}")
    run = Run(path, campaign, folder, model, law, seed, test, d, root=root, not_strength=not_a_strength(d))
    csv_path = path[: -len(".json")] + ".csv"
    strain, load = read_curve(csv_path, test) if os.path.exists(csv_path) else ([], [])
    peak_from = (d.get("control") or {}).get("peak_from", 0) or 0
    if len(strain) > peak_from + 2:
        m = curve_measures(strain, load, d.get("loading") or p, test == "uniaxial", peak_from)
        for key, value in m.items():
            setattr(run, key, value)
    return run


def expected(root, brazilian_root=None):
    """(path, campaign, folder, model, law, seed, test, confinement [Pa] or None, root name) of every job of both
    campaigns; the Brazilian ones under brazilian_root (None: root)."""
    jobs = []
    for model, law, folder in SETS + PLASTIC:
        for seed in SEEDS:
            for test in TESTS:
                base, name = (
                    (brazilian_root, "brazilian_runs") if test == "brazilian" and brazilian_root else (root, "runs")
                )
                path = os.path.join(base, "damage-readings", folder, f"s{seed}", test, f"{test}.json")
                s3 = BIAXIAL_MPA * 1e6 if test == "biaxial" else None
                jobs.append((path, "damage-readings", folder, model, law, seed, test, s3, name))
    for seed in SEEDS:
        for model, law, _ in SETS:
            for mpa in ENVELOPE_MPA:
                folder = f"{model}-{law}"
                path = os.path.join(root, "validation-envelopes", folder, f"s{seed}", f"biaxial-{mpa}", "biaxial.json")
                jobs.append((path, "validation-envelopes", folder, model, law, seed, "biaxial", mpa * 1e6, "runs"))
    return jobs


def collect(root, brazilian_root=None):
    """The Validation of the runs under root (both campaigns; the Brazilian runs under brazilian_root, None: root;
    missing JSONs listed)."""
    v = Validation(root, brazilian_root=brazilian_root)
    for job in expected(root, brazilian_root):
        if os.path.exists(job[0]):
            v.runs.append(load_run(*job))
        else:
            v.missing.append(job[0])
    return v


def stats(values):
    """(mean, sample std or None, n) of the values that are not None; (None, None, 0) without any."""
    vals = [x for x in values if x is not None]
    if not vals:
        return None, None, 0
    return statistics.mean(vals), (statistics.stdev(vals) if len(vals) > 1 else None), len(vals)


def quantity(v, folder, name):
    """The values of a QUANTITIES name over the seeds of a set (its strengths), in seed order."""
    _, test, key, _, _, _ = next(q for q in QUANTITIES if q[0] == name)
    return [r.result.get(key) for r in sorted(v.select(folder, test), key=lambda r: r.seed)]


def envelope_runs(v, model, law, folder, seed):
    """A seed's runs of the envelope that are strengths: [(sigma_3 [Pa], Run)], sorted: the uniaxial run, the
    10 MPa biaxial run, the envelope runs."""
    runs = [(0.0, r) for r in v.select(folder, "uniaxial", seed)]
    runs += [(r.result["confinement"], r) for r in v.select(folder, "biaxial", seed)]
    envelope = v.select(f"{model}-{law}", "biaxial", seed, campaign="validation-envelopes")
    return sorted(runs + [(r.result["confinement"], r) for r in envelope], key=lambda x: x[0])


def confirmed(run):
    """Did the run find its peak (a drop after it), or stop on the strain limit or step budget with its largest load
    only (vgcm.stops.no_peak_in: a lower bound of the strength)?  A strain-limit stop whose curve shows the drop has its
    peak, whether or not its stop reason says after_peak."""
    return not no_peak_in(run.result) or run.peak_in_curve


def envelope_points(v, model, law, folder, seed):
    """A seed's (sigma_3, sigma_1) [Pa] of the runs with a confirmed peak, sorted."""
    return [(s3, r.result["peak_stress"]) for s3, r in envelope_runs(v, model, law, folder, seed) if confirmed(r)]


def envelope_bounds(v, model, law, folder, seed):
    """A seed's {sigma_3: largest sigma_1} [Pa] of the runs without a confirmed peak (lower bounds, out of the fits)."""
    return {s3: r.result["peak_stress"] for s3, r in envelope_runs(v, model, law, folder, seed) if not confirmed(r)}


def envelope_fits(points, fit_range=None):
    """The fits of one seed's envelope [(sigma_3, sigma_1)] over the peaks in fit_range ((lo, hi) [Pa], None: every
    one; vgcm.macro.in_fit_range): dict free, anchored (vgcm.macro Mohr-Coulomb; the anchor and Hoek-Brown's
    sigma_c: the peak at sigma_3 = 0), hb (Hoek-Brown m), each a fit dict (with sigma_3, the confinements it used)
    or a str (why not)."""
    mask = macro.in_fit_range([p[0] for p in points], fit_range)
    points = [p for p, keep in zip(points, mask) if keep]
    s3, s1 = [p[0] for p in points], [p[1] for p in points]
    sc = next((b for a, b in points if a == 0), None)
    out = {}
    for name, fit, needs_sc in (
        ("free", lambda: macro.mohr_coulomb(s3, s1), False),
        ("anchored", lambda: macro.mohr_coulomb_anchored(s3, s1, sc), True),
        ("hb", lambda: macro.hoek_brown(s3, s1, sc), True),
    ):
        if needs_sc and sc is None:
            out[name] = "no uniaxial run"
            continue
        if name == "hb" and not any(x > 0 for x in s3):  # m is then free: its fit would return its start value
            out[name] = "the Hoek-Brown fit needs a peak at a confinement sigma_3 > 0"
            continue
        try:
            out[name] = dict(fit(), sigma_3=s3)
        except ValueError as err:
            out[name] = str(err)
    return out


def range_label(rng):
    return f"{rng[0]:g}–{rng[1]:g} MPa"


def seed_fits(v, model, law, folder):
    """{seed: {range label: envelope_fits}} of each seed with a peak, over each of FIT_RANGES."""
    out = {}
    for seed in SEEDS:
        pts = envelope_points(v, model, law, folder, seed)
        if pts:
            out[seed] = {range_label(r): envelope_fits(pts, (r[0] * 1e6, r[1] * 1e6)) for r in FIT_RANGES}
    return out


def fit_stats(fits, label, kind, key):
    """(mean, std, n) over the seeds of one figure of the seeds' fits (`seed_fits`); failed fits left out."""
    return stats([f[label][kind][key] for f in fits.values() if isinstance(f[label][kind], dict)])


def envelope_level(v, model, law, folder, mpa, bounds=False):
    """(mean, std, n, lower bounds among them) over the seeds of sigma_1 at sigma_3 = mpa [MPa]: the confirmed
    peaks, and with `bounds` the runs without one at their largest load (the mean is then a lower bound)."""
    vals, low = [], 0
    for seed in SEEDS:
        pts, lb = dict(envelope_points(v, model, law, folder, seed)), envelope_bounds(v, model, law, folder, seed)
        if mpa * 1e6 in pts:
            vals.append(pts[mpa * 1e6])
        elif bounds and mpa * 1e6 in lb:
            vals.append(lb[mpa * 1e6])
            low += 1
    return (*stats(vals), low)


def post_peak(v, folder, test):
    """(mean, std, n, censored, above): the post-peak ratio over the seeds; censored runs never fell to FRACTION x the
    peak, with `above` the smallest lower bound among them; mean is then a lower bound (they count at their bounds)."""
    runs = v.select(folder, test)
    done = [r.post_peak for r in runs if r.post_peak is not None]
    cens = [r.post_peak_above for r in runs if r.post_peak is None and r.post_peak_above is not None]
    m, sd, n = stats(done + cens)
    return m, sd, n, len(cens), (min(cens) if cens else None)


def increment(r):
    """The post-peak strain increment of a run (ratio x the strain at the peak) and whether it is a lower bound."""
    x = r.post_peak if r.post_peak is not None else r.post_peak_above
    if x is None or not r.result.get("peak_strain"):
        return None, False
    return x * r.result["peak_strain"], r.post_peak is None


def post_peak_increment(v, folder, test):
    """Mean over the seeds of the post-peak strain increment (`increment`), and whether it is a lower bound."""
    vals = [increment(r) for r in v.select(folder, test)]
    vals = [x for x in vals if x[0] is not None]
    return (statistics.mean(x for x, _ in vals) if vals else None), any(b for _, b in vals)


def slope_change(v, folder):
    """(mean, std, n) over the seeds of E(25-60 %) / E(5-25 %) - 1 of the uniaxial curves."""
    return stats(
        [r.slopes[1] / r.slopes[0] - 1 for r in v.select(folder, "uniaxial") if r.slopes and None not in r.slopes]
    )


def plastic_vs_current(v):
    """Rows (model, test, current (mean, std, n), plastic (mean, std, n), mean paired difference [%] or None, pairs)."""
    rows = []
    for (model, _, plastic), (_, _, current) in zip(PLASTIC, [s for s in SETS if s[1] == "bilinear"]):
        for test in TESTS:
            key = STRENGTH[test][2]
            c, p = ({r.seed: r.result.get(key) for r in v.select(f, test)} for f in (current, plastic))
            pairs = [100 * (p[s] / c[s] - 1) for s in sorted(set(c) & set(p)) if c[s] and p[s] is not None]
            rows.append(
                (
                    model,
                    test,
                    stats(c.values()),
                    stats(p.values()),
                    statistics.mean(pairs) if pairs else None,
                    len(pairs),
                )
            )
    return rows


def as_plastic(v):
    """The Validation with the 'plastic' runs of the bilinear law in place of the 'current' ones."""
    swap = {p[2]: c[2] for p, c in zip(PLASTIC, [s for s in SETS if s[1] == "bilinear"])}
    runs = [
        dataclasses.replace(r, folder=swap[r.folder]) if r.folder in swap else r
        for r in v.runs
        if r.folder not in swap.values()
    ]
    return Validation(v.root, runs, v.missing, v.brazilian_root)


def parse_sweeps(path):
    """{OUT name: (E [GPa], nu)} of the elastic-sweep table of a study page (rows `| flexible-kn1 | ... | E | nu |`);
    None if the page is not there or has no such table."""
    if not os.path.exists(path):
        return None
    rows = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if len(cells) == 7 and re.fullmatch(r"(flexible|rigid)-(kn|eta|nufe)[0-9.]+", cells[0]):
                rows[cells[0]] = (float(cells[5]), float(cells[6]))
    return rows or None


def wall_times(v):
    """{campaign: (sum of wall_time_s [s], runs found, jobs expected, sum of steps, runs from brazilian_runs)}."""
    out = {}
    jobs = expected(v.root, v.brazilian_root)
    for campaign, _ in CAMPAIGNS:
        runs = [r for r in v.runs if r.campaign == campaign]
        out[campaign] = (
            sum(r.result.get("wall_time_s") or 0.0 for r in runs),
            len(runs),
            sum(1 for j in jobs if j[1] == campaign),
            sum(r.result.get("steps") or 0 for r in runs),
            sum(1 for r in runs if r.root == "brazilian_runs"),
        )
    return out


# --- the runs described (markdown) ---------------------------------------------------------------------------


def set_runs(v, tests, laws=("brittle", "bilinear")):
    """The strengths of these tests in the SETS of these laws."""
    return [r for _, lw, f in SETS if lw in laws for t in tests for r in v.select(f, t)]


def rate_label(rate):
    return f"1/{SOURCE_RATE / rate:g} of the source's rate"


def loading_text(v):
    """The loading of the runs found, from their parameters: one line per kind of loading, with its tests."""
    kinds = collections.defaultdict(lambda: [set(), 0])
    for r in v.runs:
        p = r.params
        control, rate = p.get("control", "constant"), p.get("rate")
        text = f"`control='{control}'` at {rate_label(rate) if rate else 'an unrecorded rate'}"
        if control == "adaptive":
            after = p["after_peak"]
            text += (
                f": the fast pass at {p['fast']:g} ×, the slow pass at {p['slow']:g} × the rate, after the confirmed "
                f"peak {after:g} × ({rate_label(after * rate)})"
            )
        kinds[text][0].add(r.test)
        kinds[text][1] += 1
    return (
        "\n".join(
            f"* {', '.join(t for t in TESTS if t in tests)} ({n} runs): {text}" for text, (tests, n) in kinds.items()
        )
        or "* no run"
    )


def after_peak_values(v):
    """'8 × in these runs (params.after_peak)' of the adaptive runs found."""
    after = sorted({r.params["after_peak"] for r in v.runs if r.params.get("control") == "adaptive"})
    if not after:
        return "no run of the adaptive control here"
    return f"{', '.join(f'{x:g} ×' for x in after)} in these runs, `params.after_peak`"


def platens_text(v):
    laws = collections.Counter(r.params.get("platen_law") for r in v.runs if r.test == "brazilian")
    if not laws:
        return "No Brazilian run was found."
    used = ", ".join(
        f"`platen_law={law!r}` ({n} runs)" if law else f"not recorded ({n} runs)" for law, n in laws.items()
    )
    return (
        f"The Brazilian platen contacts: {used}; the material's own law at the platens is measured beside the "
        "cohesionless one in [studies/brazilian-platens.md](studies/brazilian-platens.md)."
    )


def moduli_text(v):
    """How the uniaxial runs' E and nu were measured (their modulus_method, the load at rest / the peak)."""
    runs = set_runs(v, ("uniaxial",))
    methods = collections.Counter(
        re.sub(r" \(\d+ % of the fast peak load\)$", "", r.result.get("modulus_method") or "not recorded") for r in runs
    )
    at = [r.result["modulus_range"][0] for r in runs if "secants" in (r.result.get("modulus_method") or "")]
    text = "; ".join(f"{m} ({n} runs)" for m, n in methods.items()) or "no uniaxial run"
    if at:
        text += f", the state at rest at {100 * min(at):.1f}–{100 * max(at):.1f} % of the peak load"
    lo, hi = (f"{100 * x:g}" for x in ELASTIC_RANGE)
    return f"{text} (the elastic range: {lo}–{hi} % of the peak, `vgcm.parameters.ELASTIC_RANGE`)"


def established(v):
    """(runs whose quasi_static.established is true, runs found)."""
    return sum(1 for r in v.runs if (r.result.get("quasi_static") or {}).get("established") is True), len(v.runs)


def evidence_table(v):
    """Per campaign and test: the runs, their quasi-static evidence and reference checks, the runs no strength."""
    lines = [
        "| campaign | test | runs | established | not established | no evidence | not a strength | reference check |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for campaign, _ in CAMPAIGNS:
        for test in TESTS:
            runs = [r for r in v.runs if r.campaign == campaign and r.test == test]
            if not runs:
                continue
            qs = [r.result.get("quasi_static") or {} for r in runs]
            refs = collections.Counter(
                q.get("reference", "not recorded") + (f": {q['why']}" if q.get("reference") == "unchecked" else "")
                for q in qs
            )
            lines.append(
                f"| {campaign} | {test} | {len(runs)} | {sum(q.get('established') is True for q in qs)} | "
                f"{sum(q.get('established') is False for q in qs)} | {sum('established' not in q for q in qs)} | "
                f"{sum(1 for r in runs if r.not_strength)} | "
                + "; ".join(f"{k} ({n})" for k, n in sorted(refs.items()))
                + " |"
            )
    return "\n".join(lines)


# --- the summary file ------------------------------------------------------------------------------------------


def relpath(v, r):
    return os.path.relpath(r.path, v.brazilian_root if r.root == "brazilian_runs" else v.root)


def run_record(v, r):
    """The figures of one run the page uses, and where it came from (a row of the summary file)."""
    d, p = r.result, r.params
    qs, ctl = d.get("quasi_static") or {}, d.get("control") or {}
    inc, inc_bound = increment(r)
    return {
        "set": r.folder,
        "seed": r.seed,
        "test": r.test,
        "confinement": 0.0 if r.test == "uniaxial" else d.get("confinement"),
        "root": r.root,
        "path": relpath(v, r),
        "strength": d.get(STRENGTH[r.test][2]),
        "peak_strain": d.get("peak_strain"),
        **{k: d.get(k) for k in MODULI},
        "modulus_method": d.get("modulus_method"),
        "steps": d.get("steps"),
        "wall_time_s": d.get("wall_time_s"),
        "stop": d.get("stop"),
        "confirmed_peak": confirmed(r),
        "established": qs.get("established"),
        "reference": qs.get("reference"),
        "not_a_strength": r.not_strength,
        "control": {
            "control": p.get("control", "constant"),
            "rate": p.get("rate"),
            "after_peak": p.get("after_peak"),
            "peak_from": ctl.get("peak_from", 0),
            "hold_end": ctl.get("hold_end"),
            "fallbacks": len(ctl.get("fallbacks") or []),
        },
        "post_peak_ratio": r.post_peak,
        "post_peak_ratio_above": r.post_peak_above,
        "post_peak_increment": inc,
        "post_peak_increment_is_bound": inc_bound,
        "slopes": list(r.slopes) if r.slopes else None,
        "slopes_in_fast_pass": r.slopes_fast,
    }


def stat_record(s):
    return {"mean": s[0], "std": s[1], "n": s[2]}


#: the figures of a seed's envelope fits the page averages: (fit, key)
FIT_FIGURES = (
    ("free", "c"),
    ("free", "phi_deg"),
    ("free", "intercept"),
    ("anchored", "c"),
    ("anchored", "phi_deg"),
    ("hb", "hb_m"),
)


def statistics_record(v):
    """The statistics the page shows, per set (the 'plastic' folders too): QUANTITIES, the post-peak ratios and
    increments, the slopes; per set of SETS the envelope's levels, each seed's points, fits and their statistics."""
    out = {}
    for model, law, folder in SETS + PLASTIC:
        slopes = [r.slopes for r in v.select(folder, "uniaxial") if r.slopes and None not in r.slopes]
        out[folder] = {
            "quantities": {q[0]: stat_record(stats(quantity(v, folder, q[0]))) for q in QUANTITIES},
            "post_peak_ratio": {
                t: dict(zip(("mean", "std", "n", "censored", "above"), post_peak(v, folder, t))) for t in TESTS
            },
            "post_peak_increment": {
                t: dict(zip(("mean", "is_lower_bound"), post_peak_increment(v, folder, t))) for t in TESTS
            },
            "slopes": {
                f"E_{100 * lo:g}_{100 * hi:g}": stat_record(stats([x[i] for x in slopes]))
                for i, (lo, hi) in enumerate(SLOPE_RANGES)
            },
            "slope_change": stat_record(slope_change(v, folder)),
        }
        if (model, law, folder) not in SETS:
            continue
        fits = seed_fits(v, model, law, folder)
        out[folder]["sigma_1"] = {
            f"{mpa:g}": dict(zip(("mean", "std", "n"), envelope_level(v, model, law, folder, mpa)))
            for mpa in CONFINEMENTS_MPA
        }
        out[folder]["envelope"] = {
            "points": {s: envelope_points(v, model, law, folder, s) for s in SEEDS},
            "lower_bounds": {s: sorted(envelope_bounds(v, model, law, folder, s).items()) for s in SEEDS},
            "fits": fits,
            "statistics": {
                range_label(r): {
                    f"{kind}_{key}": stat_record(fit_stats(fits, range_label(r), kind, key))
                    for kind, key in FIT_FIGURES
                }
                for r in FIT_RANGES
            },
        }
    return out
