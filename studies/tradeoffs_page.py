# SPDX-License-Identifier: GPL-2.0-or-later
"""The trade-off page (docs/studies/tradeoffs-*.md) of an Analysis (studies.tradeoffs): the knob tables, what
the numbers say, the recommendations.  The prose is templates/tradeoffs.md (string.Template); this module makes
the measured parts.  Standard library only, but the prose quotes the Table-1 K_n (vgcm.TABLE1, the plugin's), so the
page is written under YADE: `build/bin/yade -n -x studies/scripts/tradeoffs.py FOLDER PAGE.md [--table TABLE]`."""

import os

from vgcm.loading import SOURCE_RATE
from vgcm.material import TABLE1

from .templates import fill
from .tradeoffs import (
    KNOB_SHORT,
    KNOB_TITLES,
    KNOBS,
    PICKED,
    PROFILES,
    QLABEL,
    QUANTITIES,
    SEEDS,
    SETUPS,
    TESTS,
    TIME_KNOBS,
    Analysis,
    batch_wall,
    change,
    cost,
    factor_text,
    knob_values,
    label,
    load,
    rates_text,
    run_time,
)


def fmt_stat(s, scale, dec):
    """'25.80 ± 0.09' of (mean, std, n) in units of scale; '(1 seed)' without a std, '—' without a mean."""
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
    head = (
        "| value | seeds (U/B) | cells (U/B) | steps U | run time U [s] | run time B [s] | time × baseline | "
        + " | ".join(q[2] for q in QUANTITIES)
        + " |"
    )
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
            cells += (
                " (flex. "
                + "/".join(
                    f"{x['flexible_cells'][0]:.0f}" if x["flexible_cells"][0] is not None else "—" for x in (u, b)
                )
                + ")"
            )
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
    return (
        f"rate {factor_text(setting['rate'])} the default ({rates_text(setting['rate'])}), α = {setting['damping']:g}, mass scaling "
        f"{'on' if setting['mass_scaling'] else 'off'}"
    )


def per_knob_table(a, picks):
    """The picks of each profile per knob (the time-integration knobs jointly), as a markdown table."""
    lines = [
        "| knob | reference | " + " | ".join(f"{name} (≤ {tol:g} %)" for name, tol in PROFILES) + " |",
        "|---|---|" + "---|" * len(PROFILES),
    ]
    for knob in PICKED:
        ref_label = a.reference("rate" if knob == "time" else knob)[0]
        cells = []
        for name, tol in PROFILES:
            p = picks[name].get(knob)
            if p is None:
                cells.append("— (no data)")
                continue
            r, e, ratio, ok = p
            txt = (
                time_label(r["setting"]) if knob == "time" else label(knob, r["value"])
            ) + f": {e:.1f} %, {ratio:.2f}× time"
            cells.append(txt if ok else f"none within {tol:g} %; closest: {txt}")
        title = (
            "Time integration (rate, α, mass scaling: every measured setting of the three)"
            if knob == "time"
            else KNOB_TITLES[knob]
        )
        lines.append(f"| {title} | {ref_label} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def combined_table(picks):
    """The picks of each profile as one combined setting (markdown table), and whether a pick is outside its
    profile's tolerance (marked (!))."""
    cols = ["model", "points", "grain", "rate", "damping", "mass_scaling", "flexible_band"]
    rows = [
        "| profile | "
        + " | ".join(KNOB_SHORT[k] for k in cols)
        + " | ≈ time × baseline | largest change vs reference |",
        "|---|" + "---|" * (len(cols) + 2),
    ]
    flagged = False
    for name, _tol in PROFILES:
        chosen = picks[name]
        vals, ratio, worst = [], 1.0, 0.0
        for k in cols:
            key = "time" if k in TIME_KNOBS else k
            if key not in chosen:
                vals.append("—")
                continue
            r, e, rt, ok = chosen[key]
            if key == "time":
                v = r["setting"][k]
                vals.append(
                    (factor_text(v) if k == "rate" else (("on" if v else "off") if k == "mass_scaling" else f"{v:g}"))
                    + ("" if ok else " (!)")
                )
            else:
                vals.append(label(k, r["value"]) + ("" if ok else " (!)"))
            flagged |= not ok
            if k not in TIME_KNOBS[1:]:
                ratio *= rt if rt else 1.0
                worst = max(worst, e)
        rows.append(f"| **{name}** | " + " | ".join(vals) + f" | {ratio:.2f} | {worst:.1f} % |")
    return "\n".join(rows), flagged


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
            parts.append(
                f"{label(knob, r['value'])}: {cost(s) / base_cost:.2f}× the time, largest change "
                f"{QLABEL[big[0]]} {big[1][0]:+.1f} %{' (resolved)' if big[1][1] else ' (within the seed scatter)'}"
            )
        if parts:
            out.append(f"* **{KNOB_TITLES[knob]}** vs the baseline — " + "; ".join(parts) + ".")
    out += rate_findings(a)
    return "\n".join(out)


def rate_findings(a):
    """Sentences on the rate convergence: change between consecutive measured rates, and how far the
    baseline is from the slowest rate (the bias carried by every knob measured at the baseline rate)."""
    rows = [r for r in a.knobs["rate"] if r["stats"]["uniaxial"]["n"] and r["stats"]["brazilian"]["n"]]
    rows.sort(key=lambda r: -r["value"][0])
    out = []
    if len(rows) >= 2:
        steps = []
        for r0, r1 in zip(rows, rows[1:]):
            ch = ", ".join(
                f"{QLABEL[k]} {change(r1['stats'][k], r0['stats'][k])[0]:+.1f} %"
                for k in ("peak_stress", "tensile_strength_indirect")
            )
            steps.append(f"{factor_text(r0['value'][0])} → {factor_text(r1['value'][0])}: {ch}")
        out.append("* **Rate convergence** (between consecutive measured rates): " + "; ".join(steps) + ".")
        slow = rows[-1]
        if not slow["baseline"]:
            ch = ", ".join(f"{QLABEL[k]} {change(a.base[k], slow['stats'][k])[0]:+.1f} %" for k, *_ in QUANTITIES)
            out.append(
                f"* **The baseline's rate bias**: the baseline (the default rates, {rates_text(1.0)}) against the "
                f"slowest rate ({factor_text(slow['value'][0])}: {rates_text(slow['value'][0])}): {ch}.  Every other knob is measured at the baseline rate, so its "
                "change of a rate-sensitive quantity includes its effect on this bias."
            )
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
        parts.append(
            f"the loading rate dominates both the cost and the error: {factor_text(fast['value'][0])} costs "
            f"{cost(fast['stats']) / cost(slow['stats']):.2f}× the time of {factor_text(slow['value'][0])} and "
            f"changes σ_c by {ch['peak_stress']:+.0f} % and σ_t,ind by {ch['tensile_strength_indirect']:+.0f} %"
        )
    p = a.pick_time(PROFILES[0][1])
    if p is not None and p[3]:
        parts.append(
            f"the cheapest time-integration setting within {PROFILES[0][1]:g} % of the slowest rate is "
            f"{time_label(p[0]['setting'])} ({p[1]:.1f} %, {p[2]:.2f}× the baseline's time)"
        )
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
        parts.append(
            f"the cheapest {what}, {label(knob, r['value'])}, costs "
            f"{cost(r['stats']) / base_cost:.2f}× the baseline's time but changes {QLABEL[k]} by {c:+.0f} %"
        )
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
    with open(table) as f:
        for ln in f:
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


def regenerate_cmd(setup):
    """The commands that make the page of a setup (SETUPS) from the repository root."""
    s = SETUPS[setup]
    return f"build/bin/yade-batch -j 2 {s['table']} && build/bin/yade -n -x studies/scripts/tradeoffs.py {s['out']} {s['page']} --table {s['table']}"


def results(a):
    """The measured tables: the baseline, then one section per knob (markdown, ending with a blank line)."""
    out = ["## Baseline", "", "| test | seeds | cells | steps | run time [s] |", "|---|---|---|---|---|"]
    for test in TESTS:
        t = a.base[test]
        if t["n"]:
            out.append(
                f"| {test} | {t['n']} | {t['cells'][0]:.0f} | {t['steps'][0]:.0f} | {fmt_stat(t['time'], 1, 1)} |"
            )
        else:
            out.append(f"| {test} | **missing** | | | |")
    out += [
        "",
        "| " + " | ".join(q[2] for q in QUANTITIES) + " |",
        "|" + "---|" * len(QUANTITIES),
        "| " + " | ".join(fmt_stat(a.base[k], sc, dec) for k, _, _, sc, dec in QUANTITIES) + " |",
        "",
    ]
    for knob in KNOBS:
        out += [f"## {KNOB_TITLES[knob]}", "", knob_table(a, knob), ""]
    return "\n".join(out)


def appendix(a, table):
    """The unclassified runs and the missing lines of the table, as sections (empty if there are none)."""
    out = []
    if a.other:
        out += [
            "## Unclassified runs",
            "",
            "Runs whose parameters are not one knob away from the baseline (ignored):",
            "",
        ]
        out += [f"* {d['_folder']}/{d['test']}.json" for d in a.other] + [""]
    miss = missing(a, table)
    if miss:
        out += [
            "## Missing runs",
            "",
            f"{len(miss)} lines of `{table}` have no finished JSON (marked **missing** / "
            "**incomplete** in the tables above):",
            "",
        ]
        out += [f"* {m}" for m in miss] + [""]
    return "".join(ln + "\n" for ln in out)


def measured(a, folder, table=None):
    """The parts of the page that come from the runs (the template's fields besides those of `render`)."""
    bp = a.bp
    cpu = sum(run_time(d) for d in a.runs)
    wall = batch_wall(a.runs)
    picks = a.profile_picks()
    combined, flagged = combined_table(picks)
    return dict(
        folder=folder,
        wall_note=(
            f"; this page's batch took {wall / 60:.0f} min of wall time on a 2-core machine, from the first "
            "run's start to the last one's end"
            if wall
            else ""
        ),
        page_cmd=regenerate_cmd(a.setup)
        if a.setup
        else f"build/bin/yade -n -x studies/scripts/tradeoffs.py {folder} PAGE.md",
        setup_text="the " + a.setup + " table" if a.setup else "an unrecognised baseline",
        runs_text=f"{len(a.runs)} finished runs"
        + (f", {cpu / 60:.1f} CPU minutes in all (runs without their specimens)" if cpu else ""),
        baseline=(
            f"model {bp['model']}, law {bp['law']}, {bp['points']} Lobatto points, D {bp['dmin'] * 1e3:g}–"
            f"{bp['dmax'] * 1e3:g} mm, damping α = {bp['damping']:g}, mass scaling {'on' if bp['mass_scaling'] else 'off'}"
        ),
        specimen=f"{bp['width'] * 1e3:g} × {bp['height'] * 1e3:g} mm, Brazilian disc D {bp['diameter'] * 1e3:g} mm",
        results=results(a),
        findings=findings(a) or "(no finished runs besides the baseline)",
        in_short=in_short(a),
        per_knob=per_knob_table(a, picks),
        combined=combined,
        flagged="\n(!) no measured value within the tolerance: the closest one." if flagged else "",
        appendix=appendix(a, table),
    )


def kpa_per_m(kn):
    """K_n [Pa/m] as the source writes it: '211.56e8' (kPa/m)."""
    return f"{kn / 1e3 / 1e8:g}e8"


def render(fields):
    """The page: templates/tradeoffs.md filled with the measured fields and those of the definitions."""
    sizes = []
    for name, s in SETUPS.items():
        b = s["base"]
        sizes.append(
            f"| {name} | {b['width'] * 1e3:g} × {b['height'] * 1e3:g} mm, disc D {b['diameter'] * 1e3:g} mm | "
            f"`{s['table']}` | `{s['out']}` | {s['page']} |"
        )
    values = []
    for knob in KNOBS:
        keys = KNOBS[knob][0]
        fb, rb = (label(knob, tuple(dict(SETUPS[n]["base"], rate=1.0)[k] for k in keys)) for n in ("full", "reduced"))
        values.append(f"| {KNOB_TITLES[knob]} | {', '.join(label(knob, v) for v in knob_values(knob))} | {fb} | {rb} |")
    mantissa, exponent = f"{SOURCE_RATE:e}".split("e")
    return fill(
        "tradeoffs.md",
        dict(
            fields,
            sizes="\n".join(sizes),
            knob_values="\n".join(values),
            seeds=", ".join(map(str, SEEDS)),
            default_rates=rates_text(1.0),
            source_rate=f"{float(mantissa):g}e{int(exponent)}",
            tolerances=", ".join(f"{name} {tol:g} %" for name, tol in PROFILES),
            kn_flexible=kpa_per_m(TABLE1["flexible-brittle"]["kn"]),
            kn_rigid=kpa_per_m(TABLE1["rigid-brittle"]["kn"]),
        ),
    )


def document(a, folder, table=None):
    """The page (markdown) of an Analysis of the runs under folder; table: its yade-batch table (lists the missing)."""
    return render(measured(a, folder, table))


def write_page(folder, dest=None, table=None):
    """Analyse the runs under folder and write their page to dest (default FOLDER/tradeoffs.md); returns (dest, text)."""
    runs = load(folder)
    if not runs:
        raise SystemExit(f"no */uniaxial.json or */brazilian.json under {folder}")
    dest = dest or os.path.join(folder, "tradeoffs.md")
    text = document(Analysis(runs), folder, table)
    os.makedirs(os.path.dirname(dest) or ".", exist_ok=True)
    with open(dest, "w") as f:
        f.write(text)
    return dest, text
