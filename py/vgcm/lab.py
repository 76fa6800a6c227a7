# SPDX-License-Identifier: GPL-2.0-or-later
"""The lab tests as whole runs, and their registry.

    TESTS[name]      what each test is: its own parameters (declared in vgcm.parameters), its
                     specimen ('rectangle' or 'disc') and how it runs
    run(test, p)     parameters -> specimen -> scene -> procedure (vgcm.protocols) -> macro-properties
                     (vgcm.summary, vgcm.macro) -> files in p['OUT']; returns the JSON dict
    describe(data)   a few lines of that dict for stdout (vgcm.summary.describe)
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

import os
import time
from dataclasses import dataclass
from typing import Callable, Optional

from . import boundary, config, macro, outputs, parameters, plots, protocols
from .summary import describe, macro_summary


@dataclass(frozen=True)
class LabTest:
    """One lab test of the registry.

    name        its name (vgcm.parameters.TESTS)
    specimen    'rectangle' or 'disc'
    procedure   (scene, p, load, observers) -> vgcm.protocols.Result, for a test that is one loading run
                (observers: vgcm.loading.Observer's of the loading, `LabRun.observers`)
    runner      the whole run (_one, _envelope): (LabRun) -> the JSON dict
    parameters  its own parameters and their defaults, beside those every test shares (declared in
                vgcm.parameters)"""

    name: str
    specimen: str
    runner: Callable
    procedure: Optional[Callable] = None

    @property
    def parameters(self):
        return config.TEST_PARAMETERS[self.name]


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
    clock: tuple  # (wall, cpu) at the start
    specimen_time: tuple  # (wall, cpu) seconds to generate or read the specimen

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
        summary = macro_summary(res, self.p)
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
        summary.update(
            test=name,
            cells=len(self.asm.cells),
            material=self.material_keywords,
            params=self.p,
            specimen_time_s=self.specimen_time[0],
            specimen_cpu_s=self.specimen_time[1],
            cpu_time_s=time.process_time() - self.clock[1],
            wall_time_s=time.time() - self.clock[0],
        )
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
    return {
        "series": {
            "pvd": os.path.relpath(s.pvd, out),
            "every": s.every,
            "frames": len(s.frames),
            "bytes": size,
            "write_time_s": s.write_time_s,
        }
    }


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
        r = macro_summary(res, p)
        r["confinement"] = s3
        runs.append(r)
        steps += res.steps
        t_load += res.wall_time_s
        if (
            s3 == 0
        ):  # the uniaxial test itself: OUT/uniaxial.* (its CSV and curve too) as scripts/uniaxial.py writes them
            run.stamp(
                dict(
                    run.results("uniaxial", res, scene, title.replace("envelope", "uniaxial", 1), observers),
                    part_of="envelope",
                ),
                "uniaxial",
            )
            continue
        r.update(_series(observers, out))
        outputs.write_csv(os.path.join(out, name + ".csv"), res.curves)
        if p["plots"]:
            plots.plot_curves(os.path.join(out, name + "_curve.png"), res, f"{title}, p = {s3 / 1e6:g} MPa")
    s3s = [r["confinement"] for r in runs]
    s1s = [r["peak_stress"] for r in runs]
    sc = runs[0]["peak_stress"]
    fits = macro.mohr_coulomb_fits(s3s, s1s, sc, p.get("fit_range"))
    mc = fits["mc_free"]  # c, phi_deg, mc_k: the free-intercept fit over every confinement
    hb = macro.hoek_brown(s3s, s1s, sc)
    data = {
        "E": runs[0]["E"],
        "nu": runs[0]["nu"],
        "modulus_method": runs[0]["modulus_method"],
        "sigma_c": sc,
        "peak_stress": sc,
        "peak_strain": runs[0]["peak_strain"],
        "c": mc["c"],
        "phi_deg": mc["phi_deg"],
        "mc_k": mc["k"],
        **fits,
        "hb_m": hb["hb_m"],
        "hb_rms": hb["rms"],
        "confinements": s3s,
        "sigma1": s1s,
        "runs": runs,
        "steps": steps,
        "cracks": runs[0]["cracks"],
        "flexible_cells": scene.flexible_cells,
        "loading_time_s": t_load,
    }
    if p["plots"]:
        plots.plot_envelope(
            os.path.join(out, "envelope.png"),
            s3s,
            s1s,
            mc,
            hb,
            sc,
            title,
            anchored=fits["mc_anchored"],
            range_fits=(fits["mc_free_range"], fits["mc_anchored_range"]),
        )
    return run.stamp(data, "envelope")


def _platens(scene, p):
    """The Brazilian platens on the disc of `scene`, with p's platen_width, platen_friction and platen_law."""
    boundary.add_platens(scene, width=p["platen_width"], friction=p["platen_friction"], law=p["platen_law"])
    return scene


TESTS = {
    "uniaxial": LabTest(
        "uniaxial",
        "rectangle",
        _one,
        lambda scene, p, load, obs: protocols.compression(scene, load=load, observers=obs),
    ),
    "biaxial": LabTest(
        "biaxial",
        "rectangle",
        _one,
        lambda scene, p, load, obs: protocols.compression(
            scene, confinement=p["confinement"], load=load, observers=obs
        ),
    ),
    "tension": LabTest(
        "tension",
        "rectangle",
        _one,
        lambda scene, p, load, obs: protocols.compression(scene, tension=True, load=load, observers=obs),
    ),
    "brazilian": LabTest(
        "brazilian", "disc", _one, lambda scene, p, load, obs: protocols.brazilian(_platens(scene, p), load, obs)
    ),
    "envelope": LabTest("envelope", "rectangle", _envelope),
    # the uniaxial test with control='bracket' (vgcm.brackets): hold tests at `levels`, or by bisection if ()
    "holds": LabTest(
        "holds",
        "rectangle",
        _one,
        lambda scene, p, load, obs: protocols.compression(scene, load=load, observers=obs),
    ),
}
assert tuple(TESTS) == parameters.TESTS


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
    print(
        f"hidden seeds: {len(i['hidden'])}, inner nodes moved to the centroid: {i['inner_moved']}, "
        f"relaxation: {i['relax_steps']} steps (unbalanced force {i['relax_unbalanced']:.2g})"
    )
    print(f"area {asm.area():.9g} m^2 (outline {asm.outline_area():.9g}), shortest contact edge {i['min_edge']:.3g} m")
    print(
        f"time: packing {i['time_packing']:.2f} s, tessellation {i['time_tessellation']:.3f} s, "
        f"cell meshes and contacts {i['time_mesh']:.3f} s"
    )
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
