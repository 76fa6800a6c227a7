# SPDX-License-Identifier: GPL-2.0-or-later
"""The five lab tests as whole runs: uniaxial, biaxial, tension, brazilian, envelope.

`run(test, params)` builds the specimen and the scene, runs the protocol,
measures the macro-properties (`vgcm.macro`) and writes OUT/<test>.json,
OUT/<test>.csv, PNG plots and VTK files; it returns the JSON dict.  The envelope's
unconfined run is the uniaxial test: it writes OUT/uniaxial.* (JSON with
`part_of: envelope`; the confined runs OUT/envelope_p<p>MPa.csv and _curve.png), so a
campaign need not run it twice.
`main(test)` is what the scripts in scripts/ call."""
import os
import time

from . import cli, macro, protocols, report


def _outputs(name, out, res, asm, p, law_handle, title):
    report.write_csv(os.path.join(out, name + ".csv"), res.curves)
    if p["plots"]:
        report.plot_curves(os.path.join(out, name + "_curve.png"), res, title)
        report.plot_cracks(os.path.join(out, name + "_cracks.png"), res, title)
        report.plot_pattern(os.path.join(out, name + "_pattern.png"), asm, law_handle, title)
    if p["vtk"]:
        report.scene_vtk(os.path.join(out, name), asm, title)


def _summary(res, p):
    c = res.curves
    d = {"steps": res.steps, "stop": res.stop,
         "cracks": {"tensile": int(c["cracks_tensile"][-1]), "shear": int(c["cracks_shear"][-1])}}
    if res.name == "brazilian":
        s, e = macro.peak(c["eps_a"], c["sigma_t"], drop=res.extra["peak_drop"], skip=res.extra["peak_skip"])
        d.update(peak_stress=s, peak_strain=e, tensile_strength_indirect=s, peak_load=float(c["P"].max()))
        return d
    tension = res.name == "tension"
    strain = -c["eps_a"] if tension else c["eps_a"]
    lat = -c["eps_l"] if tension else c["eps_l"]
    s, e = macro.peak(strain, c["load"], drop=res.extra["peak_drop"], skip=res.extra["peak_skip"])
    lo, hi = p["modulus_range"]
    d.update(peak_strain=e, modulus_method=f"least squares over the pre-peak samples at {100 * lo:g}-{100 * hi:g} % of the peak load")
    try:
        d["E"], d["nu"] = macro.elastic_moduli(strain, c["load"], lat, lo=lo, hi=hi, skip=res.extra["peak_skip"],
                                               drop=res.extra["peak_drop"])
    except ValueError as err:          # keep the strengths of a long run; say why E is missing
        d["E"], d["nu"], d["modulus_error"] = None, None, str(err)
    if tension:
        d.update(peak_stress=s, tensile_strength_direct=s)
    else:
        s3 = res.extra["confinement"]
        d.update(peak_stress=s + s3, peak_deviator=s, confinement=s3, iso_steps=res.extra["iso_steps"])
    return d


def _one(test, asm, mat, p, confinement=0.0):
    from yade.wrapper import Omega
    h = cli.scene(asm, mat, p)
    O = Omega()
    h["flexible_cells"] = sum(1 for c in range(len(asm.cells)) if O.bodies[c].shape.flexible)
    load = cli.loading(p)
    if test == "brazilian":
        plat = protocols.add_platens(asm, mat)
        return protocols.brazilian(asm, h, mat, plat, load), h
    return protocols.compression(asm, h, mat, confinement=confinement, tension=(test == "tension"), load=load), h


def run(test, p):
    """Run `test` with parameters p (cli.parameters); writes OUT/<test>.* and returns the JSON dict."""
    t0, c0 = time.time(), time.process_time()
    if test not in cli.EXTRA or test == "holds":
        raise ValueError(f"test must be one of {sorted(set(cli.EXTRA) - {'holds'})}, got {test!r} (hold tests: scripts/holds.py)")
    cli.check(p)                                    # bad input fails before any work
    mat, matkw = cli.make_material(p)
    out = p["OUT"]
    os.makedirs(out, exist_ok=True)
    t_spec, c_spec = time.time(), time.process_time()
    asm = cli.specimen(p, disc=(test == "brazilian"))
    t_spec, c_spec = time.time() - t_spec, time.process_time() - c_spec
    title = f"{test}: {p['model']}, {p['law']}, seed {p['seed']}, {len(asm.cells)} cells"
    def single(name, res, h, title):
        """The JSON dict of one test and its CSV/plots/VTK (of the scene just run)."""
        d = _summary(res, p)
        d.update(flexible_cells=h["flexible_cells"], loading_time_s=res.wall_time_s)
        _outputs(name, out, res, asm, p, h["law"], title)
        return d

    def stamp(d, name):
        # wall_time_s: the whole run; specimen_time_s: generating (or loading from the cache) the assembly,
        # loading_time_s: the protocol's engine loop (without scene building and output files);
        # cpu_time_s, specimen_cpu_s: the same in CPU seconds of this process (all its threads; less
        # sensitive than wall time to other jobs sharing the cores)
        d.update(test=name, cells=len(asm.cells), material=matkw, params=p, specimen_time_s=t_spec,
                 specimen_cpu_s=c_spec, cpu_time_s=time.process_time() - c0, wall_time_s=time.time() - t0)
        report.write_json(os.path.join(out, name + ".json"), d)
        return d

    if test != "envelope":
        res, h = _one(test, asm, mat, p, confinement=p.get("confinement", 0.0) if test == "biaxial" else 0.0)
        data = single(test, res, h, title)
    else:
        confs = sorted(float(s) for s in p["confinements"])
        if not confs or confs[0] != 0:
            raise ValueError(f"confinements must start with 0 (the uniaxial test fixes sigma_c), got {p['confinements']!r}")
        runs, steps, t_load = [], 0, 0.0
        for s3 in confs:
            res, h = _one("biaxial" if s3 > 0 else "uniaxial", asm, mat, p, confinement=s3)
            r = _summary(res, p)
            r["confinement"] = s3
            runs.append(r)
            steps += res.steps
            t_load += res.wall_time_s
            if s3 == 0:     # the uniaxial test itself: OUT/uniaxial.* (its CSV and curve too) as scripts/uniaxial.py writes them
                stamp(dict(single("uniaxial", res, h, title.replace("envelope", "uniaxial", 1)), part_of="envelope"),
                      "uniaxial")
                continue
            name = f"envelope_p{s3 / 1e6:g}MPa"
            report.write_csv(os.path.join(out, name + ".csv"), res.curves)
            if p["plots"]:
                report.plot_curves(os.path.join(out, name + "_curve.png"), res, f"{title}, p = {s3 / 1e6:g} MPa")
        s3s = [r["confinement"] for r in runs]
        s1s = [r["peak_stress"] for r in runs]
        sc = runs[0]["peak_stress"]
        mc = macro.mohr_coulomb(s3s, s1s)
        hb = macro.hoek_brown(s3s, s1s, sc)
        data = {"E": runs[0]["E"], "nu": runs[0]["nu"], "modulus_method": runs[0]["modulus_method"], "sigma_c": sc, "peak_stress": sc, "peak_strain": runs[0]["peak_strain"],
                "c": mc["c"], "phi_deg": mc["phi_deg"], "mc_k": mc["k"], "hb_m": hb["hb_m"], "hb_rms": hb["rms"],
                "confinements": s3s, "sigma1": s1s, "runs": runs, "steps": steps,
                "cracks": runs[0]["cracks"], "flexible_cells": h["flexible_cells"], "loading_time_s": t_load}
        if p["plots"]:
            report.plot_envelope(os.path.join(out, "envelope.png"), s3s, s1s, mc, hb, sc, title)
    return stamp(data, test)


def describe(data):
    """A few lines of the macro-properties for stdout."""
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
    lines.append(f"  cracks: {data['cracks']['tensile']} tensile, {data['cracks']['shear']} shear")
    return "\n".join(lines)


def main(test):
    p = cli.parameters(test)
    data = run(test, p)
    print(describe(data))
    print(f"wrote {os.path.join(p['OUT'], test + '.json')}")
    return data
