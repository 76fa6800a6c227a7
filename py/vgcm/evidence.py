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
constant-rate run says why it is unchecked.  A run of the bracket control carries its own bracket, and says
when its holds could not give one (`established` False: vgcm.jobs counts the run as failed); an adaptive run
names its control (its holds are in `control`).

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
TABLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "reference_errors.json")


@functools.lru_cache(maxsize=1)
def reference():
    """The cases of reference_errors.json: name -> {test, model, law, seed, confinement, bracket, width, rates}."""
    with open(TABLE) as f:
        return json.load(f)["cases"]


def _label(rate):
    return f"1/{parameters.SOURCE_RATE / rate:g} of the source's rate"


def constant(test, p, confinement=0.0):
    """The reference check of a constant-rate run of lab test `test` (uniaxial, biaxial, tension, brazilian)
    with parameters p."""
    rate = float(p["rate"])
    out = {"method": f"constant rate, {_label(rate)}"}
    d = parameters.defaults(test if test in parameters.TESTS else "uniaxial")
    other_shape = ("width", "height") if test == "brazilian" else ("diameter",)  # the other specimen's size
    differ = [k for k in PHYSICS if k in d and k in p and k not in other_shape and p[k] != d[k]]
    if differ:
        return dict(out, reference="unchecked", why=f"{', '.join(differ)} not at the default of the reference runs")
    cases = [
        (name, c, c["rates"][repr(rate)])
        for name, c in sorted(reference().items())
        if c["test"] == test
        and c["model"] == p["model"]
        and c["law"] == p["law"]
        and abs(c["confinement"] - confinement) <= 1e-9 * max(1.0, confinement)
        and repr(rate) in c["rates"]
    ]
    if not cases:
        return dict(out, reference="unchecked", why="no reference case of this test, set and confinement at this rate")
    listed = [{"case": name, "seed": c["seed"], "bracket": c["bracket"], "error": r["error"]} for name, c, r in cases]
    errors = [e["error"] for e in listed if e["error"] is not None]
    mine = next((e for e in listed if e["seed"] == p.get("seed")), None)
    return dict(
        out,
        reference="this case" if mine else "this test and set, other seeds",
        this_case=mine,
        cases=listed,
        error_range=[min(errors), max(errors)] if errors else None,
    )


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
        return {"method": "adaptive (fast pass, rewind, hold, slow pass: its record in `control`)"}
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
    if qs.get("reference") == "unchecked":
        return f"  quasi-static: unchecked ({qs['method']}: {qs['why']})"
    if "reference" not in qs:
        return f"  quasi-static: {qs['method']}"
    pct = lambda e: f"{100 * e:+.2f} %" if e is not None else "-"
    rng = qs.get("error_range")
    seeds = f"seeds {', '.join(str(c['seed']) for c in qs['cases'])}: {pct(rng[0])} .. {pct(rng[1])}" if rng else ""
    mine = qs.get("this_case")
    if mine:
        lo, hi = mine["bracket"]
        return (
            f"  quasi-static bracket of this case {lo / 1e6:.2f}-{hi / 1e6:.2f} MPa; {qs['method']} reads "
            f"{pct(mine['error'])} off it ({seeds}; docs/studies/reference.md)"
        )
    return f"  quasi-static: {qs['method']}, on the reference cases of this test and set {seeds}"
