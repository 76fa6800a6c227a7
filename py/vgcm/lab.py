# SPDX-License-Identifier: GPL-2.0-or-later
"""The lab tests as whole runs, and their registry.

    TESTS[name]      what each test is: its own parameters (beside vgcm.config.PARAMETERS), its
                     specimen ('rectangle' or 'disc') and how it runs
    run(test, p)     parameters -> specimen -> scene -> procedure (vgcm.protocols) -> macro-properties
                     (vgcm.macro) -> files in p['OUT']; returns the JSON dict
    describe(data)   a few lines of that dict for stdout
    main(test)       what the scripts in scripts/ call: parse the command line, run, print
    write_specimen   scripts/specimen.py: a specimen's picture, VTK and data file

Tests: uniaxial, biaxial, tension, brazilian, envelope (uniaxial + biaxial at each
of `confinements`, with the Mohr-Coulomb fits of `vgcm.macro.mohr_coulomb_fits`,
free and anchored at sigma_c, over every confinement and over `fit_range`, and
the Hoek-Brown fit), holds (the uniaxial test with control='bracket': hold tests at `levels`,
or by bisection, `vgcm.brackets`).

Files (vgcm.outputs, vgcm.plots): OUT/<test>.json, OUT/<test>.csv, PNG plots
(<test>_curve, _cracks, _pattern) and VTK files (<test>_cells, _triangles,
_points); with vtk_every > 0 the VTK time series OUT/<test>.pvd (vgcm.series).
The envelope's unconfined run is the uniaxial test: it writes OUT/uniaxial.*
(JSON with `part_of: envelope`; the confined runs OUT/envelope_p<p>MPa.csv
and _curve.png), so a campaign need not run it twice."""
from dataclasses import dataclass
import os
import time
from typing import Callable, Optional

from . import boundary, config, macro, outputs, plots, protocols, stops


@dataclass(frozen=True)
class LabTest:
    """One lab test of the registry.

    parameters  its own parameters and their defaults (beside vgcm.config.PARAMETERS)
    specimen    'rectangle' or 'disc'
    procedure   (scene, p, load, observers) -> vgcm.protocols.Result, for a test that is one loading run
                (observers: vgcm.loading.Observer's of the loading, `LabRun.observers`)
    runner      the whole run (_one, _envelope): (LabRun) -> the JSON dict"""
    parameters: dict
    specimen: str
    runner: Callable
    procedure: Optional[Callable] = None


@dataclass
class LabRun:
    """A run in progress: its parameters, material, specimen, output folder and clocks."""
    test: str
    p: dict
    material: object
    material_keywords: dict
    asm: object
    out: str
    title: str
    clock: tuple           # (wall, cpu) at the start
    specimen_time: tuple   # (wall, cpu) seconds to generate or read the specimen

    def observers(self, name):
        """The observers of loading run `name` from the parameters: [vgcm.series.Series] writing OUT/<name>.pvd
        every vtk_every samples, or [] (vtk_every = 0)."""
        if not self.p.get("vtk_every"):
            return []
        from .series import Series
        return [Series(self.out, name, self.p["vtk_every"])]

    def results(self, name, res, scene, title, observers=()):
        """The JSON dict of one loading run and its CSV, plots and VTK files (of the scene just run); `series`
        describes its VTK time series, if `observers` (LabRun.observers) wrote one."""
        summary = _summary(res, self.p)
        summary.update(flexible_cells=scene.flexible_cells, loading_time_s=res.wall_time_s)
        summary.update(_series(observers, self.out))
        outputs.write_csv(os.path.join(self.out, name + ".csv"), res.curves)
        if self.p["plots"]:
            plots.plot_curves(os.path.join(self.out, name + "_curve.png"), res, title)
            plots.plot_cracks(os.path.join(self.out, name + "_cracks.png"), res, title)
            plots.plot_pattern(os.path.join(self.out, name + "_pattern.png"), scene, title)
        if self.p["vtk"]:
            outputs.scene_vtk(os.path.join(self.out, name), scene, title)
        return summary

    def stamp(self, summary, name):
        """Add the inputs and the times to summary and write OUT/<name>.json.

        wall_time_s: the whole run; specimen_time_s: generating (or loading from the cache) the assembly,
        loading_time_s: the protocol's engine loop (without scene building and output files);
        cpu_time_s, specimen_cpu_s: the same in CPU seconds of this process (all its threads; less
        sensitive than wall time to other jobs sharing the cores)"""
        summary.update(test=name, cells=len(self.asm.cells), material=self.material_keywords, params=self.p,
                       specimen_time_s=self.specimen_time[0], specimen_cpu_s=self.specimen_time[1],
                       cpu_time_s=time.process_time() - self.clock[1], wall_time_s=time.time() - self.clock[0])
        outputs.write_json(os.path.join(self.out, name + ".json"), summary)
        return summary

    def scene(self):
        """A new scene of the specimen with the run's parameters (vgcm.config.make_scene)."""
        return config.make_scene(self.asm, self.material, self.p)


def _series(observers, out):
    """{'series': the VTK time series' .pvd (relative to OUT), frames, bytes, write_time_s}, or {} without one."""
    from .series import Series
    s = next((o for o in observers if isinstance(o, Series)), None)
    if s is None:
        return {}
    size = sum(os.path.getsize(p) for _, paths in s.frames for p in paths.values()) + os.path.getsize(s.pvd)
    return {"series": {"pvd": os.path.relpath(s.pvd, out), "every": s.every, "frames": len(s.frames), "bytes": size,
                       "write_time_s": s.write_time_s}}


def _summary(res, p):
    """The macro-properties of one loading run (vgcm.macro) and how it ended."""
    c = res.curves
    summary = {"steps": res.steps, **stops.as_json(res.stop),
               "cracks": {"tensile": int(c["cracks_tensile"][-1]), "shear": int(c["cracks_shear"][-1])}}
    if res.name == "brazilian":
        s, e = _peak(res, c["eps_a"], c["sigma_t"])
        i = _peak_row(c["eps_a"], c["sigma_t"], s, e)
        summary.update(peak_stress=s, peak_strain=e, tensile_strength_indirect=s,
                       peak_load=float(c["P"][i]) if i is not None else float(c["P"].max()))
        summary.update(_evidence(res, c["eps_a"], c["sigma_t"], s, e))
        summary.update(_circle_contacts(c, i))
        summary.update(_cracks_at_peak(c, i, "the disc turned or slid between the platens (raise platen_friction)"))
        return summary
    tension = res.name == "tension"
    strain = -c["eps_a"] if tension else c["eps_a"]
    lat = -c["eps_l"] if tension else c["eps_l"]
    s, e = _peak(res, strain, c["load"])
    lo, hi = p["modulus_range"]
    summary.update(peak_strain=e, modulus_method=f"least squares over the pre-peak samples at "
                                                 f"{100 * lo:g}-{100 * hi:g} % of the peak load")
    try:
        summary["E"], summary["nu"] = macro.elastic_moduli(strain, c["load"], lat, lo=lo, hi=hi,
                                                           skip=res.extra["peak_skip"], drop=res.extra["peak_drop"])
    except ValueError as err:          # keep the strengths of a long run; say why E is missing
        summary["E"], summary["nu"], summary["modulus_error"] = None, None, str(err)
    secants = res.extra.get("secants")
    if secants:                        # a control's state at rest: E and nu as secants (vgcm.loading.Control)
        origin, at_rest, method = secants
        E, nu = macro.secant_moduli(origin, at_rest, -1.0 if tension else 1.0)
        summary.update(E_curve=summary["E"], nu_curve=summary["nu"], E=E, nu=nu, modulus_method=method)
    if tension:
        summary.update(peak_stress=s, tensile_strength_direct=s)
    else:
        s3 = res.extra["confinement"]
        summary.update(peak_stress=s + s3, peak_deviator=s, confinement=s3, iso_steps=res.extra["iso_steps"])
    summary.update(_evidence(res, strain, c["load"], s, e))
    i = _peak_row(strain, c["load"], s, e)
    summary.update(_circle_contacts(c, i))
    summary.update(_cracks_at_peak(c, i, "the specimen moved as a rigid body or its faces slipped"))
    return summary


def _peak(res, strain, load):
    """(peak load, strain at the peak) by vgcm.macro.peak, sought from the control's `peak_from` row on (after an
    adaptive rewind the earlier rows carry the fast pass's overstress)."""
    k = res.extra.get("peak_from", 0)
    return macro.peak(strain[k:], load[k:], drop=res.extra["peak_drop"], skip=0 if k else res.extra["peak_skip"])


def _cracks_at_peak(c, i, cause):
    """cracks_at_peak {tensile, shear} in the row i of the peak, and not_a_strength: '' or, when no contact point
    had broken by the peak nor broke after it, why that peak is no strength (a load that rises and falls without
    a crack is a mechanism, not a fracture: `cause`); vgcm.jobs keeps such a run out of the results.  With the
    bilinear law the peak can come while the contact points soften, before the first one breaks: cracks after
    the peak make it a fracture."""
    if i is None:
        return {}
    n = {"tensile": int(c["cracks_tensile"][i]), "shear": int(c["cracks_shear"][i])}
    cracks_at_end = int(c["cracks_tensile"][-1]) + int(c["cracks_shear"][-1])     # broken points stay broken
    why = "" if cracks_at_end else f"no crack at the peak nor after it: {cause}; the peak is not a strength"
    return {"cracks_at_peak": n, "not_a_strength": why}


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
    return {"circle_contacts_at_peak": at("circle_contacts"), "circle_contacts_compressed_at_peak": at("circle_contacts_compressed")}


def _evidence(res, strain, load, peak, peak_strain):
    """What says how the run was loaded and how quasi-static its peak is: `loading` (every field of its
    vgcm.loading.Loading: the control and its settings), `control` (adaptive: steps per phase, the
    rewind and the hold, vgcm.adaptive.Adaptive.record; constant: None) and `quasi_static` at the peak
    sample: speed_at_peak (the speed factor, a multiple of loading.rate), rate_at_peak [m per step],
    rate_at_peak_vs_default (over the test's default rate, vgcm.loading.RATE or BRAZILIAN_RATE),
    unbalanced_at_peak (VgcmIntegrator.unbalanced)."""
    x = res.extra
    if "loading" not in x:
        return {}
    c = res.curves
    i = _peak_row(strain, load, peak, peak_strain)
    qs = None
    if i is not None:
        rate = float(c["speed"][i]) * x["loading"]["rate"]
        qs = {"speed_at_peak": float(c["speed"][i]), "rate_at_peak": rate, "rate_at_peak_vs_default": rate / x["default_rate"],
              "unbalanced_at_peak": float(c["unbalanced"][i])}
    return {"loading": x["loading"], "control": x["control"], "quasi_static": qs}


def _one(run):
    """A test that is one loading run: its procedure on a new scene."""
    scene = run.scene()
    observers = run.observers(run.test)
    res = TESTS[run.test].procedure(scene, run.p, config.make_loading(run.p), observers)
    return run.stamp(run.results(run.test, res, scene, run.title, observers), run.test)


def _envelope(run):
    """The uniaxial test and a biaxial test at each confinement; Mohr-Coulomb and Hoek-Brown fits."""
    p, out, title = run.p, run.out, run.title
    confs = sorted(float(s) for s in p["confinements"])
    if not confs or confs[0] != 0:
        raise ValueError(f"confinements must start with 0 (the uniaxial test fixes sigma_c), got {p['confinements']!r}")
    runs, steps, t_load = [], 0, 0.0
    for s3 in confs:
        scene = run.scene()
        name = "uniaxial" if s3 == 0 else f"envelope_p{s3 / 1e6:g}MPa"
        observers = run.observers(name)
        res = protocols.compression(scene, confinement=s3, load=config.make_loading(p), observers=observers)
        r = _summary(res, p)
        r["confinement"] = s3
        runs.append(r)
        steps += res.steps
        t_load += res.wall_time_s
        if s3 == 0:     # the uniaxial test itself: OUT/uniaxial.* (its CSV and curve too) as scripts/uniaxial.py writes them
            run.stamp(dict(run.results("uniaxial", res, scene, title.replace("envelope", "uniaxial", 1), observers),
                           part_of="envelope"), "uniaxial")
            continue
        r.update(_series(observers, out))
        outputs.write_csv(os.path.join(out, name + ".csv"), res.curves)
        if p["plots"]:
            plots.plot_curves(os.path.join(out, name + "_curve.png"), res, f"{title}, p = {s3 / 1e6:g} MPa")
    s3s = [r["confinement"] for r in runs]
    s1s = [r["peak_stress"] for r in runs]
    sc = runs[0]["peak_stress"]
    fits = macro.mohr_coulomb_fits(s3s, s1s, sc, p.get("fit_range"))
    mc = fits["mc_free"]       # c, phi_deg, mc_k: the free-intercept fit over every confinement
    hb = macro.hoek_brown(s3s, s1s, sc)
    data = {"E": runs[0]["E"], "nu": runs[0]["nu"], "modulus_method": runs[0]["modulus_method"], "sigma_c": sc,
            "peak_stress": sc, "peak_strain": runs[0]["peak_strain"],
            "c": mc["c"], "phi_deg": mc["phi_deg"], "mc_k": mc["k"], **fits, "hb_m": hb["hb_m"], "hb_rms": hb["rms"],
            "confinements": s3s, "sigma1": s1s, "runs": runs, "steps": steps,
            "cracks": runs[0]["cracks"], "flexible_cells": scene.flexible_cells, "loading_time_s": t_load}
    if p["plots"]:
        plots.plot_envelope(os.path.join(out, "envelope.png"), s3s, s1s, mc, hb, sc, title, anchored=fits["mc_anchored"],
                            range_fits=(fits["mc_free_range"], fits["mc_anchored_range"]))
    return run.stamp(data, "envelope")


def _platens(scene, p):
    """The Brazilian platens on the disc of `scene`, with p's platen_width and platen_friction."""
    boundary.add_platens(scene, width=p["platen_width"], friction=p["platen_friction"])
    return scene


P = config.TEST_PARAMETERS      # each test's own parameters and defaults (vgcm.config)
TESTS = {
    "uniaxial": LabTest(P["uniaxial"], "rectangle", _one,
                        lambda scene, p, load, obs: protocols.compression(scene, load=load, observers=obs)),
    "biaxial": LabTest(P["biaxial"], "rectangle", _one,
                       lambda scene, p, load, obs: protocols.compression(scene, confinement=p["confinement"], load=load,
                                                                         observers=obs)),
    "tension": LabTest(P["tension"], "rectangle", _one,
                       lambda scene, p, load, obs: protocols.compression(scene, tension=True, load=load, observers=obs)),
    "brazilian": LabTest(P["brazilian"], "disc", _one,
                         lambda scene, p, load, obs: protocols.brazilian(_platens(scene, p), load, obs)),
    "envelope": LabTest(P["envelope"], "rectangle", _envelope),
    # the uniaxial test with control='bracket' (vgcm.brackets): hold tests at `levels`, or by bisection if ()
    "holds": LabTest(P["holds"], "rectangle", _one,
                     lambda scene, p, load, obs: protocols.compression(scene, load=load, observers=obs)),
}
assert set(TESTS) == set(P)


def run(test, p):
    """Run lab test `test` with parameters p (vgcm.config.parameters); writes its files to p['OUT'] and
    returns the JSON dict.  Bad parameters fail before any work."""
    clock = (time.time(), time.process_time())
    if test not in TESTS:
        raise ValueError(f"test must be one of {sorted(TESTS)}, got {test!r}")
    config.check(p)
    mat, matkw = config.make_material(p)
    out = p["OUT"]
    os.makedirs(out, exist_ok=True)
    t_spec, c_spec = time.time(), time.process_time()
    asm = config.make_specimen(p, disc=(TESTS[test].specimen == "disc"))
    t_spec, c_spec = time.time() - t_spec, time.process_time() - c_spec
    title = f"{test}: {p['model']}, {p['law']}, seed {p['seed']}, {len(asm.cells)} cells"
    return TESTS[test].runner(LabRun(test, p, mat, matkw, asm, out, title, clock, (t_spec, c_spec)))


def describe(data):
    """A few lines of the macro-properties (hold tests: one line per hold) for stdout."""
    m = lambda k: f"{data[k] / 1e6:.2f} MPa" if data.get(k) is not None else "-"
    lines = [f"{data['test']}: {data['params']['model']}, {data['params']['law']}, {data['cells']} cells, "
             f"{data['steps']} steps, {data['wall_time_s']:.1f} s"]
    if data["params"].get("flexible_band") is not None:
        lines.append(f"  mixed scene: {data['flexible_cells']} flexible cells (central band "
                     f"{data['params']['flexible_band']:g} x height), {data['cells'] - data['flexible_cells']} rigid")
    if data.get("E") is not None:
        lines.append(f"  E = {data['E'] / 1e9:.2f} GPa, nu = {data['nu']:.3f} ({data['modulus_method']})")
    for k in ("peak_stress", "tensile_strength_direct", "tensile_strength_indirect", "sigma_c", "c"):
        if k in data:
            lines.append(f"  {k} = {m(k)}")
    for k, unit in (("phi_deg", "deg"), ("hb_m", "")):
        if k in data:
            lines.append(f"  {k} = {data[k]:.2f} {unit}")
    fits = [(k, what) for k, what in (("mc_free", "free intercept"), ("mc_anchored", "anchored at sigma_c"),
                                      ("mc_free_range", "free intercept"), ("mc_anchored_range", "anchored at sigma_c"))
            if data.get(k)]
    if fits:
        lines.append("  Mohr-Coulomb fits (c, phi, k, rms of sigma_1; c and phi_deg above: the first):")
    for k, what in fits:
        f = data[k]
        where = f"{what}, sigma_3 {f['range'][0] / 1e6:g}-{f['range'][1] / 1e6:g} MPa"
        lines.append(f"    {where}: " + (f["error"] if "error" in f else
                                          f"{f['c'] / 1e6:.2f} MPa, {f['phi_deg']:.2f} deg, {f['k']:.3f}, {f['rms'] / 1e6:.2f} MPa"))
    lines.append(f"  cracks: {data['cracks']['tensile']} tensile, {data['cracks']['shear']} shear")
    lines += _hold_lines(data.get("control"))
    if data.get("circle_contacts_at_peak") is not None:
        lines.append(f"  circle contacts at the peak: {data['circle_contacts_at_peak']} "
                     f"({data['circle_contacts_compressed_at_peak']} in compression)")
    return "\n".join(lines)


def _hold_lines(record):
    """The holds and the bracket of a control record that has them (vgcm.brackets), as lines."""
    if not isinstance(record, dict) or "holds" not in record or "bracket" not in record:
        return []
    lines = [f"  hold at strain {h['strain']:.4e} (asked {h['level']:.4e}): {h['start_load'] / 1e6:.3f} -> "
             f"{h['end_load'] / 1e6:.3f} MPa in {h['rest_steps']} steps at rest, cracks {h['cracks'][0]} -> "
             f"{h['cracks'][1]}: {h['outcome']}" for h in record["holds"] if h.get("strain") is not None]
    b = record["bracket"] or {}
    if b.get("lower") is not None:
        lines.append(f"  quasi-static bracket: {b['lower'] / 1e6:.3f}-{b['upper'] / 1e6:.3f} MPa "
                     f"(width {100 * b['width']:.2f} %; {record['end']})")
    elif b:
        lines.append(f"  quasi-static bracket: none ({b['why']}; {record['end']})")
    return lines


def write_specimen(params):
    """scripts/specimen.py: generate the specimen of `params` (vgcm.config.specimen_parameters: the
    fields of vgcm.generate and `out`), write out.png, out.vtk and out.npz, print what it is."""
    from .assembly import generate
    params = dict(params)
    out = params.pop("out")
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    asm = generate(**params)
    asm.plot(out + ".png")
    asm.to_vtk(out + ".vtk")
    asm.save(out + ".npz")
    i = asm.info
    print(f"{asm!r}")
    print(f"hidden seeds: {len(i['hidden'])}, inner nodes moved to the centroid: {i['inner_moved']}, "
          f"relaxation: {i['relax_steps']} steps (unbalanced force {i['relax_unbalanced']:.2g})")
    print(f"area {asm.area():.9g} m^2 (outline {asm.outline_area():.9g}), shortest contact edge {i['min_edge']:.3g} m")
    print(f"time: packing {i['time_packing']:.2f} s, tessellation {i['time_tessellation']:.3f} s, "
          f"cell meshes and contacts {i['time_mesh']:.3f} s")
    print(f"wrote {out}.png {out}.vtk {out}.npz")
    return asm


#: set to 1 for the traceback of a refused parameter (scripts print one line and exit with status 2)
DEBUG_VARIABLE = "VGCM_DEBUG"


def refuse(script, err):
    """A refused parameter, from a script: `script: error: message` on stderr and exit status 2 (the traceback
    only with VGCM_DEBUG=1); from the Python API the ValueError stays."""
    import sys
    if os.environ.get(DEBUG_VARIABLE) == "1":
        raise err
    print(f"{script}: error: {err}", file=sys.stderr, flush=True)
    sys.exit(2)


def main(test):
    """Run `test` with the parameters of the command line (vgcm.config.parameters), print its summary.  A bad
    parameter is refused before any work (`refuse`)."""
    try:
        p = config.parameters(test)
        config.check(p)
        config.make_material(p)
    except ValueError as err:
        refuse(f"{test}.py", err)
    data = run(test, p)
    print(describe(data))
    if data.get("not_a_strength"):
        print(f"WARNING: {data['not_a_strength']}")
    print(f"wrote {os.path.join(p['OUT'], test + '.json')}")
    return data
