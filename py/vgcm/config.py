# SPDX-License-Identifier: GPL-2.0-or-later
"""The parameters of the lab scripts: defaults, parsing, checks, and the library
objects they describe (material, loading, specimen, scene).

    yade -n -x scripts/uniaxial.py [key=value ...]
    yade-batch table.txt scripts/uniaxial.py        # columns: any parameter below
    YADE_BATCH=table.txt:2 yade -n -x scripts/uniaxial.py

Every parameter is declared once in `vgcm.parameters` (default, unit, range, doc line, check);
`parameters(test)` reads the test's defaults (`defaults(test)`), then the yade-batch table line
(`yade.utils.readParamsFromTable`), then `key=value` arguments (Python literals; bare words are
strings; unknown names refused).  `check` refuses bad values before any work.

Choosing `model` and `law` selects the Table-1 set of formulation §9
(`table1_set`: rigid models K_n = 109.83e8 kPa/m; bilinear: its own mu,
sigma_t, tau, G_f); any keyword of `vgcm.material` given explicitly (not None)
overrides the set (`make_material`).

`flexible_band` makes a mixed scene (`flexible_mask`): flexible cells in a
central horizontal band, rigid cells elsewhere (docs/studies/tradeoffs-reduced.md)."""

from . import parameters as _parameters
from .loading import Loading
from .material import FE_DEFAULTS, TABLE1
from .parameters import MATERIAL_KEYS


def __getattr__(name):
    """PARAMETERS (the defaults every lab test shares) and TEST_PARAMETERS (each test's own, and its own
    defaults): views of vgcm.parameters, read when asked (a C++ default needs YADE loaded)."""
    if name == "PARAMETERS":
        return {p.name: p.value() for p in _parameters.LAB.values() if p.tests is None}
    if name == "TEST_PARAMETERS":
        shared = {p.name for p in _parameters.LAB.values() if p.tests is None}
        return {
            t: {k: v for k, v in defaults(t).items() if k not in shared or v != _parameters.default(k)}
            for t in _parameters.TESTS
        }
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def defaults(test):
    """Every parameter of lab test `test` with its default (vgcm.parameters.defaults)."""
    return _parameters.defaults(test)


def parameters(test, argv=None):
    """The parameters of `test` from the defaults, the yade-batch table and argv (key=value; default sys.argv[1:])."""
    return _parameters.script_parameters(defaults(test), argv)


def table1_set(model, law):
    """Name of the Table-1 set for a model and a law."""
    from .scene import MODELS

    _parameters.check("model", model)
    _parameters.check("law", law)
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
    """Refuse bad script parameters before any work: each one's own range (vgcm.parameters), then the rules
    that tie two together (fit_range and confinements, flexible_band and model, the Brazilian platens and
    new_contacts), the VTK package for vtk_every, and the Loading they make."""
    _parameters.check_all(p)
    check_fit_range(p)
    check_band(p)
    check_contacts(p)
    check_series(p)
    make_loading(p)


def check_series(p):
    """ValueError unless p['vtk_every'] (samples between two frames of the VTK time series) is an integer >= 0;
    with one > 0, ImportError unless VTK's Python package (python3-vtk9, tools/install-deps.sh) imports."""
    n = _parameters.check("vtk_every", p.get("vtk_every", 0))
    if n:
        try:
            import vtkmodules.vtkIOXML  # noqa: F401
        except ImportError as e:
            raise ImportError(
                f"vtk_every={n} needs VTK's Python package (Debian: python3-vtk9, installed by "
                f"tools/install-deps.sh): {e}"
            ) from e


def check_contacts(p):
    """ValueError unless new_contacts, circle_width and (Brazilian) platen_width, platen_friction and platen_law
    are in their ranges; platen_law 'material' takes no platen_friction (vgcm.boundary.check_platen_law); the
    Brazilian test needs new_contacts=True (its platens touch the disc through new contacts only)."""
    from .boundary import check_platen_law

    for name in ("new_contacts", "circle_width", "platen_width", "platen_friction", "platen_law"):
        if name in p:
            _parameters.check(name, p[name])
    if "platen_law" in p:
        check_platen_law(p["platen_law"], p.get("platen_friction"))
    brazilian = "platen_width" in p or "platen_friction" in p or "platen_law" in p
    if brazilian and not p.get("new_contacts", True):
        raise ValueError("new_contacts=False: the Brazilian platens touch the disc through new (circle) contacts only")


def check_fit_range(p):
    """ValueError unless p['fit_range'] (the envelope's second pair of Mohr-Coulomb fits) is None or
    (lo, hi) [Pa] on sigma_3 with 0 <= lo < hi holding two or more different `confinements` (the free
    fit; then one or more is > 0, as the fit anchored at the uniaxial sigma_c needs).
    `vgcm.macro.in_fit_range` says which confinements a range holds (lo <= sigma_3 <= hi)."""
    r = _parameters.check("fit_range", p.get("fit_range"))
    if r is None:
        return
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
    f = _parameters.check("flexible_band", p.get("flexible_band"))
    if f is None:
        return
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
    """The `vgcm.loading.Loading` of p's loading parameters (ValueError naming a bad one)."""
    from dataclasses import fields

    return Loading(**{f.name: p[f.name] for f in fields(Loading) if f.name in p})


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
        new_contacts=p["new_contacts"],
        circle_width=p["circle_width"],
    )


def specimen_parameters(argv=None):
    """The parameters of scripts/specimen.py: the fields of vgcm.GenerationParams and `out` (the path
    of the files without extension, default out/specimen), from their defaults, the yade-batch table
    line and argv (key=value, Python literals; default sys.argv[1:]); ValueError for an unknown name."""
    import dataclasses

    from .generation import GenerationParams

    known = {f.name: f.default for f in dataclasses.fields(GenerationParams)}
    known["out"] = "out/specimen"
    return _parameters.script_parameters(known, argv, aliases={})
