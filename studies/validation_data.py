# SPDX-License-Identifier: GPL-2.0-or-later
"""The measured part of the validation page (studies.validation): the runs of the two campaigns, read and
checked against their paths, their curve measures (post-peak ratio, pre-peak slopes), the seed statistics, the
envelope points and fits, the two readings' differences, the sweep table of studies/table1-campaign.md, the wall
times.  Needs numpy and scipy (vgcm.macro), not YADE.

Inputs, one folder per job, each with <test>.json and <test>.csv:
    RUNS/damage-readings/<set>/s<seed>/<test>/        SETS and PLASTIC, TESTS, SEEDS (biaxial at 10 MPa)
    RUNS/validation-envelopes/<model>-<law>/s1/biaxial-<MPa>/   the envelope's other confinements (ENVELOPE_MPA)
Missing runs are left out and counted (n per cell)."""

import dataclasses
import json
import math
import os
import re
import statistics
from types import SimpleNamespace

from vgcm import macro
from vgcm.loading import peak_skip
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
CAMPAIGNS = (
    ("damage-readings", "scripts/tables/damage-readings.txt"),
    ("validation-envelopes", "scripts/tables/validation-envelopes.txt"),
)
#: (name, test, JSON key, scale, decimals, column head)
QUANTITIES = (
    ("E", "uniaxial", "E", 1e9, 2, "E [GPa]"),
    ("nu", "uniaxial", "nu", 1, 3, "ν"),
    ("sigma_c", "uniaxial", "peak_stress", 1e6, 1, "σ_c [MPa]"),
    ("sigma_t_dir", "tension", "tensile_strength_direct", 1e6, 2, "σ_t,dir [MPa]"),
    ("sigma_t_ind", "brazilian", "tensile_strength_indirect", 1e6, 2, "σ_t,ind [MPa]"),
    ("sigma_1", "biaxial", "peak_stress", 1e6, 1, f"σ_1 at {BIAXIAL_MPA} MPa [MPa]"),
)
STRENGTH = {q[1]: q for q in QUANTITIES if q[0] not in ("E", "nu")}
#: the post-peak ratio's load level (the lab tests' Loading.stop_fraction: the deepest drop they record)
FRACTION = 0.7
#: a post-peak ratio below this is a sudden drop: 30 % of the load lost within a quarter of the peak strain
SUDDEN = 0.25
#: the pre-peak slopes: regression ranges (fractions of the peak load), and the change below which it is one slope
SLOPE_RANGES = ((0.05, 0.25), (0.25, 0.60))
SINGLE_SLOPE = 0.05
#: the elastic sweeps' page (relative to the page's folder) and the change of E that counts as none (nu_fe sweep)
SWEEP_PAGE = "studies/table1-campaign.md"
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
    slopes: tuple = None  # uniaxial: the regression moduli over SLOPE_RANGES [Pa]
    peak_in_curve: bool = False  # the CSV shows the first-peak rule's drop after a maximum (a confirmed peak)


@dataclasses.dataclass
class Validation:
    """The runs found under RUNS, and the expected JSON paths that are missing."""

    root: str
    runs: list = dataclasses.field(default_factory=list)
    missing: list = dataclasses.field(default_factory=list)

    def select(self, folder=None, test=None, seed=None, campaign="damage-readings"):
        return [
            r
            for r in self.runs
            if r.campaign == campaign
            and (folder is None or r.folder == folder)
            and (test is None or r.test == test)
            and (seed is None or r.seed == seed)
        ]


def read_curve(path, test):
    """(strain, load) of a CSV curve: eps_a and load (tension: -eps_a), Brazilian: eps_a and P."""
    c = read_curves(path)
    if not c:
        return [], []
    sign = -1.0 if test == "tension" else 1.0
    return [sign * e for e in c["eps_a"]], c["P" if test == "brazilian" else "load"]


def curve_measures(strain, load, loading, with_slopes=False):
    """(post_peak, post_peak_above, slopes or None) of a curve; loading: the run's peak_drop, ramp_steps and
    sample_every (the peak rule, vgcm.loading.peak_skip)."""
    drop, skip = (
        loading["peak_drop"],
        peak_skip(SimpleNamespace(**{k: loading[k] for k in ("ramp_steps", "sample_every")})),
    )
    ratio = macro.post_peak_ratio(strain, load, FRACTION, drop, skip)
    above = None
    if ratio is None:
        e_p = macro.peak(strain, load, drop, skip)[1]
        above = (strain[-1] - e_p) / e_p if e_p else None
    if not with_slopes:
        return ratio, above, None
    slopes = []
    for lo, hi in SLOPE_RANGES:
        try:
            slopes.append(macro.elastic_moduli(strain, load, lo=lo, hi=hi, skip=skip, drop=drop)[0])
        except ValueError:
            slopes.append(None)
    return ratio, above, tuple(slopes)


def load_run(path, campaign, folder, model, law, seed, test, confinement):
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
    run = Run(path, campaign, folder, model, law, seed, test, d)
    csv_path = path[: -len(".json")] + ".csv"
    strain, load = read_curve(csv_path, test) if os.path.exists(csv_path) else ([], [])
    if len(strain) > 2:
        loading = d.get("loading") or p
        run.post_peak, run.post_peak_above, run.slopes = curve_measures(strain, load, loading, test == "uniaxial")
        skip = peak_skip(SimpleNamespace(**{k: loading[k] for k in ("ramp_steps", "sample_every")}))
        fp = macro.FirstPeak(loading["peak_drop"], skip)
        run.peak_in_curve = any(fp.add(v, abs(e)) for v, e in zip(load, strain))
    return run


def expected(root):
    """(path, campaign, folder, model, law, seed, test, confinement [Pa] or None) of every job of both campaigns."""
    jobs = []
    for model, law, folder in SETS + PLASTIC:
        for seed in SEEDS:
            for test in TESTS:
                jobs.append(
                    (
                        os.path.join(root, "damage-readings", folder, f"s{seed}", test, f"{test}.json"),
                        "damage-readings",
                        folder,
                        model,
                        law,
                        seed,
                        test,
                        BIAXIAL_MPA * 1e6 if test == "biaxial" else None,
                    )
                )
    for model, law, _ in SETS:
        for mpa in ENVELOPE_MPA:
            jobs.append(
                (
                    os.path.join(
                        root, "validation-envelopes", f"{model}-{law}", "s1", f"biaxial-{mpa}", "biaxial.json"
                    ),
                    "validation-envelopes",
                    f"{model}-{law}",
                    model,
                    law,
                    1,
                    "biaxial",
                    mpa * 1e6,
                )
            )
    return jobs


def collect(root):
    """The Validation of the runs under root (both campaigns; missing JSONs listed)."""
    v = Validation(root)
    for job in expected(root):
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
    """The values of a QUANTITIES name over the seeds of a set, in seed order."""
    _, test, key, _, _, _ = next(q for q in QUANTITIES if q[0] == name)
    return [r.result.get(key) for r in sorted(v.select(folder, test), key=lambda r: r.seed)]


def envelope_runs(v, model, law, folder):
    """Seed 1's runs of the envelope: [(sigma_3 [Pa], Run)], sorted: the uniaxial run, the 10 MPa biaxial run, the
    envelope runs."""
    runs = [(0.0, r) for r in v.select(folder, "uniaxial", 1)]
    runs += [(r.result["confinement"], r) for r in v.select(folder, "biaxial", 1)]
    runs += [
        (r.result["confinement"], r) for r in v.select(f"{model}-{law}", "biaxial", 1, campaign="validation-envelopes")
    ]
    return sorted(runs, key=lambda x: x[0])


def confirmed(run):
    """Did the run find its peak (a drop after it), or stop on the strain limit or step budget with its largest load
    only (vgcm.stops.no_peak_in: a lower bound of the strength)?  A strain-limit stop whose curve shows the drop has its
    peak, whether or not its stop reason says after_peak."""
    return not no_peak_in(run.result) or run.peak_in_curve


def envelope_points(v, model, law, folder):
    """Seed 1's (sigma_3, sigma_1) [Pa] of the runs with a confirmed peak, sorted."""
    return [(s3, r.result["peak_stress"]) for s3, r in envelope_runs(v, model, law, folder) if confirmed(r)]


def envelope_bounds(v, model, law, folder):
    """Seed 1's {sigma_3: largest sigma_1} [Pa] of the runs without a confirmed peak (lower bounds, left out of the fits)."""
    return {s3: r.result["peak_stress"] for s3, r in envelope_runs(v, model, law, folder) if not confirmed(r)}


def envelope_fits(points):
    """The fits of seed 1's envelope [(sigma_3, sigma_1)]: dict free, anchored (vgcm.macro Mohr-Coulomb; the anchor
    and Hoek-Brown's sigma_c: the peak at sigma_3 = 0), hb (Hoek-Brown m), each a fit dict or a str (why not)."""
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
        try:
            out[name] = fit()
        except ValueError as err:
            out[name] = str(err)
    return out


def post_peak(v, folder, test):
    """(mean, std, n, censored, above): the post-peak ratio over the seeds; censored runs never fell to FRACTION x the
    peak, with `above` the smallest lower bound among them; mean is then a lower bound (they count at their bounds)."""
    runs = v.select(folder, test)
    done = [r.post_peak for r in runs if r.post_peak is not None]
    cens = [r.post_peak_above for r in runs if r.post_peak is None and r.post_peak_above is not None]
    m, sd, n = stats(done + cens)
    return m, sd, n, len(cens), (min(cens) if cens else None)


def post_peak_increment(v, folder, test):
    """Mean over the seeds of the post-peak strain increment (ratio x the strain at the peak; constant loading
    rate: proportional to the time from the peak to FRACTION x peak), and whether it is a lower bound."""
    vals, bound = [], False
    for r in v.select(folder, test):
        x = r.post_peak if r.post_peak is not None else r.post_peak_above
        if x is not None and r.result.get("peak_strain"):
            vals.append(x * r.result["peak_strain"])
            bound |= r.post_peak is None
    return (statistics.mean(vals) if vals else None), bound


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
    return Validation(v.root, runs, v.missing)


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
    """{campaign: (sum of wall_time_s [s], runs found, jobs expected)}."""
    out = {}
    for campaign, _ in CAMPAIGNS:
        runs = [r for r in v.runs if r.campaign == campaign]
        n_jobs = sum(1 for j in expected(v.root) if j[1] == campaign)
        out[campaign] = (sum(r.result.get("wall_time_s") or 0.0 for r in runs), len(runs), n_jobs)
    return out
