# SPDX-License-Identifier: GPL-2.0-or-later
"""The macro-properties of one loading run (a vgcm.protocols.Result) as the lab tests report them, and their
lines on stdout.

    macro_summary(res, p)    steps, stop, cracks, E and nu (the elastic moduli; E_5_25, nu_5_25: the second figure
                             over 5-25 % of the peak load), the strength, where the peak is, how the run was
                             loaded (loading, control, quasi_static), the cracks and circle contacts at the peak
    describe(data)           a few lines of a lab test's JSON dict

The measurements themselves are vgcm.macro's; vgcm.lab writes the files."""

from . import evidence, stops
from .parameters import SECOND_RANGE


def macro_summary(res, p):
    """The macro-properties of one loading run (vgcm.macro) and how it ended."""
    c = res.curves
    summary = {
        "steps": res.steps,
        **stops.as_json(res.stop),
        "cracks": {"tensile": int(c["cracks_tensile"][-1]), "shear": int(c["cracks_shear"][-1])},
    }
    if res.name == "brazilian":
        s, e = res.peak()
        i = _peak_row(c["eps_a"], c["sigma_t"], s, e)
        summary.update(
            peak_stress=s,
            peak_strain=e,
            tensile_strength_indirect=s,
            peak_load=float(c["P"][i]) if i is not None else float(c["P"].max()),
        )
        summary.update(_evidence(res, c["eps_a"], c["sigma_t"], s, e, p))
        summary.update(_circle_contacts(c, i))
        summary.update(_cracks_at_peak(c, i, "the disc turned or slid between the platens (raise platen_friction)"))
        if "cracks" in res.extra:
            summary.update(crack_start(res.extra["cracks"], int(c["step"][i]) if i is not None else None))
        return summary
    tension = res.name == "tension"
    strain = -c["eps_a"] if tension else c["eps_a"]
    s, e = res.peak()
    lo, hi = p["modulus_range"]
    summary.update(peak_strain=e, modulus_method=_regression(lo, hi), modulus_range=[lo, hi])
    try:
        summary["E"], summary["nu"] = res.regression(lo, hi)
    except ValueError as err:  # keep the strengths of a long run; say why E is missing
        summary["E"], summary["nu"], summary["modulus_error"] = None, None, str(err)
    secants = res.extra.get("secants")
    if secants:  # a control's state at rest: E and nu as secants (vgcm.loading.Control)
        E, nu = res.moduli()
        at_rest, method = secants[1], secants[2]
        summary.update(E_curve=summary["E"], nu_curve=summary["nu"], E=E, nu=nu, modulus_method=method)
        summary["modulus_range"] = [at_rest["load"] / s] * 2 if s else None  # the load at rest / the peak
    try:  # the second, named figure: it carries the first cracks' dilatancy
        E2, nu2 = res.regression(*SECOND_RANGE)
    except ValueError:
        E2 = nu2 = None
    summary.update(E_5_25=E2, nu_5_25=nu2, moduli_5_25_method=_regression(*SECOND_RANGE))
    if tension:
        summary.update(peak_stress=s, tensile_strength_direct=s)
    else:
        s3 = res.extra["confinement"]
        summary.update(peak_stress=s + s3, peak_deviator=s, confinement=s3, iso_steps=res.extra["iso_steps"])
    summary.update(_evidence(res, strain, c["load"], s, e, p))
    i = _peak_row(strain, c["load"], s, e)
    summary.update(_circle_contacts(c, i))
    summary.update(_cracks_at_peak(c, i, "the specimen moved as a rigid body or its faces slipped"))
    return summary


def _regression(lo, hi):
    return f"least squares over the pre-peak samples at {100 * lo:g}-{100 * hi:g} % of the peak load"


def _cracks_at_peak(c, i, cause):
    """cracks_at_peak {tensile, shear} in the row i of the peak, and not_a_strength: '' or, when no contact point
    had broken by the peak nor broke after it, why that peak is no strength (a load that rises and falls without
    a crack is a mechanism, not a fracture: `cause`); vgcm.jobs keeps such a run out of the results.  With the
    bilinear law the peak can come while the contact points soften, before the first one breaks: cracks after
    the peak make it a fracture."""
    if i is None:
        return {}
    n = {"tensile": int(c["cracks_tensile"][i]), "shear": int(c["cracks_shear"][i])}
    cracks_at_end = int(c["cracks_tensile"][-1]) + int(c["cracks_shear"][-1])  # broken points stay broken
    why = "" if cracks_at_end else f"no crack at the peak nor after it: {cause}; the peak is not a strength"
    return {"cracks_at_peak": n, "not_a_strength": why}


#: the number of the disc's first broken points that say where its fracture starts (`crack_start`)
FIRST_CRACKS = 10


def crack_start(sites, peak_step):
    """Where a Brazilian disc starts to break, from its crack sites (vgcm.protocols.crack_sites) and the step of
    the peak (None without one): platen_cracks and platen_cracks_at_peak, the broken points of platen contacts
    (counted in `cracks` too); first_cracks, the disc's first FIRST_CRACKS broken points (platen contacts left
    out) as [step, x/R, y/R, type] from the disc's centre (y along the load); crack_start {depth: the median of
    their |y|/R (0 the centre, 1 a platen), where: 'centre' below 1/2, else 'platen', depth_at_peak: the same
    median over every broken point of the disc by the peak (None without one)} (None before any crack)."""
    import statistics

    disc = [s for s in sites if not s[4]]
    first = [[s[0], s[1], s[2], s[3]] for s in disc[:FIRST_CRACKS]]
    if not first:
        start = None
    else:
        depth = statistics.median(abs(s[2]) for s in first)
        by_peak = [abs(s[2]) for s in disc if peak_step is not None and s[0] <= peak_step]
        start = {
            "depth": depth,
            "where": "centre" if depth < 0.5 else "platen",
            "depth_at_peak": statistics.median(by_peak) if by_peak else None,
        }
    return {
        "platen_cracks": sum(s[4] for s in sites),
        "platen_cracks_at_peak": sum(s[4] and s[0] <= peak_step for s in sites) if peak_step is not None else None,
        "first_cracks": first,
        "crack_start": start,
    }


def _peak_row(strain, load, peak, peak_strain):
    """The index of the first row of the curves at (peak_strain, peak), as vgcm.macro.peak found them; None if none is."""
    import numpy as np

    at = np.flatnonzero((strain == peak_strain) & (load == peak))
    return int(at[0]) if len(at) else None


def _circle_contacts(c, i):
    """circle_contacts_at_peak, circle_contacts_compressed_at_peak: the circle contacts (cells that were not Laguerre
    neighbours, platens left out: Law2_VgcmGeom_VgcmPhys_CohesiveFrictional.circleContacts) and those of them in
    compression, in the row i of the peak (None without one)."""
    if "circle_contacts" not in c:
        return {}
    at = lambda k: int(c[k][i]) if i is not None else None
    return {
        "circle_contacts_at_peak": at("circle_contacts"),
        "circle_contacts_compressed_at_peak": at("circle_contacts_compressed"),
    }


def _evidence(res, strain, load, peak, peak_strain, p):
    """What says how the run was loaded and how quasi-static its peak is: `loading` (every field of its
    vgcm.loading.Loading: the control and its settings), `control` (adaptive: steps per phase, the
    rewind and the hold, vgcm.adaptive.Adaptive.record; constant: None) and `quasi_static` at the peak
    sample: speed_at_peak (the speed factor, a multiple of loading.rate), rate_at_peak [m per step],
    rate_at_peak_vs_default (over the test's default rate, vgcm.loading.RATE or BRAZILIAN_RATE),
    unbalanced_at_peak (VgcmIntegrator.unbalanced), and the evidence that the peak is quasi-static
    (vgcm.evidence.check: the method, and the reference cases or the holds it rests on)."""
    x = res.extra
    if "loading" not in x:
        return {}
    c = res.curves
    i = _peak_row(strain, load, peak, peak_strain)
    qs = None
    if i is not None:
        rate = float(c["speed"][i]) * x["loading"]["rate"]
        qs = {
            "speed_at_peak": float(c["speed"][i]),
            "rate_at_peak": rate,
            "rate_at_peak_vs_default": rate / x["default_rate"],
            "unbalanced_at_peak": float(c["unbalanced"][i]),
        }
    qs = dict(qs or {}, **evidence.check(res.name, p, x["control"], x.get("confinement", 0.0)))
    return {"loading": x["loading"], "control": x["control"], "quasi_static": qs}


def describe(data):
    """A few lines of the macro-properties (hold tests: one line per hold) for stdout."""
    m = lambda k: f"{data[k] / 1e6:.2f} MPa" if data.get(k) is not None else "-"
    lines = [
        f"{data['test']}: {data['params']['model']}, {data['params']['law']}, {data['cells']} cells, "
        f"{data['steps']} steps, {data['wall_time_s']:.1f} s"
    ]
    if data["params"].get("flexible_band") is not None:
        lines.append(
            f"  mixed scene: {data['flexible_cells']} flexible cells (central band "
            f"{data['params']['flexible_band']:g} x height), {data['cells'] - data['flexible_cells']} rigid"
        )
    if data.get("E") is not None:
        lines.append(f"  E = {data['E'] / 1e9:.2f} GPa, nu = {data['nu']:.3f} ({data['modulus_method']})")
        if data.get("E_5_25") is not None:
            lines.append(
                f"  over 5-25 % of the peak load: E = {data['E_5_25'] / 1e9:.2f} GPa, nu = {data['nu_5_25']:.3f}"
            )
    for k in ("peak_stress", "tensile_strength_direct", "tensile_strength_indirect", "sigma_c", "c"):
        if k in data:
            lines.append(f"  {k} = {m(k)}")
    if evidence.line(data.get("quasi_static")):
        lines.append(evidence.line(data["quasi_static"]))
    for k, unit in (("phi_deg", "deg"), ("hb_m", "")):
        if k in data:
            lines.append(f"  {k} = {data[k]:.2f} {unit}")
    fits = [
        (k, what)
        for k, what in (
            ("mc_free", "free intercept"),
            ("mc_anchored", "anchored at sigma_c"),
            ("mc_free_range", "free intercept"),
            ("mc_anchored_range", "anchored at sigma_c"),
        )
        if data.get(k)
    ]
    if fits:
        lines.append("  Mohr-Coulomb fits (c, phi, k, rms of sigma_1; c and phi_deg above: the first):")
    for k, what in fits:
        f = data[k]
        where = f"{what}, sigma_3 {f['range'][0] / 1e6:g}-{f['range'][1] / 1e6:g} MPa"
        lines.append(
            f"    {where}: "
            + (
                f["error"]
                if "error" in f
                else f"{f['c'] / 1e6:.2f} MPa, {f['phi_deg']:.2f} deg, {f['k']:.3f}, {f['rms'] / 1e6:.2f} MPa"
            )
        )
    lines.append(f"  cracks: {data['cracks']['tensile']} tensile, {data['cracks']['shear']} shear")
    lines += hold_lines(data.get("control"))
    if data.get("circle_contacts_at_peak") is not None:
        lines.append(
            f"  circle contacts at the peak: {data['circle_contacts_at_peak']} "
            f"({data['circle_contacts_compressed_at_peak']} in compression)"
        )
    return "\n".join(lines)


def hold_lines(record):
    """The holds and the bracket of a control record that has them (vgcm.brackets), as lines."""
    if not isinstance(record, dict) or "holds" not in record or "bracket" not in record:
        return []
    lines = [
        f"  hold at strain {h['strain']:.4e} (asked {h['level']:.4e}): {h['start_load'] / 1e6:.3f} -> "
        f"{h['end_load'] / 1e6:.3f} MPa in {h['rest_steps']} steps at rest, cracks {h['cracks'][0]} -> "
        f"{h['cracks'][1]}: {h['outcome']}"
        for h in record["holds"]
        if h.get("strain") is not None
    ]
    b = record["bracket"] or {}
    if b.get("lower") is not None:
        lines.append(
            f"  quasi-static bracket: {b['lower'] / 1e6:.3f}-{b['upper'] / 1e6:.3f} MPa "
            f"(width {100 * b['width']:.2f} %; {record['end']})"
        )
    elif b:
        lines.append(f"  quasi-static bracket: none ({b['why']}; {record['end']})")
    return lines
