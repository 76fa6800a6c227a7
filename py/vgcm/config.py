# SPDX-License-Identifier: GPL-2.0-or-later
"""The parameters of the lab scripts: defaults, parsing, checks, and the library
objects they describe (material, loading, specimen, scene).

    yade -n -x scripts/uniaxial.py [key=value ...]
    yade-batch table.txt scripts/uniaxial.py        # columns: any parameter below
    YADE_BATCH=table.txt:2 yade -n -x scripts/uniaxial.py

`parameters(test)` reads `PARAMETERS` (the defaults of every test) and the
test's own ones (`TEST_PARAMETERS[test]`), then the yade-batch table
line (`yade.utils.readParamsFromTable`), then `key=value` arguments (Python
literals; bare words are strings).  `check` refuses bad values before any work.

Choosing `model` and `law` selects the Table-1 set of formulation §9
(`table1_set`: rigid models K_n = 109.83e8 kPa/m; bilinear: its own mu,
sigma_t, tau, G_f); any keyword of `vgcm.material` given explicitly (not None)
overrides the set (`make_material`).

`flexible_band` makes a mixed scene (`flexible_mask`): flexible cells in a
central horizontal band, rigid cells elsewhere (docs/studies/tradeoffs-reduced.md)."""

import ast
import sys

from .loading import BRAZILIAN_RATE, RATE, Loading
from .material import FE_DEFAULTS, TABLE1

MATERIAL_KEYS = (
    "kn",
    "eta",
    "mu",
    "sigma_t",
    "tau",
    "gfn",
    "gfs",
    "damage",
    "fe_young",
    "fe_poisson",
    "density",
    "thickness",
)

#: every script parameter with its default; those of one test only are in vgcm.lab.TESTS
PARAMETERS = dict(
    model="flexible",  # 'flexible' | 'rigid' | 'pcm-flexible' | 'pcm-rigid'
    law="brittle",  # 'brittle' | 'bilinear'
    seed=1,  # assembly seed
    OUT="out",  # output folder
    points=3,  # Lobatto points per edge (PCM models: 1)
    threads=0,  # OpenMP threads; 0: as many as yade runs (yade -j N)
    damping=0.7,  # local non-viscous damping alpha
    mass_scaling=True,  # Gershgorin mass scaling with O.dt = 1 (else real masses)
    new_contacts=True,  # detect contacts between cells that were not Laguerre neighbours (VgcmCollider)
    # width of such a circle contact as a multiple of the smaller radius, > 0 (2: the smaller diameter):
    # its stiffness k_n = K_n x width x thickness (cohesionless: no strength from it)
    circle_width=2.0,
    # mixed scene.  None: every cell as the model says.  A float f in (0, 1]: the cells whose area
    # centroid lies within the central horizontal band of height f x the specimen height (|y - y_mid|
    # <= f H / 2; Brazilian disc: H = D, the band around the horizontal diameter, containing the disc
    # centre where the splitting crack starts; the platen contacts stay outside it for f < 1) are
    # flexible, the others rigid.  Needs model 'flexible' or 'pcm-flexible': the material is then the
    # flexible Table-1 set, so K_n = 211.56e8 kPa/m is used for every contact, rigid ones included.
    flexible_band=None,
    rate=RATE,  # loading displacement per step [m] (Brazilian: BRAZILIAN_RATE, see vgcm.lab.TESTS)
    ramp_steps=Loading.ramp_steps,
    peak_drop=Loading.peak_drop,
    stop_fraction=Loading.stop_fraction,
    post_peak_strain=Loading.post_peak_strain,
    max_strain=Loading.max_strain,
    max_steps=Loading.max_steps,
    sample_every=Loading.sample_every,
    servo=Loading.servo,  # quasi-static servo on the unbalanced force ratio; 0: constant rate
    control=Loading.control,  # 'constant' | 'adaptive' (fast pass, rewind, hold, slow pass: vgcm.loading.Loading)
    fast=Loading.fast,
    slow=Loading.slow,
    rewind=Loading.rewind,
    fallback=Loading.fallback,
    probe=Loading.probe,
    snapshot_every=Loading.snapshot_every,
    settle_steps=Loading.settle_steps,
    settle_unbalanced=Loading.settle_unbalanced,
    hold_max=Loading.hold_max,
    after_peak=Loading.after_peak,
    levels=Loading.levels,
    bracket_width=Loading.bracket_width,
    max_holds=Loading.max_holds,  # control='bracket'
    progress=Loading.progress,  # seconds between progress lines; 0: silent
    modulus_range=(0.05, 0.25),  # E, nu: regression over this range of the peak load (vgcm.macro)
    dmin=0.002,
    dmax=0.004,  # grain diameters [m]
    width=0.08,
    height=0.16,  # rectangle [m]
    diameter=0.08,  # Brazilian disc [m]
    porosity=0.10,  # generation porosity
    plots=True,  # PNG files
    vtk=True,  # VTK files of the final state
    # VTK time series (vgcm.series, OUT/<test>.pvd for ParaView): a frame every vtk_every samples of the curves
    # (integer >= 0; 0: none); the main job has ~5000 samples: vtk_every=200 gives 26 frames
    vtk_every=0,
    assembly_cache="~/.cache/vgcm/assemblies",  # '' : always generate
    **{k: None for k in MATERIAL_KEYS},
)


def _literal(text):
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


#: the strain limit and step budget of the biaxial test and the envelope (docs/lab-tests.md, stop rules): confined
#: tests reach their peak later (1.6-2.1 % strain at 30 MPa)
CONFINED = {"max_strain": 0.04, "max_steps": 1_000_000}

#: each lab test's own parameters and their defaults, beside PARAMETERS (vgcm.lab.TESTS: how each runs)
TEST_PARAMETERS = {
    "uniaxial": {},
    "biaxial": dict(CONFINED, confinement=10e6, iso_steps=Loading.iso_steps),
    "tension": {},
    # sigma_t,ind needs a slower rate than sigma_c (vgcm.loading); platen_width: the platen contacts' width / the
    # disc cell's radius (> 0); platen_friction: their friction coefficient (None: the material's mu_c, else
    # >= 0); vgcm.boundary.add_platens, checked by check_contacts
    "brazilian": {"rate": BRAZILIAN_RATE, "platen_width": 2.0, "platen_friction": None},
    # fit_range: None, or (lo, hi) [Pa]: the Mohr-Coulomb fits again over the peaks with lo <= sigma_3 <= hi
    # (vgcm.macro.mohr_coulomb_fits; checked by check_fit_range)
    "envelope": dict(CONFINED, confinements=(0.0, 5e6, 10e6, 20e6, 30e6), iso_steps=Loading.iso_steps, fit_range=None),
    # the uniaxial test with control='bracket'; hold: the older name of hold_max (kept for existing tables)
    "holds": {"control": "bracket", "levels": (), "hold": None},
}


def defaults(test):
    """Every parameter of lab test `test` with its default (PARAMETERS and the test's own, TEST_PARAMETERS)."""
    if test not in TEST_PARAMETERS:
        raise ValueError(f"test must be one of {sorted(TEST_PARAMETERS)}, got {test!r}")
    return dict(PARAMETERS, **TEST_PARAMETERS[test])


def parameters(test, argv=None):
    """The parameters of `test` from the defaults, the yade-batch table and argv (key=value; default sys.argv[1:])."""
    from yade import utils

    known = defaults(test)
    utils.readParamsFromTable(noTableOk=True, **known)
    from yade.params import table

    p = {k: getattr(table, k) for k in known}
    for arg in sys.argv[1:] if argv is None else argv:
        key, eq, value = arg.partition("=")
        if not eq:
            raise ValueError(f"arguments are key=value, got {arg!r}")
        if key not in known:
            raise ValueError(f"unknown parameter {key!r}; known: {', '.join(sorted(known))}")
        p[key] = _literal(value)
    return p


def table1_set(model, law):
    """Name of the Table-1 set for a model and a law."""
    from .scene import MODELS

    if model not in MODELS:
        raise ValueError(f"model must be one of {sorted(MODELS)}, got {model!r}")
    if law not in ("brittle", "bilinear"):
        raise ValueError(f"law must be 'brittle' or 'bilinear', got {law!r}")
    return ("flexible" if MODELS[model][0] else "rigid") + "-" + law


def make_material(p):
    """(VgcmMat, its keywords): the Table-1 set of p's model and law, overridden by p's material keys."""
    from .material import material

    kw = dict(TABLE1[table1_set(p["model"], p["law"])], **FE_DEFAULTS)
    kw.update({k: p[k] for k in MATERIAL_KEYS if p.get(k) is not None})
    if p["law"] != kw["law"]:
        raise ValueError(f"law={p['law']!r} but the material keywords give law={kw['law']!r}")
    return material(**kw), kw


def check(p):
    """Refuse bad script parameters that the library does not check itself, before any work."""
    r = p.get("modulus_range")
    if not (
        isinstance(r, (tuple, list))
        and len(r) == 2
        and all(isinstance(x, (int, float)) for x in r)
        and 0 <= r[0] < r[1] <= 1
    ):
        raise ValueError(
            f"modulus_range must be (lo, hi) with 0 <= lo < hi <= 1 (fractions of the peak load), got {r!r}"
        )
    c = p.get("confinements")
    if c is not None and not (
        isinstance(c, (tuple, list)) and len(c) >= 2 and all(isinstance(x, (int, float)) and x >= 0 for x in c)
    ):
        raise ValueError(f"confinements must list two or more pressures >= 0 [Pa], got {c!r}")
    check_fit_range(p)
    check_band(p)
    check_contacts(p)
    check_series(p)
    make_loading(p)


def check_series(p):
    """ValueError unless p['vtk_every'] (samples between two frames of the VTK time series) is an integer >= 0;
    with one > 0, ImportError unless VTK's Python package (python3-vtk9, tools/install-deps.sh) imports."""
    n = p.get("vtk_every", 0)
    if isinstance(n, bool) or not isinstance(n, int) or n < 0:
        raise ValueError(
            f"vtk_every must be an integer >= 0 (samples of the curves between two frames of the VTK "
            f"time series; 0: none), got {n!r}"
        )
    if n:
        try:
            import vtkmodules.vtkIOXML  # noqa: F401
        except ImportError as e:
            raise ImportError(
                f"vtk_every={n} needs VTK's Python package (Debian: python3-vtk9, installed by "
                f"tools/install-deps.sh): {e}"
            ) from e


def check_contacts(p):
    """ValueError unless new_contacts is a bool, circle_width a number > 0 and (Brazilian) platen_width a
    number > 0 and platen_friction None or a number >= 0; the Brazilian test needs new_contacts=True
    (its platens touch the disc through new contacts only)."""
    from .boundary import check_platen_friction
    from .scene import check_circle_width

    if not isinstance(p.get("new_contacts", True), bool):
        raise ValueError(f"new_contacts must be True or False, got {p['new_contacts']!r}")
    check_circle_width(p.get("circle_width", 2.0))
    if "platen_width" in p or "platen_friction" in p:  # the Brazilian test's own
        check_circle_width(p.get("platen_width", 2.0), "platen_width", "the disc cell's radius")
        check_platen_friction(p.get("platen_friction"), "platen_friction")
        if not p.get("new_contacts", True):
            raise ValueError(
                "new_contacts=False: the Brazilian platens touch the disc through new (circle) contacts only"
            )


def check_fit_range(p):
    """ValueError unless p['fit_range'] (the envelope's second pair of Mohr-Coulomb fits) is None or
    (lo, hi) [Pa] on sigma_3 with 0 <= lo < hi holding two or more different `confinements` (the free
    fit; then one or more is > 0, as the fit anchored at the uniaxial sigma_c needs).
    `vgcm.macro.in_fit_range` says which confinements a range holds (lo <= sigma_3 <= hi)."""
    r = p.get("fit_range")
    if r is None:
        return
    if not (
        isinstance(r, (tuple, list))
        and len(r) == 2
        and all(isinstance(x, (int, float)) and not isinstance(x, bool) and x == x for x in r)
        and 0 <= r[0] < r[1]
    ):
        raise ValueError(
            f"fit_range must be None (every confinement) or (lo, hi) [Pa] on sigma_3 with 0 <= lo < hi, got {r!r}"
        )
    from .macro import in_fit_range

    c = p.get("confinements") or ()
    inside = sorted({float(x) for x, keep in zip(c, in_fit_range(c, r)) if keep})
    if len(inside) < 2:  # two different ones >= 0: one or more > 0, as the anchored fit needs
        raise ValueError(
            f"fit_range={r!r} must hold two or more different confinements (lo <= sigma_3 <= hi: the "
            f"free fit needs two, the anchored fit one > 0); it holds {inside} of confinements={c!r}"
        )


def check_band(p):
    """ValueError unless p['flexible_band'] is None or a number in (0, 1] with a flexible model."""
    f = p.get("flexible_band")
    if f is None:
        return
    if isinstance(f, bool) or not isinstance(f, (int, float)) or not 0 < f <= 1:
        raise ValueError(
            f"flexible_band must be None (the model decides everywhere) or a fraction of the specimen "
            f"height in (0, 1], got {f!r}"
        )
    from .scene import MODELS

    if p.get("model") in MODELS and not MODELS[p["model"]][0]:
        raise ValueError(
            f"flexible_band needs model='flexible' or 'pcm-flexible' (the flexible Table-1 set, valid for "
            f"both cell kinds), got model={p['model']!r}"
        )


def flexible_mask(asm, p):
    """Per-cell booleans of the mixed scene of p['flexible_band'] (None: no mask, the model decides).

    Flexible: the cells whose area centroid lies within the central horizontal band of height
    f x H, H the specimen's height (the disc's diameter), centred on mid-height."""
    import numpy as np

    check_band(p)
    f = p.get("flexible_band")
    if f is None:
        return None
    lo, hi = asm.outline[:, 1].min(), asm.outline[:, 1].max()
    y = asm.cells["centroid"][:, 1]
    return np.abs(y - 0.5 * (lo + hi)) <= 0.5 * f * (hi - lo)


def make_loading(p):
    """The `vgcm.loading.Loading` of p (ValueError naming a bad field)."""
    kw = {
        k: p[k]
        for k in (
            "rate",
            "ramp_steps",
            "peak_drop",
            "stop_fraction",
            "post_peak_strain",
            "max_strain",
            "max_steps",
            "sample_every",
            "servo",
            "progress",
            "control",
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
            "bracket_width",
            "max_holds",
        )
    }
    levels = p.get("levels", ())
    kw["levels"] = levels if isinstance(levels, (tuple, list)) else (levels,)  # a single number is one level
    if p.get("hold") is not None:  # the holds test's older name of hold_max
        kw["hold_max"] = p["hold"]
    if "iso_steps" in p:
        kw["iso_steps"] = p["iso_steps"]
    return Loading(**kw)


def make_specimen(p, disc=False):
    """The assembly of the test: a rectangle (width x height) or a disc (diameter), read from the on-disk
    cache p['assembly_cache'] when it holds one with the same generation parameters."""
    from .assembly import generate_cached

    g = dict(
        dmin=p["dmin"],
        dmax=p["dmax"],
        porosity=p["porosity"],
        seed=p["seed"],
        thickness=p["thickness"] if p.get("thickness") is not None else FE_DEFAULTS["thickness"],
    )
    g.update(
        dict(shape="disc", diameter=p["diameter"])
        if disc
        else dict(shape="rectangle", width=p["width"], height=p["height"])
    )
    return generate_cached(p.get("assembly_cache"), **g)


def make_scene(asm, material, p):
    """`vgcm.build` with p's model, points, threads (0: as many as yade runs), damping, mass scaling,
    new contacts, circle width and flexible band; returns the Scene."""
    from yade.wrapper import Omega

    from .scene import build

    threads = p["threads"] or Omega().numThreads
    return build(
        asm,
        material,
        model=p["model"],
        points=p["points"],
        threads=threads,
        damping=p["damping"],
        mass_scaling=p["mass_scaling"],
        flexible=flexible_mask(asm, p),
        new_contacts=p.get("new_contacts", True),
        circle_width=p.get("circle_width", 2.0),
    )


def _number(text):
    """int, else float, else the text itself (the specimen script's values)."""
    for conv in (int, float):
        try:
            return conv(text)
        except ValueError:
            pass
    return text


def specimen_parameters(argv=None):
    """The parameters of scripts/specimen.py: the fields of vgcm.GenerationParams and `out` (the path
    of the files without extension, default out/specimen), from their defaults, the yade-batch table
    line and argv (key=value, numbers parsed; default sys.argv[1:]); ValueError for an unknown name."""
    import dataclasses

    from yade import utils

    from .generation import GenerationParams

    known = {f.name: f.default for f in dataclasses.fields(GenerationParams)}
    known["out"] = "out/specimen"
    utils.readParamsFromTable(noTableOk=True, **known)  # yade-batch table line, if any
    from yade.params import table

    p = {k: getattr(table, k) for k in known}
    for arg in sys.argv[1:] if argv is None else argv:
        key, eq, value = arg.partition("=")
        if not eq:
            raise ValueError(f"arguments are key=value, got {arg!r}")
        if key not in known:
            raise ValueError(f"unknown parameter {key!r}; known: {', '.join(sorted(known))}")
        p[key] = _number(value)
    return p
