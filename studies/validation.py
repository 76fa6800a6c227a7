# SPDX-License-Identifier: GPL-2.0-or-later
"""The validation page (docs/validation.md): the model's results at the Table-1 parameters, from two finished
campaigns, against the source's qualitative findings (formulation §10).  The prose is templates/validation.md;
this module and validation_data make the measured parts.  Needs numpy and scipy (vgcm.macro), not YADE.

    yade -n -x studies/scripts/validation.py [runs=runs] [out=docs/validation.md]

The runs and what is measured on them: studies.validation_data; here the verdicts on the findings, the
tables and the page."""

import os
import statistics

from .templates import fill
from .validation_data import (  # noqa: F401  (the measured part, also used by the tests through this module)
    BIAXIAL_MPA,
    CAMPAIGNS,
    E_FLAT,
    ENVELOPE_MPA,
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
    Validation,
    as_plastic,
    collect,
    envelope_bounds,
    envelope_fits,
    envelope_points,
    parse_sweeps,
    plastic_vs_current,
    post_peak,
    post_peak_increment,
    quantity,
    slope_change,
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


def finding_slopes(v):
    parts, ev = [], []
    for law in ("brittle", "bilinear"):
        fl, ri = slope_change(v, folder_of("flexible", law)), slope_change(v, folder_of("rigid", law))
        ok = None if not (fl[2] and ri[2]) else abs(fl[0]) <= SINGLE_SLOPE < abs(ri[0])
        parts.append((f"{law} law", ok))
        ev.append(f"{law}: rigid {_pct(ri)}, flexible {_pct(fl)}")
    return parts, "E(25–60 %) / E(5–25 %) − 1 of the uniaxial curves: " + "; ".join(ev)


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
    fl, ri = folder_of("flexible", "bilinear"), folder_of("rigid", "bilinear")
    parts, ev = [], []
    for name, label in (("sigma_c", "σ_c"), ("sigma_1", f"σ_1 at {BIAXIAL_MPA} MPa")):
        a, b = stats(quantity(v, fl, name)), stats(quantity(v, ri, name))
        parts.append((label, None if not (a[2] and b[2]) else a[0] > b[0]))
        ev.append(f"{label} {_mpa(a[0], 1)} ({a[2]}) vs {_mpa(b[0], 1)} ({b[2]})")
    pf, pr = dict(envelope_points(v, "flexible", "bilinear", fl)), dict(envelope_points(v, "rigid", "bilinear", ri))
    bf, br = envelope_bounds(v, "flexible", "bilinear", fl), envelope_bounds(v, "rigid", "bilinear", ri)
    for mpa in ENVELOPE_MPA:
        x = mpa * 1e6
        a, b = (pf.get(x, bf.get(x)), x in bf), (pr.get(x, br.get(x)), x in br)
        parts.append((f"{mpa} MPa", greater(a, b)))
        ev.append(
            f"σ_1 at {mpa} MPa (seed 1) {'≥ ' if a[1] else ''}{_mpa(a[0], 1)} vs {'≥ ' if b[1] else ''}{_mpa(b[0], 1)}"
        )
    return parts, "bilinear law, flexible vs rigid, mean over the seeds (n) [MPa]: " + "; ".join(ev)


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
    return parts, "strain from the peak to 0.7 × peak [10⁻³], bilinear vs brittle law: " + "; ".join(ev)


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
    """[(finding, verdict, evidence)] of formulation §10, in its order."""
    sweep_note = f" (in the elastic sweeps of [{SWEEP_PAGE}]({SWEEP_PAGE}), not these runs)"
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
            "",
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
        ("Bilinear law: still a sudden drop after the peak (compression, biaxial, tension)", finding_sudden(v), ""),
        ("Bilinear law: slows the rupture down (vs the brittle law)", finding_slower(v), ""),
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


def _stat_text(s, scale, dec):
    m, sd, n = s
    if not n:
        return "— (0)"
    return f"{m / scale:.{dec}f}" + (f" ± {sd / scale:.{dec}f}" if sd is not None else "") + f" ({n})"


def _fit_text(f, key, scale, dec):
    return f"{f[key] / scale:.{dec}f}" if isinstance(f, dict) else "—"


def set_label(model, law):
    return f"{model}, {law}"


def properties_table(v):
    head = "| set | " + " | ".join(q[5] for q in QUANTITIES) + " |"
    lines = [head, "|---|" + "---|" * len(QUANTITIES)]
    for model, law, folder in SETS:
        cells = [_stat_text(stats(quantity(v, folder, q[0])), q[3], q[4]) for q in QUANTITIES]
        lines.append(f"| {set_label(model, law)} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def envelope_table(v):
    lines = [
        "| set | σ_1 at σ_3 = "
        + "/".join(f"{x:g}" for x in sorted((0, BIAXIAL_MPA) + ENVELOPE_MPA))
        + " MPa (seed 1) [MPa] | "
        "free fit: c [MPa] | φ [°] | σ_c' [MPa] | anchored at σ_c: c [MPa] | φ [°] | m_HB (σ_c fixed) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    notes = []
    for model, law, folder in SETS:
        pts, low = dict(envelope_points(v, model, law, folder)), envelope_bounds(v, model, law, folder)
        s1 = "/".join(
            f"≥ {_mpa(low[x * 1e6], 0)}" if x * 1e6 in low else _mpa(pts.get(x * 1e6), 0)
            for x in sorted((0, BIAXIAL_MPA) + ENVELOPE_MPA)
        )
        fits = envelope_fits(sorted(pts.items()))
        fr, an, hb = fits["free"], fits["anchored"], fits["hb"]
        lines.append(
            f"| {set_label(model, law)} | {s1} | {_fit_text(fr, 'c', 1e6, 1)} | {_fit_text(fr, 'phi_deg', 1, 1)} | "
            f"{_fit_text(fr, 'intercept', 1e6, 1)} | {_fit_text(an, 'c', 1e6, 1)} | {_fit_text(an, 'phi_deg', 1, 1)} | "
            f"{_fit_text(hb, 'hb_m', 1, 1)} |"
        )
        used = ", ".join(f"{x / 1e6:g}" for x in sorted(pts)) or "none"
        why = "; ".join(
            f"{k}: {f}" for k, f in (("free", fr), ("anchored", an), ("Hoek-Brown", hb)) if isinstance(f, str)
        )
        left = (
            (
                "; left out (no 5 % drop before the strain limit, ≥: its largest load): σ_3 = "
                + ", ".join(f"{x / 1e6:g}" for x in sorted(low))
                + " MPa"
            )
            if low
            else ""
        )
        notes.append(
            f"* {set_label(model, law)}: σ_3 = {used} MPa ({len(pts)} peaks){left}"
            + (f"; no fit — {why}" if why else "")
        )
    return "\n".join(lines) + "\n\nConfinements used:\n\n" + "\n".join(notes)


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


def runs_table(v):
    lines = ["| campaign | folder | " + " | ".join(TESTS) + " |", "|---|---|" + "---|" * len(TESTS)]
    for _, _, folder in SETS + PLASTIC:
        cells = [" ".join(str(s) for s in sorted(r.seed for r in v.select(folder, t))) or "—" for t in TESTS]
        lines.append(f"| damage-readings | {folder} | " + " | ".join(cells) + " |")
    for model, law, _ in SETS:
        got = sorted(r.result["confinement"] / 1e6 for r in v.select(f"{model}-{law}", campaign="validation-envelopes"))
        lines.append(
            f"| validation-envelopes | {model}-{law} | | "
            + (f"s1 at {', '.join(f'{x:g}' for x in got)} MPa" if got else "—")
            + " | | |"
        )
    return "\n".join(lines)


def wall_text(v):
    out = []
    for (_campaign, table), (t, n, n_jobs) in zip(CAMPAIGNS, wall_times(v).values()):
        out.append(f"* `{table}`: {n} of {n_jobs} jobs finished, wall time {t / 3600:.2f} h summed over the jobs")
    return "\n".join(out)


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


def document(v, page="docs/validation.md"):
    """The page's text (templates/validation.md filled in) of a Validation; page: where it goes (for the sweep page)."""
    sweep_rows = parse_sweeps(os.path.join(os.path.dirname(page), SWEEP_PAGE))
    missing = "\n".join(f"* `{p}`" for p in v.missing) if v.missing else "none"
    fields = dict(
        root=v.root,
        page=page,
        properties=properties_table(v),
        envelope=envelope_table(v),
        post_peak=post_peak_table(v),
        slopes=slopes_table(v),
        findings=findings_table(findings(v, sweep_rows)),
        readings=readings_table(v),
        readings_findings=readings_findings(v, sweep_rows),
        runs=runs_table(v),
        wall=wall_text(v),
        missing=missing,
        n_missing=len(v.missing),
        n_runs=len(v.runs),
        seeds=", ".join(str(s) for s in SEEDS),
        biaxial_mpa=BIAXIAL_MPA,
        envelope_mpa="/".join(str(x) for x in ENVELOPE_MPA),
        fraction=f"{FRACTION:g}",
        sudden=f"{SUDDEN:g}",
        single_slope=f"{100 * SINGLE_SLOPE:g}",
        e_flat=f"{100 * E_FLAT:g}",
        sweep_page=SWEEP_PAGE,
        slope_lo="–".join(f"{100 * x:g}" for x in SLOPE_RANGES[0]),
        slope_hi="–".join(f"{100 * x:g}" for x in SLOPE_RANGES[1]),
    )
    return fill("validation.md", fields)


def parse_args(argv):
    """{'runs': ..., 'out': ...} from key=value arguments."""
    args = {"runs": "runs", "out": "docs/validation.md"}
    for a in argv:
        key, eq, value = a.partition("=")
        if not eq or key not in args:
            raise SystemExit(f"unknown argument {a!r}: give runs=FOLDER and/or out=PAGE.md")
        args[key] = value
    return args


def write_page(runs="runs", out="docs/validation.md"):
    """Collect the runs under `runs`, write the page to `out`; returns (out, text)."""
    v = collect(runs)
    if not v.runs:
        raise SystemExit(f"no run of the validation campaigns under {runs}")
    text = document(v, out)
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    with open(out, "w", encoding="utf-8") as f:
        f.write(text)
    return out, text
