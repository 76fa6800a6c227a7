# SPDX-License-Identifier: GPL-2.0-or-later
"""vgcm — flexible Laguerre particles for rock fracture (VGCM2D family), a YADE plugin.

    import vgcm
    asm = vgcm.generate()                       # 80 x 160 mm, D 2-4 mm, seed 1
    asm.plot("specimen.png"); asm.to_vtk("specimen.vtk"); asm.save("specimen.npz")
    scene = vgcm.build(asm, vgcm.material())    # a YADE scene; vgcm.Scene
    result = vgcm.protocols.compression(scene)  # a uniaxial test
    vgcm.run(1000)                              # O.run(1000, True) that never loses an error

Where things are:
    generation   GenerationParams: what a specimen is made of
    packing, mesh, geometry, assembly   circles -> Laguerre cells -> meshes -> Assembly (+ on-disk cache)
    material     TABLE1 (the source's parameter sets) and material()
    scene        build() -> Scene, run(), MODELS
    lobatto      the Gauss-Lobatto points and weights of the contact edges
    boundary     specimen faces and Brazilian platens
    loading      Loading (rates, ramp, servo, stop rules), the Control interface, the sampled stepping loop
    stops        why a run stopped: values (Why) with their messages (Stop)
    controls     the loading controls by name: constant (loading), adaptive, bracket (hold tests)
    adaptive, brackets   the adaptive control; the hold-test bracket of the quasi-static strength
    protocols    the lab procedures: compression (uniaxial, biaxial, tension), brazilian
    macro        macro-properties from the curves: E, nu, peak, Mohr-Coulomb, Hoek-Brown
    outputs      every file written (JSON, CSV, VTK);  plots: every PNG
    series       the VTK time series of a run (frames for ParaView);  render: its pictures, by VTK off screen
    parameters   every script parameter declared once (default, range, doc, check), the key=value parser;
                 rules: the allowed ranges
    config       a lab test's parameters: the script's values, the checks that tie two together, the objects they make
    lab          the registry of lab tests and the whole runs the scripts make
    summary      the macro-properties of one loading run as the lab tests report them, and their stdout lines
    evidence     how quasi-static a result is: its control's holds, or the committed reference's error at its rate
    results      finished runs read back from their folders, and the summary table of a batch
    jobs, executors   campaigns of lab tests as jobs (resumable), run by Dask (local or Slurm) or yade-batch
    calibrate    calibration of micro-parameters to lab targets

The C++ classes (Vgcm..., Law2_VgcmGeom_VgcmPhys_CohesiveFrictional) live in
yade.wrapper.  Importing vgcm needs neither YADE nor numpy; the names below
load their module on first use.
"""

import importlib

from .generation import GenerationParams
from .material import TABLE1, material

_HOME = {
    "Assembly": "assembly",
    "from_circles": "assembly",
    "generate": "assembly",
    "build": "scene",
    "run": "scene",
    "Scene": "scene",
    "MODELS": "scene",
}
_MODULES = (
    "adaptive",
    "assembly",
    "boundary",
    "brackets",
    "calibrate",
    "config",
    "controls",
    "evidence",
    "executors",
    "generation",
    "geometry",
    "jobs",
    "lab",
    "loading",
    "lobatto",
    "macro",
    "mesh",
    "outputs",
    "packing",
    "parameters",
    "plots",
    "protocols",
    "render",
    "results",
    "rules",
    "scene",
    "series",
    "stops",
    "summary",
)

__all__ = [
    "Assembly",
    "from_circles",
    "GenerationParams",
    "MODELS",
    "Scene",
    "build",
    "generate",
    "lab",
    "lobatto",
    "macro",
    "material",
    "protocols",
    "run",
    "TABLE1",
]


def __getattr__(name):
    if name in _HOME:
        value = getattr(importlib.import_module(f".{_HOME[name]}", __name__), name)
    elif name in _MODULES:
        value = importlib.import_module(f".{name}", __name__)
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_HOME) | set(_MODULES))
