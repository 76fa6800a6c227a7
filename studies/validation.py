# SPDX-License-Identifier: GPL-2.0-or-later
"""The validation page (docs/validation.md) and its summary file (docs/validation.json): the model's results at the
Table-1 parameters, from two finished campaigns at the default control and rates, against the source's
qualitative findings (formulation §10).  The prose is templates/validation.md; this module and validation_data
make the measured parts.  Needs numpy and scipy (vgcm.macro), not YADE.

    yade -n -x studies/scripts/validation.py runs=RUNS out=docs/validation.md code=CODE physics=ID
        [brazilian_runs=ROOT] [brazilian_code=CODE]

The runs and what is measured on them: studies.validation_data; here the verdicts on the findings, the
tables, the page and the summary file."""

import json
import os
import re
import statistics

from .templates import fill
from .validation_data import (  # the measured part
    BIAXIAL_MPA,
    CAMPAIGNS,
    CONFINEMENTS_MPA,
    E_FLAT,
    ENVELOPE_MPA,
    FIT_FIGURES,
    FIT_RANGES,
    FRACTION,
    PLASTIC,
    QUANTITIES,
    SEEDS,
    SETS,
    SINGLE_SLOPE,
    SLOPE_RANGES,
    STRENGTH,
    SUDDEN,
    SWEEP_PAGE,
    TESTS,
    after_peak_values,
    as_plastic,
    collect,
    envelope_bounds,
    envelope_level,
    envelope_points,
    established,
    evidence_table,
    expected,
    fit_stats,
    loading_text,
    moduli_text,
    parse_sweeps,
    plastic_vs_current,
    platens_text,
    post_peak,
    post_peak_increment,
    quantity,
    range_label,
    run_record,
    seed_fits,
    set_runs,
    slope_change,
    statistics_record,
    stats,
    wall_times,
)

# --- the source's findings -----------------------------------------------------------------------------------


def verdict(parts):
    """'reproduced', 'not reproduced' or 'not checked here' of [(label, True / False / None)]; a mix names the labels."""
    names = (("reproduced", True), ("not reproduced", False), ("not checked here", None))
    present = [(name, [lab for lab, ok in parts if ok is key]) for name, key in names]
    present = [(name, labs) for name, labs in present if labs]
    if not present:
        return "not checked here"
    if len(present) == 1:
        return present[0][0]
    return "; ".join(f"{name} ({', '.join(labs)})" for name, labs in present)


def greater(a, b):
    """Is a > b, for (value, is_lower_bound) pairs?  None when undecided (no value, or a bound on the wrong side)."""
    (x, xb), (y, yb) = a, b
    if x is None or y is None or (xb and yb):
        return None
    if x > y:
        return True if not yb else None
    return False if not xb else None


def _mpa(x, dec=2):
    return "—" if x is None else f"{x / 1e6:.{dec}f}"


def _pp(s):
    """(mean, std, n, censored, above) of `post_peak` -> (value, is_lower_bound)."""
    return s[0], s[3] > 0


def _pp_text(s):
    m, sd, n, cens, above = s
    if not n:
        return "— (0)"
    text = ("≥ " if cens else "") + f"{m:.3f}" + (f" ± {sd:.3f}" if sd is not None and not cens else "") + f" ({n})"
    return text + (f", {cens} > {above:.2f}" if cens else "")


def _pct(s):
    m, sd, n = s
    return "— (0)" if not n else f"{100 * m:+.1f}" + (f" ± {100 * sd:.1f}" if sd is not None else "") + f" % ({n})"


def folder_of(model, law):
    return next(f for m, lw, f in SETS if (m, lw) == (model, law))


def after_peak_note(v, tests, laws=("brittle", "bilinear")):
    """' (the post-peak branch at 8 × the rate)' of the adaptive runs of these tests (their params.after_peak),
    '' without one."""
    after = sorted(
        {r.params.get("after_peak") for r in set_runs(v, tests, laws) if r.params.get("control") == "adaptive"}
    )
    return f" (the post-peak branch at {', '.join(f'{x:g} ×' for x in after)} the rate)" if after else ""


def finding_slopes(v):
    parts, ev = [], []
    for law in ("brittle", "bilinear"):
        fl, ri = slope_change(v, folder_of("flexible", law)), slope_change(v, folder_of("rigid", law))
        ok = None if not (fl[2] and ri[2]) else abs(fl[0]) <= SINGLE_SLOPE < abs(ri[0])
        parts.append((f"{law} law", ok))
        ev.append(f"{law}: rigid {_pct(ri)}, flexible {_pct(fl)}")
    runs = [r for r in set_runs(v, ("uniaxial",)) if r.slopes and None not in r.slopes]
    fast = sorted({r.params.get("fast") for r in runs if r.slopes_fast})
    at = f", at {', '.join(f'{x:g} ×' for x in fast)} the rate" if fast else ""
    where = f" ({sum(1 for r in runs if r.slopes_fast)} of {len(runs)} on the fast pass{at})" if runs else ""
    return parts, f"E(25–60 %) / E(5–25 %) − 1 of the uniaxial curves below the peak{where}: " + "; ".join(ev)


def finding_flexible_ductile(v):
    parts, ev = [], []
    for test in TESTS:
        fl, ri = post_peak(v, "flexible-brittle", test), post_peak(v, "rigid-brittle", test)
        parts.append((test, greater(_pp(fl), _pp(ri))))
        ev.append(f"{test} {_pp_text(fl)} vs {_pp_text(ri)}")
    return parts, "post-peak ratio, flexible vs rigid (brittle law): " + "; ".join(ev)


def finding_tensile(v, law):
    """σ_t,ind vs σ_t,dir per model and seed: < wanted with the brittle law, ≥ with the bilinear one."""
    parts, ev = [], []
    want = (lambda i, d: i < d) if law == "brittle" else (lambda i, d: i >= d)
    for model in ("flexible", "rigid"):
        f = folder_of(model, law)
        ind = {r.seed: r.result.get("tensile_strength_indirect") for r in v.select(f, "brazilian")}
        dr = {r.seed: r.result.get("tensile_strength_direct") for r in v.select(f, "tension")}
        seeds = [s for s in sorted(set(ind) & set(dr)) if ind[s] is not None and dr[s] is not None]
        oks = [want(ind[s], dr[s]) for s in seeds]
        parts.append((model, all(oks) if seeds else None))
        pairs = ", ".join(f"s{s} {_mpa(ind[s])} {'<' if ind[s] < dr[s] else '≥'} {_mpa(dr[s])}" for s in seeds)
        ev.append(f"{model}: {pairs or 'no seed with both tests'} ({sum(oks)} of {len(seeds)} seeds)")
    return parts, "σ_t,ind vs σ_t,dir [MPa] per seed: " + "; ".join(ev)


def finding_envelope(v):
    """σ_1 at each confinement, mean over the seeds, flexible vs rigid (bilinear law); a run without a confirmed
    peak counts at its largest load (the mean is then a lower bound)."""
    parts, ev = [], []
    for mpa in CONFINEMENTS_MPA:
        a, b = (
            envelope_level(v, m, "bilinear", folder_of(m, "bilinear"), mpa, bounds=True) for m in ("flexible", "rigid")
        )
        parts.append((f"{mpa:g} MPa", greater((a[0], a[3] > 0), (b[0], b[3] > 0))))
        txt = [("≥ " if x[3] else "") + f"{_mpa(x[0], 1)} ({x[2]})" for x in (a, b)]
        ev.append(f"{mpa:g} MPa {txt[0]} vs {txt[1]}")
    return parts, "σ_1 of the bilinear law, flexible vs rigid, mean over the seeds (n) [MPa]: " + "; ".join(ev)


def finding_sudden(v):
    parts, ev = [], []
    for test in ("uniaxial", "biaxial", "tension"):
        for model in ("flexible", "rigid"):
            s = post_peak(v, folder_of(model, "bilinear"), test)
            b = post_peak(v, folder_of(model, "brittle"), test)
            ok = None if not s[2] else (s[0] < SUDDEN if not s[3] else (False if s[0] >= SUDDEN else None))
            parts.append((f"{model} {test}", ok))
            ev.append(f"{model} {test} {_pp_text(s)} (brittle law {_pp_text(b)})")
    return parts, f"post-peak ratio of the bilinear law, sudden below {SUDDEN:g}: " + "; ".join(ev)


def finding_slower(v):
    parts, ev = [], []
    for test in ("uniaxial", "biaxial", "tension"):
        for model in ("flexible", "rigid"):
            bi, br = (
                post_peak_increment(v, folder_of(model, "bilinear"), test),
                post_peak_increment(v, folder_of(model, "brittle"), test),
            )
            parts.append((f"{model} {test}", greater(bi, br)))
            txt = [("—" if x is None else ("≥ " if lb else "") + f"{1e3 * x:.3f}") for x, lb in (bi, br)]
            ev.append(f"{model} {test} {txt[0]} vs {txt[1]}")
    return parts, f"strain from the peak to {FRACTION:g} × peak [10⁻³], bilinear vs brittle law: " + "; ".join(ev)


def _series(rows, prefix):
    """(x, E, nu) of the sweep rows named prefix<x>, sorted by x."""
    pts = [(float(k[len(prefix) :]), e, nu) for k, (e, nu) in rows.items() if k.startswith(prefix)]
    return sorted(pts)


def finding_sweep_e(rows):
    if rows is None:
        return [("sweeps", None)], f"no elastic-sweep table in {SWEEP_PAGE}"
    parts, ev = [], []
    for key, label in (("kn", "K_n"), ("eta", "η")):
        fl, ri = _series(rows, f"flexible-{key}"), _series(rows, f"rigid-{key}")
        if len(fl) < 2 or len(ri) < 2:
            parts.append((label, None))
            continue
        gf, gr = fl[-1][1] / fl[0][1], ri[-1][1] / ri[0][1]
        parts.append((label, gf < gr))
        ev.append(
            f"{label} {fl[0][0]:g} → {fl[-1][0]:g}{' × Table 1' if key == 'kn' else ''}: rigid {ri[0][1]:.2f} → "
            f"{ri[-1][1]:.2f} GPa (× {gr:.2f}), flexible {fl[0][1]:.2f} → {fl[-1][1]:.2f} GPa (× {gf:.2f})"
        )
    return parts, "E of the elastic sweeps: " + "; ".join(ev)


def finding_sweep_nu(rows):
    if rows is None:
        return [("sweeps", None)], f"no elastic-sweep table in {SWEEP_PAGE}"
    from vgcm.material import FE_DEFAULTS

    pts = _series(rows, "flexible-nufe")
    if "flexible-kn1" in rows:  # the default set: nu_fe of the inner mesh
        pts = sorted(pts + [(FE_DEFAULTS["fe_poisson"], *rows["flexible-kn1"])])
    if len(pts) < 2:
        return [("sweeps", None)], "fewer than two ν_fe in the sweep table"
    nus, es = [p[2] for p in pts], [p[1] for p in pts]
    spread = (max(es) - min(es)) / statistics.mean(es)
    parts = [("ν follows ν_fe", all(b > a for a, b in zip(nus, nus[1:]))), ("E independent of ν_fe", spread < E_FLAT)]
    ev = ", ".join(f"ν_fe {x:g}: ν {nu:.3f}, E {e:.2f} GPa" for x, e, nu in pts)
    return (
        parts,
        f"flexible model, elastic sweeps: {ev}; E spread {100 * spread:.1f} % (independent: below {100 * E_FLAT:g} %)",
    )


def findings(v, sweep_rows=None):
    """[(finding, verdict, evidence)] of formulation §10, in its order; a verdict judged on the post-peak branch
    says at which rate it was loaded."""
    sweep_note = f" (in the elastic sweeps of [{SWEEP_PAGE}]({SWEEP_PAGE}), not these runs)"
    compression = ("uniaxial", "biaxial", "tension")
    out = []
    for text, (parts, ev), note in (
        (
            "Rigid model: two slightly different slopes before the uniaxial peak; flexible model: a single one",
            finding_slopes(v),
            "",
        ),
        (
            "Brittle law: the flexible model is less brittle after the peak than the rigid one",
            finding_flexible_ductile(v),
            after_peak_note(v, TESTS, ("brittle",)),
        ),
        ("Brittle law: σ_t,ind < σ_t,dir (both models)", finding_tensile(v, "brittle"), ""),
        ("Bilinear law: σ_t,ind ≥ σ_t,dir (both models; rock-like)", finding_tensile(v, "bilinear"), ""),
        (
            "Flexible model's E much less sensitive to K_n and η than the rigid model's",
            finding_sweep_e(sweep_rows),
            sweep_note,
        ),
        ("Flexible model: ν follows ν_fe, E does not depend on ν_fe", finding_sweep_nu(sweep_rows), sweep_note),
        (
            "Bilinear law, same fracture energies: the flexible envelope lies above the rigid one",
            finding_envelope(v),
            "",
        ),
        (
            "Bilinear law: still a sudden drop after the peak (compression, biaxial, tension)",
            finding_sudden(v),
            after_peak_note(v, compression, ("bilinear",)),
        ),
        (
            "Bilinear law: slows the rupture down (vs the brittle law)",
            finding_slower(v),
            after_peak_note(v, compression),
        ),
    ):
        vd = verdict(parts)
        out.append((text, vd + (note if vd != "not checked here" else ""), ev))
    out.append(
        (
            "Bilinear law: slightly more localised final crack pattern",
            "not checked here",
            "needs a measure of the crack patterns (OUT/<test>_pattern.png, OUT/<test>_cells.vtk)",
        )
    )
    return out


# --- the page ------------------------------------------------------------------------------------------------


def _stat_text(s, scale, dec, unit=""):
    m, sd, n = s[:3]
    if not n:
        return "— (0)"
    return f"{m / scale:.{dec}f}{unit}" + (f" ± {sd / scale:.{dec}f}{unit}" if sd is not None else "") + f" ({n})"


def set_label(model, law):
    return f"{model}, {law}"


def properties_table(v):
    head = "| set | " + " | ".join(q[5] for q in QUANTITIES) + " |"
    lines = [head, "|---|" + "---|" * len(QUANTITIES)]
    for model, law, folder in SETS:
        cells = [_stat_text(stats(quantity(v, folder, q[0])), q[3], q[4]) for q in QUANTITIES]
        lines.append(f"| {set_label(model, law)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def envelope_levels_table(v):
    lines = [
        "| set | " + " | ".join(f"σ_3 = {x:g} MPa" for x in CONFINEMENTS_MPA) + " |",
        "|---|" + "---|" * len(CONFINEMENTS_MPA),
    ]
    for model, law, folder in SETS:
        cells = [_stat_text(envelope_level(v, model, law, folder, x), 1e6, 1) for x in CONFINEMENTS_MPA]
        lines.append(f"| {set_label(model, law)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


#: the columns of the fits' table: (scale, decimals, head) of each of FIT_FIGURES
ENVELOPE_COLUMNS = (
    (1e6, 1, "free fit: c [MPa]"),
    (1, 1, "φ [°]"),
    (1e6, 1, "σ_c' [MPa]"),
    (1e6, 1, "anchored at σ_c: c [MPa]"),
    (1, 1, "φ [°]"),
    (1, 1, "m_HB (σ_c fixed)"),
)


def envelope_fits_table(v):
    lines = ["| set | σ_3 | " + " | ".join(c[2] for c in ENVELOPE_COLUMNS) + " |", "|---|---|" + "---|" * 6]
    for model, law, folder in SETS:
        fits = seed_fits(v, model, law, folder)
        for rng in FIT_RANGES:
            rl = range_label(rng)
            cells = [
                _stat_text(fit_stats(fits, rl, kind, key), sc, dec)
                for (kind, key), (sc, dec, _) in zip(FIT_FIGURES, ENVELOPE_COLUMNS)
            ]
            lines.append(f"| {set_label(model, law)} | {rl} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def envelope_notes(v):
    """Per set and seed: the confinements fitted, the ones left out (lower bounds; missing or no strength) and the
    fits that failed, with why."""
    notes = []
    for model, law, folder in SETS:
        fits, parts = seed_fits(v, model, law, folder), []
        for seed in SEEDS:
            pts, low = dict(envelope_points(v, model, law, folder, seed)), envelope_bounds(v, model, law, folder, seed)
            if not pts and not low:
                parts.append(f"s{seed}: no run")
                continue
            none = [x for x in CONFINEMENTS_MPA if x * 1e6 not in pts and x * 1e6 not in low]
            text = f"s{seed}: " + (", ".join(f"{x / 1e6:g}" for x in sorted(pts)) + " MPa" if pts else "no peak")
            if low:
                bounds = ", ".join(f"{x / 1e6:g} MPa (≥ {_mpa(y, 0)})" for x, y in sorted(low.items()))
                text += f"; left out (no confirmed peak; ≥ its largest load): {bounds}"
            if none:
                text += f"; missing or no strength: {', '.join(f'{x:g}' for x in none)} MPa"
            failed = {}  # (fit, why) -> the ranges
            for rl, by_kind in fits.get(seed, {}).items():
                for kind, f in by_kind.items():
                    if isinstance(f, str):
                        failed.setdefault((kind, f), []).append(rl)
            why = "; ".join(f"{kind} over {', '.join(rls)}: {f}" for (kind, f), rls in failed.items())
            parts.append(text + (f" (no fit: {why})" if why else ""))
        notes.append(f"* {set_label(model, law)}: " + "; ".join(parts))
    return "\n".join(notes)


def convexity_text(v):
    """The free fit's φ over each range, mean over the seeds (n), per set."""
    out = []
    for model, law, folder in SETS:
        fits = seed_fits(v, model, law, folder)
        phis = [(range_label(r), fit_stats(fits, range_label(r), "free", "phi_deg")) for r in sorted(FIT_RANGES)]
        out.append(f"{set_label(model, law)} " + ", ".join(f"{_stat_text(s, 1, 1, '°')} over {rl}" for rl, s in phis))
    return "; ".join(out)


def post_peak_table(v):
    lines = ["| set | " + " | ".join(TESTS) + " |", "|---|" + "---|" * len(TESTS)]
    for model, law, folder in SETS:
        lines.append(
            f"| {set_label(model, law)} | " + " | ".join(_pp_text(post_peak(v, folder, t)) for t in TESTS) + " |"
        )
    return "\n".join(lines)


def slopes_table(v):
    lines = ["| set | E(5–25 %) [GPa] | E(25–60 %) [GPa] | change |", "|---|---|---|---|"]
    for model, law, folder in SETS:
        runs = [r for r in v.select(folder, "uniaxial") if r.slopes and None not in r.slopes]
        lo, hi = (stats([r.slopes[i] for r in runs]) for i in (0, 1))
        lines.append(
            f"| {set_label(model, law)} | {_stat_text(lo, 1e9, 2)} | {_stat_text(hi, 1e9, 2)} | "
            f"{_pct(slope_change(v, folder))} |"
        )
    return "\n".join(lines)


def slopes_text(v):
    """Where the slopes lie in the uniaxial curves (the fast pass: before control.peak_from) and how far the curve's
    E(5–25 %) is from the runs' own E_5_25."""
    runs = [r for r in set_runs(v, ("uniaxial",)) if r.slopes and None not in r.slopes]
    if not runs:
        return "No uniaxial curve gave both slopes."
    diff = [abs(r.slopes[0] / r.result["E_5_25"] - 1) for r in runs if r.result.get("E_5_25")]
    text = (
        f"Both ranges lie in the fast pass (the rows before `control.peak_from`) in {sum(1 for r in runs if r.slopes_fast)} "
        f"of the {len(runs)} uniaxial curves"
    )
    return text + (f"; their E(5–25 %) is within {100 * max(diff):.2f} % of the runs' `E_5_25`." if diff else ".")


def findings_table(rows):
    lines = ["| finding (formulation §10) | verdict | evidence |", "|---|---|---|"]
    lines += [f"| {f} | **{vd}** | {ev} |" for f, vd, ev in rows]
    return "\n".join(lines)


def readings_table(v):
    lines = [
        "| model | test | quantity | current [MPa] | plastic [MPa] | plastic − current (paired mean) | seeds paired |",
        "|---|---|---|---|---|---|---|",
    ]
    for model, test, c, p, diff, n in plastic_vs_current(v):
        head = STRENGTH[test][5].split(" [")[0]
        d = "—" if diff is None else f"{diff:+.2f} %"
        lines.append(f"| {model} | {test} | {head} | {_stat_text(c, 1e6, 2)} | {_stat_text(p, 1e6, 2)} | {d} | {n} |")
    return "\n".join(lines)


def readings_findings(v, sweep_rows):
    """Which §10 verdicts change with the 'plastic' reading in place of 'current' (markdown)."""
    cur, pla = findings(v, sweep_rows), findings(as_plastic(v), sweep_rows)
    diff = [
        f"* {a[0]}: {a[1]} with 'current', {b[1]} with 'plastic' ({b[2]})" for a, b in zip(cur, pla) if a[1] != b[1]
    ]
    return (
        "With the 'plastic' runs in place of the 'current' ones, every verdict of the findings is the same."
        if not diff
        else "With the 'plastic' runs in place of the 'current' ones, these verdicts differ:\n\n" + "\n".join(diff)
    )


def excluded_text(v):
    runs = v.excluded()
    return "\n".join(f"* `{r.path}`: {r.not_strength}" for r in runs) if runs else "none"


def _seeds(runs):
    """'1 2 3' of the strengths, '(2: no strength)' of the others."""
    ok = " ".join(str(r.seed) for r in sorted(runs, key=lambda r: r.seed) if not r.not_strength)
    bad = " ".join(str(r.seed) for r in sorted(runs, key=lambda r: r.seed) if r.not_strength)
    return (ok + (f" ({bad}: no strength)" if bad else "")).strip() or "—"


def runs_table(v):
    lines = ["| campaign | folder | " + " | ".join(TESTS) + " |", "|---|---|" + "---|" * len(TESTS)]
    for _, _, folder in SETS + PLASTIC:
        cells = [_seeds(v.select(folder, t, every=True)) for t in TESTS]
        lines.append(f"| damage-readings | {folder} | " + " | ".join(cells) + " |")
    for model, law, _ in SETS:
        runs = v.select(f"{model}-{law}", campaign="validation-envelopes", every=True)
        by_mpa = [(mpa, [r for r in runs if r.result["confinement"] == mpa * 1e6]) for mpa in ENVELOPE_MPA]
        cell = "; ".join(f"{mpa} MPa: {_seeds(rs)}" for mpa, rs in by_mpa if rs) or "—"
        lines.append(f"| validation-envelopes | {model}-{law} | | {cell} | | |")
    return "\n".join(lines)


def wall_text(v):
    out = []
    for (campaign, table), (t, n, n_jobs, steps, n_b) in zip(CAMPAIGNS, wall_times(v).values()):
        other = (
            f" ({n_b} of them under `{v.brazilian_root}`)" if v.brazilian_root and campaign == "damage-readings" else ""
        )
        out.append(
            f"* `{table}`: {n} of {n_jobs} jobs finished{other}, wall time {t / 3600:.2f} h and "
            f"{steps / 1e6:.2f} × 10⁶ steps summed over the jobs"
        )
    return "\n".join(out)


def stamp(code, physics, brazilian_code=None):
    """The page's stamp line (tools/stale-pages.sh): the code of the runs, the Brazilian runs' when they came from
    a later code (then a sentence on the others)."""
    line = f"Runs: code {brazilian_code or code}, physics {physics}."
    if brazilian_code:
        line += (
            f"\nThe uniaxial, biaxial and direct-tension runs came from code {code}; the physics of those tests is the "
            "same in both (their pinned results are identical)."
        )
    return line


def summary_path(page):
    return os.path.splitext(page)[0] + ".json"


def document(v, page="docs/validation.md", code="", physics="", brazilian_code=None):
    """The page's text (templates/validation.md filled in) of a Validation; page: where it goes (for the sweep page
    and the summary file's name)."""
    sweep_rows = parse_sweeps(os.path.join(os.path.dirname(page), SWEEP_PAGE))
    command = f"build/bin/yade -n -x studies/scripts/validation.py runs={v.root}"
    command += f" brazilian_runs={v.brazilian_root}" if v.brazilian_root else ""
    command += f" out={page} code={code} physics={physics}"
    command += f" brazilian_code={brazilian_code}" if brazilian_code else ""
    n_est, n_runs = established(v)
    fields = dict(
        stamp=stamp(code, physics, brazilian_code),
        root=v.root,
        brazilian_root=v.brazilian_root or v.root,
        page=page,
        command=command,
        summary=os.path.basename(summary_path(page)),
        loading=loading_text(v),
        platens=platens_text(v),
        moduli=moduli_text(v),
        properties=properties_table(v),
        envelope_levels=envelope_levels_table(v),
        envelope_fits=envelope_fits_table(v),
        envelope_notes=envelope_notes(v),
        convexity=convexity_text(v),
        after_peak=after_peak_values(v),
        post_peak=post_peak_table(v),
        slopes=slopes_table(v),
        slopes_where=slopes_text(v),
        findings=findings_table(findings(v, sweep_rows)),
        readings=readings_table(v),
        readings_findings=readings_findings(v, sweep_rows),
        evidence=evidence_table(v),
        n_established=n_est,
        excluded=excluded_text(v),
        n_excluded=len(v.excluded()),
        runs=runs_table(v),
        wall=wall_text(v),
        missing="\n".join(f"* `{p}`" for p in v.missing) if v.missing else "none",
        n_missing=len(v.missing),
        n_runs=n_runs,
        seeds=", ".join(str(s) for s in SEEDS),
        biaxial_mpa=BIAXIAL_MPA,
        envelope_mpa="/".join(str(x) for x in ENVELOPE_MPA),
        confinements="/".join(str(x) for x in CONFINEMENTS_MPA),
        fraction=f"{FRACTION:g}",
        sudden=f"{SUDDEN:g}",
        single_slope=f"{100 * SINGLE_SLOPE:g}",
        e_flat=f"{100 * E_FLAT:g}",
        sweep_page=SWEEP_PAGE,
        slope_lo="–".join(f"{100 * x:g}" for x in SLOPE_RANGES[0]),
        slope_hi="–".join(f"{100 * x:g}" for x in SLOPE_RANGES[1]),
    )
    return fill("validation.md", fields)


def summary(v, page="docs/validation.md", code="", physics="", brazilian_code=None):
    """The summary file's dict: every run used with the figures the page shows, the missing ones, each seed's
    envelope fits and the statistics, the findings (SI units: Pa, strain, s; φ in degrees)."""
    sweep_rows = parse_sweeps(os.path.join(os.path.dirname(page), SWEEP_PAGE))
    roots = {job[0]: job[8] for job in expected(v.root, v.brazilian_root)}
    where = {"runs": v.root, "brazilian_runs": v.brazilian_root or v.root}
    return {
        "page": os.path.basename(page),
        "generator": "studies/scripts/validation.py",
        "code": code,
        "physics": physics,
        "brazilian_code": brazilian_code,
        "roots": where,
        "units": "SI (Pa, strain, s); phi_deg in degrees; paths relative to their root",
        "runs": [run_record(v, r) for r in v.runs],
        "missing": [{"root": roots[p], "path": os.path.relpath(p, where[roots[p]])} for p in v.missing],
        "statistics": statistics_record(v),
        "findings": [{"finding": f, "verdict": vd, "evidence": ev} for f, vd, ev in findings(v, sweep_rows)],
    }


ARGS = {"runs": "runs", "out": "docs/validation.md", "code": None, "physics": None}
OPTIONAL = {"brazilian_runs": None, "brazilian_code": None}


def parse_args(argv):
    """{'runs', 'out', 'code', 'physics', 'brazilian_runs', 'brazilian_code'} from key=value arguments; code and
    physics (a 12-digit tools/physics-id.sh id) are required."""
    args = dict(ARGS, **OPTIONAL)
    for a in argv:
        key, eq, value = a.partition("=")
        if not eq or key not in args:
            raise SystemExit(f"unknown argument {a!r}: give {'=, '.join(args)}=")
        args[key] = value
    check_stamp(args["code"], args["physics"])
    return args


def check_stamp(code, physics):
    """SystemExit unless code is given and physics is a 12-digit id (the stamp tools/stale-pages.sh reads)."""
    if not code or not re.fullmatch(r"[0-9a-f]{12}", physics or ""):
        raise SystemExit("give code=<git describe of the runs' code> and physics=<its 12-digit tools/physics-id.sh>")


def write_page(runs="runs", out="docs/validation.md", code="", physics="", brazilian_runs=None, brazilian_code=None):
    """Collect the runs under `runs` (the Brazilian ones under brazilian_runs, None: runs), write the page to `out`
    and the summary file next to it (`summary_path`); returns (out, text)."""
    check_stamp(code, physics)
    v = collect(runs, brazilian_runs)
    if not v.runs:
        raise SystemExit(f"no run of the validation campaigns under {runs}")
    text = document(v, out, code, physics, brazilian_code)
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    with open(out, "w", encoding="utf-8") as f:
        f.write(text)
    with open(summary_path(out), "w", encoding="utf-8") as f:
        json.dump(summary(v, out, code, physics, brazilian_code), f, indent=1, ensure_ascii=False)
        f.write("\n")
    return out, text
