# SPDX-License-Identifier: GPL-2.0-or-later
"""docs/tradeoffs.md from an Analysis of scripts/tradeoffs.py: the knob tables, what the numbers say, the
recommendations.  Plain python3, standard library only; called by `python3 scripts/tradeoffs.py FOLDER OUT.md`."""
import os
from datetime import datetime, timezone

from tradeoffs import (KNOB_SHORT, KNOB_TITLES, KNOBS, PROFILES, QUANTITIES, SEEDS, SETUPS, TESTS, TIME_KNOBS, change,
                       cost, factor_text, knob_values, label, rates_text, run_time)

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
    return (f"rate {factor_text(setting['rate'])} the default ({rates_text(setting['rate'])}), α = {setting['damping']:g}, mass scaling "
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
                vals.append((factor_text(v) if k == "rate" else (("on" if v else "off") if k == "mass_scaling" else f"{v:g}"))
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
            steps.append(f"{factor_text(r0['value'][0])} → {factor_text(r1['value'][0])}: {ch}")
        out.append("* **Rate convergence** (between consecutive measured rates): " + "; ".join(steps) + ".")
        slow = rows[-1]
        if not any(r["baseline"] for r in [slow]):
            ch = ", ".join(f"{QLABEL[k]} {change(a.base[k], slow['stats'][k])[0]:+.1f} %" for k, *_ in QUANTITIES)
            out.append(f"* **The baseline's rate bias**: the baseline (the default rates, {rates_text(1.0)}) against the "
                       f"slowest rate ({factor_text(slow['value'][0])}: {rates_text(slow['value'][0])}): {ch}.  Every other knob is measured at the baseline rate, so its "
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
        parts.append(f"the loading rate dominates both the cost and the error: {factor_text(fast['value'][0])} costs "
                     f"{cost(fast['stats']) / cost(slow['stats']):.2f}× the time of {factor_text(slow['value'][0])} and "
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
    name of the folder the JSON lies in, so the table's relative OUT matches a run made from elsewhere or
    copied in from another batch with the same parameters)."""
    if not table or not os.path.exists(table):
        return []
    have = {(d.get("_folder") or os.path.basename(str(d["params"]["OUT"]).rstrip("/")), d["test"]) for d in a.runs}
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
  setting once against the publication one.  `scripts/tradeoffs_check.py` does that for the profiles
  of the full-size page (docs/tradeoffs-full.md; give it runs/tradeoffs-reduced for the half-size
  page's): it runs each combined setting as one, and the baseline, on the reduced and on the
  full-size specimens (docs/tradeoffs-check.md).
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
  reference is the slowest *measured*; the defaults were chosen by the quasi-static check on the full
  specimen (docs/protocols.md, seeds 1–3: halving them moves the mean σ_c by −1.6 % and σ_t,ind by
  −0.4 %), and the rate table above repeats that check on the reduced specimens.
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


def batch_wall(runs):
    """Wall seconds of a batch: the last run's end (its JSON's file time) minus the first run's start
    (file time - wall_time_s); None without runs."""
    if not runs:
        return None
    return max(d["_mtime"] for d in runs) - min(d["_mtime"] - d.get("wall_time_s", 0.0) for d in runs)


def document(a, folder, table=None):
    s = SETUPS.get(a.setup, {})
    bp = a.bp
    per_knob, combined, _ = recommendations(a)
    miss = missing(a, table)
    cpu = sum(run_time(d) for d in a.runs)
    wall = batch_wall(a.runs)
    reduced_cmd, full_cmd = (f"build/bin/yade-batch -j 2 {SETUPS[n]['table']} && "
                             f"python3 scripts/tradeoffs.py {SETUPS[n]['out']} {SETUPS[n]['page']} --table {SETUPS[n]['table']}"
                             for n in ("reduced", "full"))
    out = [
        "<!-- SPDX-License-Identifier: GPL-2.0-or-later -->",
        "<!-- The speed/accuracy trade-offs of the lab tests, generated by scripts/tradeoffs.py: do not edit by hand. -->",
        "# Speed against accuracy: what each knob costs and changes",
        "",
        "Regenerate this page (from the repository root"
        + (f"; this page's batch took {wall / 60:.0f} min of wall time on this 2-core machine, from the first run's "
           "start to the last one's end" if wall else "") + "):",
        "",
        "```sh", reduced_cmd, "```", "",
        "The full-size variant (80 × 160 mm, D 80 mm disc; about 8× the reduced batch: 6.0 CPU hours for its 102 runs, "
        "~3 hours on 2 cores on the machine of 2026-12-16, where a flexible uniaxial run at the default 1/64 takes 4.7 min "
        "of CPU; its page, "
        "docs/tradeoffs-full.md, lists the lines that have not run; `--lines` of yade-batch runs a part of the table):",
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
        f"{'on' if bp['mass_scaling'] else 'off'}, flexible cells everywhere, each test at its library default rate "
        f"({rates_text(1.0)} of the source's 6.25e-7 m/step: `vgcm.protocols.RATE`, `BRAZILIAN_RATE`), specimen "
        f"{bp['width'] * 1e3:g} × {bp['height'] * 1e3:g} mm, Brazilian disc D {bp['diameter'] * 1e3:g} mm.",
        "",
        "The two tables (`scripts/tables/tradeoffs.txt`, full size; `scripts/tables/tradeoffs-reduced.txt`, half size):",
        "",
        "| knob | values | full-size baseline | reduced baseline |",
        "|---|---|---|---|",
    ]
    for knob in KNOBS:
        vals = ", ".join(label(knob, v) for v in knob_values(knob))
        keys = KNOBS[knob][0]
        fb, rb = (label(knob, tuple(dict(SETUPS[n]["base"], rate=1.0)[k] for k in keys)) for n in ("full", "reduced"))
        out.append(f"| {KNOB_TITLES[knob]} | {vals} | {fb} | {rb} |")
    out += ["", "Both tables run each test at its default rate; the rate knob multiplies both defaults by the same "
            "factor.  The reduced table has a quarter of the cells.  How far a run is from quasi-static depends on the "
            "rate per step, hardly on the specimen size (the strain added per wave transit is the rate per step times "
            "the steps per metre of a transit, a constant): 1/16 → 1/64 lowers the flexible σ_c by 6.8 % on the full "
            "specimen (docs/protocols.md, 142.8 → 133.0 MPa) and by about as much on the reduced one (earlier batch at "
            "1/16).  The slowest rate of a table is the reference of the time-integration knobs.  Each table has one "
            "line per (knob value, seed, test); "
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


