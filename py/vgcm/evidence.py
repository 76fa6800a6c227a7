# SPDX-License-Identifier: GPL-2.0-or-later
"""How quasi-static a lab result is: the evidence each result carries (`quasi_static` in its JSON, a line on
stdout).

    check(test, p, control_record, confinement)   the evidence of one loading run
    line(qs)                                      its line for stdout

A constant-rate run is judged by the committed reference (docs/studies/reference.md): `reference_errors.json`
(written by `python3 bench/reference.py errors` from bench/reference/) holds, for each case (test, model,
law, seed[, confinement]) on the standard specimens, the interval of its quasi-static strength bracketed by
hold tests and the error of each constant rate it was run at.  A run whose test, model, law, confinement and
rate match reference cases, every other parameter that changes the computed numbers (PHYSICS) at its
default, carries those cases' errors (its own seed's when the reference has it) as its evidence; any other
constant-rate run says why it is unchecked.  An adaptive run is checked the same way against the reference's
adaptive runs (its control's settings, CONTROL_SETTINGS, as theirs) and carries its own hold: a settled hold is
a stable level, its relaxed load a lower bound of the strength.  A run of the bracket control carries its own
bracket.  A run that could not establish its evidence (a bracket without a stable hold; an adaptive run whose
holds did not settle down to its first snapshot, or whose fast pass confirmed no peak) says so
(`established` False: vgcm.jobs counts the run as failed).

Standard library only (the table is read on first use)."""

import functools
import json
import os

from . import parameters

#: the parameters that change the numbers of a constant-rate run besides model, law, rate, seed and confinement
#: (the stop rules, the outputs and the sampling of progress lines do not)
PHYSICS = (
    "points",
    "damping",
    "mass_scaling",
    "new_contacts",
    "circle_width",
    "flexible_band",
    "ramp_steps",
    "sample_every",
    "servo",
    "iso_steps",
    "dmin",
    "dmax",
    "width",
    "height",
    "diameter",
    "porosity",
    "platen_width",
    "platen_friction",
) + parameters.MATERIAL_KEYS
#: the settings of a control besides its rate that a reference run of it must share with a run it checks
CONTROL_SETTINGS = {
    "constant": (),
    "adaptive": (
        "fast",
        "slow",
        "rewind",
        "fallback",
        "probe",
        "snapshot_every",
        "settle_steps",
        "settle_unbalanced",
        "hold_max",
        "after_peak",
    ),
}
TABLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference_errors.json")


@functools.lru_cache(maxsize=1)
def reference():
    """The cases of reference_errors.json: name -> {test, model, law, seed, confinement, bracket, width, rates}."""
    with open(TABLE) as f:
        return json.load(f)["cases"]


def _label(rate):
    return f"1/{parameters.SOURCE_RATE / rate:g} of the source's rate"


def settings(control, p):
    """The settings of `control` (CONTROL_SETTINGS) in the parameters p: what a reference run records."""
    return {k: p[k] for k in CONTROL_SETTINGS.get(control, ()) if k in p}


def against_reference(test, p, confinement=0.0, control="constant"):
    """The reference check of a run of lab test `test` (uniaxial, biaxial, tension, brazilian) with parameters p
    by `control` (constant, adaptive): the reference's runs of this test, set and confinement by the same
    control at the same rate and settings, their errors against the brackets."""
    rate = float(p["rate"])
    out = {"method": f"constant rate, {_label(rate)}"} if control == "constant" else {}
    d = parameters.defaults(test if test in parameters.TESTS else "uniaxial")
    other_shape = ("width", "height") if test == "brazilian" else ("diameter",)  # the other specimen's size
    differ = [k for k in PHYSICS if k in d and k in p and k not in other_shape and p[k] != d[k]]
    if differ:
        return dict(out, reference="unchecked", why=f"{', '.join(differ)} not at the default of the reference runs")
    mine_settings = settings(control, p)
    platen = p.get("platen_law", parameters.default("platen_law")) if test == "brazilian" else None
    cases, nearest = [], None  # nearest: the fewest settings by which a reference run of this control differs
    for name, c in sorted(reference().items()):
        if not (
            c["test"] == test
            and c["model"] == p["model"]
            and c["law"] == p["law"]
            and abs(c["confinement"] - confinement) <= 1e-9 * max(1.0, confinement)
            and c.get("platen_law") == platen
        ):
            continue
        for r in c["runs"]:
            if r["control"] != control or r["rate"] != rate:
                continue
            if r.get("settings", {}) != mine_settings:
                off = sorted(k for k in mine_settings if r.get("settings", {}).get(k) != mine_settings[k])
                nearest = off if nearest is None or len(off) < len(nearest) else nearest
                continue
            cases.append((name, c, r))
            break
    if not cases:
        why = f"no reference case of this test, set, confinement{' and platen law' if platen else ''} at this rate"
        if nearest:
            why = f"{', '.join(nearest)} not at the settings of the reference runs"
        return dict(out, reference="unchecked", why=why)
    listed = [
        {"case": name, "seed": c["seed"], "bracket": c["bracket"], "error": r["error"], "steps": r.get("steps")}
        for name, c, r in cases
    ]
    errors = [e["error"] for e in listed if e["error"] is not None]
    mine = next((e for e in listed if e["seed"] == p.get("seed")), None)
    return dict(
        out,
        reference="this case" if mine else "this test and set, other seeds",
        this_case=mine,
        cases=listed,
        error_range=[min(errors), max(errors)] if errors else None,
    )


def constant(test, p, confinement=0.0):
    """The reference check of a constant-rate run (`against_reference`)."""
    return against_reference(test, p, confinement, "constant")


def adaptive(test, p, record, confinement=0.0):
    """The evidence of an adaptive run: its hold (where, how it ended, its load at rest: a settled hold is a
    stable level, its relaxed load a lower bound of the strength), its fallbacks, and the reference check of
    the control on this test and set (`against_reference`)."""
    r = record or {}
    out = {
        "method": f"adaptive: fast pass at {p['fast']:g} x, hold, slow pass at {p['slow']:g} x the rate "
        f"({_label(float(p['rate']))})"
    }
    load = r.get("hold_load") or [None, None]
    settled = r.get("hold_end") == "settled"
    out["hold"] = {
        "strain": r.get("hold_strain"),
        "end": r.get("hold_end"),
        "load": load,
        "lower_bound": load[1] if settled else None,
        "steps": r.get("hold_steps"),
    }
    out["fallbacks"] = len(r.get("fallbacks") or [])
    out["phases"] = {k: r.get(k) for k in ("fast_steps", "probe_steps", "hold_steps", "slow_steps", "after_steps")}
    check = against_reference(test, p, confinement, "adaptive")
    out.update({k: v for k, v in check.items() if k != "method"})
    why = r.get("late_peak") or (
        "" if r.get("hold_end") else "the run ended before a hold (the fast pass confirmed no peak)"
    )
    out["established"] = not why
    if why:  # the reason it is no result (a reference check's own why, if any, is moot then)
        out["why"] = why
    return out


def check(test, p, record=None, confinement=0.0):
    """The evidence of one loading run: its control's own (bracket, adaptive), else the reference check of a
    constant rate (`constant`)."""
    control = p.get("control", "constant")
    if control == "bracket":
        b = (record or {}).get("bracket") or {}
        ok = b.get("lower") is not None and b.get("upper") is not None
        out = {"method": "hold-test bracket (its own holds)", "established": ok}
        if ok:
            out["bracket"] = [b["lower"], b["upper"]]
        else:
            out["why"] = (record or {}).get("end") or b.get("why") or "no stable hold below the peak"
        return out
    if control == "adaptive":
        return adaptive(test, p, record, confinement)
    if p.get("servo"):
        return {"method": "constant rate with a servo", "reference": "unchecked", "why": "servo > 0"}
    return constant(test, p, confinement)


def line(qs, strength=None):
    """The stdout line of the evidence `qs` (`check`), for a run whose strength is `strength` [Pa]."""
    if not qs or "method" not in qs:
        return ""
    if qs.get("established") is False:
        return f"  quasi-static: NOT ESTABLISHED ({qs['method']}): {qs['why']}"
    if "bracket" in qs:
        lo, hi = qs["bracket"]
        return f"  quasi-static bracket {lo / 1e6:.2f}-{hi / 1e6:.2f} MPa ({qs['method']})"
    hold = ""
    if qs.get("hold"):
        h = qs["hold"]
        hold = (
            f"; its hold settled at {h['lower_bound'] / 1e6:.2f} MPa (a lower bound)"
            if h.get("lower_bound") is not None
            else f"; its hold: {h.get('end')}"
        ) + (f", after {qs['fallbacks']} fallback(s)" if qs.get("fallbacks") else "")
    if qs.get("reference") == "unchecked":
        return f"  quasi-static: unchecked ({qs['method']}{hold}: {qs['why']})"
    if "reference" not in qs:
        return f"  quasi-static: {qs['method']}{hold}"
    pct = lambda e: f"{100 * e:+.2f} %" if e is not None else "-"
    rng = qs.get("error_range")
    seeds = f"seeds {', '.join(str(c['seed']) for c in qs['cases'])}: {pct(rng[0])} .. {pct(rng[1])}" if rng else ""
    mine = qs.get("this_case")
    page = "default-control.md" if "hold" in qs else "reference.md"  # an adaptive run's errors are judged there
    if mine:
        lo, hi = mine["bracket"]
        return (
            f"  quasi-static bracket of this case {lo / 1e6:.2f}-{hi / 1e6:.2f} MPa; {qs['method']} reads "
            f"{pct(mine['error'])} off it ({seeds}; docs/studies/{page}){hold}"
        )
    return f"  quasi-static: {qs['method']}, on the reference cases of this test and set {seeds}{hold}"
