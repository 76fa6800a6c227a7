# SPDX-License-Identifier: GPL-2.0-or-later
"""Every parameter of the lab scripts, declared once: default, unit, allowed range, doc line and check.

    Parameter           one declaration (`LAB` holds those of the lab scripts, name -> Parameter)
    default(name, test) its default; for a test that has its own (the Brazilian rate), that one
    defaults(test)      every parameter of a lab test with its default
    check(name, value)  the value, or ValueError naming the parameter and its allowed range
    parse(argv, known)  the one key=value parser (values are Python literals, bare words strings)
    script_parameters   defaults, then the yade-batch table line, then key=value arguments
    ALIASES             old names still accepted, each with a deprecation message

A default that is a C++ attribute's (`Cxx`: VgcmIntegrator.damping, the contact widths, the Lobatto
points) is read from the class when YADE is loaded, so the plugin's value is the one value.  The
library objects take their defaults from here: `vgcm.loading.Loading`'s fields, the specimen fields of
`vgcm.GenerationParams`, `vgcm.build`'s and `vgcm.boundary.add_platens`' keywords; their checks
call `check`.  Rules that tie two parameters together stay with the object they describe (dmin <=
dmax in GenerationParams, gfn >= sigma_t^2/(2 kn) in VgcmMat.validate, servo with control in Loading).

A Python keyword is its C++ attribute in snake_case (sigma_t: VgcmMat.sigmaT, circle_width:
Ig2_VgcmCell_VgcmCell_VgcmGeom.circleWidth); `Parameter.cxx` names the attribute.

Only the standard library is imported (the rates and the loading defaults are read by code that runs
without numpy or YADE)."""

import ast
import sys
import warnings
from dataclasses import dataclass, field
from typing import Any, Optional

from .rules import (
    BOOL,
    TEXT,
    Rule,
    as_levels,
    choice,
    fit_range_ok,
    fraction_pair_ok,
    integer,
    levels_ok,
    pressures_ok,
    real,
)

SOURCE_RATE = 6.25e-7
#: default loading rate of the compression and tension tests [m per step]: the source's rate / 64
RATE = SOURCE_RATE / 64
#: E and nu, the elastic moduli: the range of the peak load below the first cracks (8-10 % of the peak), where
#: the lab tests regress them and the adaptive probe rests (docs/lab-tests.md, measurements)
ELASTIC_RANGE = (0.02, 0.10)
#: the second, named figure of every compression and tension result: the regression over 5-25 % of the peak load
#: (it carries the first cracks' dilatancy: nu 3-8 % above the elastic one, docs/studies/reference.md)
SECOND_RANGE = (0.05, 0.25)
#: default loading rate of the Brazilian test [m per step] (its strength needs a slower rate than sigma_c)
BRAZILIAN_RATE = SOURCE_RATE / 256

TESTS = ("uniaxial", "biaxial", "tension", "brazilian", "envelope", "holds")
MODELS = ("flexible", "rigid", "pcm-flexible", "pcm-rigid")
LAWS = ("brittle", "bilinear")
#: the laws of the Brazilian platen contacts (Ip2_VgcmMat_VgcmMat_VgcmPhys.platenLaw, formulation §8)
PLATEN_LAWS = ("frictional", "material")
CONTROLS = ("constant", "adaptive", "bracket")
#: confined tests (biaxial, envelope) reach their peak later (1.6-2.1 % strain at 30 MPa)
CONFINED = ("biaxial", "envelope")


# ----------------------------------------------------------------------------------------- declarations
@dataclass(frozen=True)
class Cxx:
    """A default read from a C++ class's attribute (yade.wrapper.<cls>().<attr>) when YADE is loaded."""

    cls: str
    attr: str

    def value(self):
        try:
            import yade.wrapper as w
        except ImportError as e:
            raise RuntimeError(
                f"the default of {self.cls}.{self.attr} is read from the vgcm plugin: run inside YADE"
            ) from e
        return getattr(getattr(w, self.cls)(), self.attr)


@dataclass(frozen=True)
class Parameter:
    """One parameter.

    name     the script keyword (and JSON key under `params`)
    default  its value when not given, or a `Cxx` whose C++ default it is
    doc      one line: what it is
    rule     its allowed range and check (a `Rule`), None: any value (checked where it is used)
    unit     [m], [Pa], ... ('' for dimensionless)
    tests    the lab tests that take it (None: every one)
    per_test a test's own default, {test: value}
    loading  a field of vgcm.loading.Loading
    cxx      the C++ attribute it sets, when it is one ('VgcmMat.sigmaT')"""

    name: str
    default: Any
    doc: str
    rule: Optional[Rule] = None
    unit: str = ""
    tests: Optional[tuple] = None
    per_test: dict = field(default_factory=dict)
    loading: bool = False
    cxx: str = ""

    def value(self, test=None):
        d = self.per_test.get(test, self.default)
        return d.value() if isinstance(d, Cxx) else d

    def check(self, value):
        return value if self.rule is None else self.rule(self.name, value)

    def line(self):
        """`name  doc [unit], range (default ...)`: the reference line of the docs."""
        allowed = f"; {self.rule.text}" if self.rule else ""
        d = self.default
        shown = f"{d.cls}.{d.attr}" if isinstance(d, Cxx) else repr(d)
        return f"{self.name}  {self.doc}{allowed} (default {shown})"


def _p(name, default, doc, rule=None, **kw):
    return Parameter(name, default, doc, rule, **kw)


_IG2 = "Ig2_VgcmCell_VgcmCell_VgcmGeom"
_IP2 = "Ip2_VgcmMat_VgcmMat_VgcmPhys"

_DECLARED = [
    # the run
    _p("model", "flexible", "the model (formulation §1)", choice(*MODELS)),
    _p("law", "brittle", "the contact law: Mohr-Coulomb with tension cut-off, or bilinear softening", choice(*LAWS)),
    _p("seed", 1, "the assembly's seed: same seed, same specimen", integer(0)),
    _p("OUT", "out", "the output folder", TEXT),
    _p(
        "points",
        Cxx(_IG2, "points"),
        "Lobatto points per Laguerre edge (PCM models: 1)",
        choice(1, 2, 3, 5),
        cxx=f"{_IG2}.points",
    ),
    _p("threads", 0, "OpenMP threads; 0: as many as yade runs (yade -j N)", integer(0)),
    _p(
        "damping",
        Cxx("VgcmIntegrator", "damping"),
        "local non-viscous damping alpha (F3-F5)",
        real(0, 1, hi_open=True),
        cxx="VgcmIntegrator.damping",
    ),
    _p(
        "mass_scaling",
        Cxx("VgcmIntegrator", "massScaling"),
        "Gershgorin mass scaling with O.dt = 1 (else real masses)",
        BOOL,
        cxx="VgcmIntegrator.massScaling",
    ),
    _p("new_contacts", True, "detect contacts between cells that were not Laguerre neighbours (VgcmCollider)", BOOL),
    _p(
        "circle_width",
        Cxx(_IG2, "circleWidth"),
        "width of a circle contact as a multiple of the smaller radius (a stiffness choice, k_n = K_n x width x t; "
        "cohesionless)",
        real(0, lo_open=True),
        cxx=f"{_IG2}.circleWidth",
    ),
    _p(
        "flexible_band",
        None,
        "mixed scene: flexible the cells whose area centroid lies within the central horizontal band of height "
        "f x the specimen height (a disc: its diameter), rigid the others; needs a flexible model",
        real(0, 1, lo_open=True, none="the model decides everywhere"),
    ),
    # the loading (vgcm.loading.Loading)
    _p(
        "rate",
        RATE,
        "loading displacement per step; velocity = rate / O.dt",
        real(0, lo_open=True, unit="m per step"),
        unit="m per step",
        per_test={"brazilian": BRAZILIAN_RATE},
        loading=True,
    ),
    _p(
        "ramp_steps",
        1000,
        "the velocity grows linearly from 0 to rate/O.dt over this many steps (a sudden start "
        "cracks the specimen near the loaded face)",
        integer(1),
        loading=True,
    ),
    _p(
        "peak_drop",
        0.05,
        "the peak is the first maximum after which the load falls by more than this fraction of it",
        real(0, 1, True, True),
        loading=True,
    ),
    _p(
        "stop_fraction",
        0.7,
        "stop after the peak once the load is below this fraction of it",
        real(0, 1, True, True),
        loading=True,
    ),
    _p(
        "post_peak_strain",
        1.5,
        "... or once the strain exceeds this multiple of the strain at the peak",
        real(1, lo_open=True),
        loading=True,
    ),
    _p(
        "max_strain",
        0.02,
        "stop at this axial strain (Brazilian: platen displacement / D)",
        real(0, lo_open=True),
        per_test={t: 0.04 for t in CONFINED},
        loading=True,
    ),
    _p(
        "max_steps",
        400000,
        "step budget of the loading phase",
        integer(1),
        per_test={t: 1_000_000 for t in CONFINED},
        loading=True,
    ),
    _p("sample_every", 20, "steps between two points of the curves", integer(1), loading=True),
    _p(
        "iso_steps",
        2000,
        "biaxial: steps of the linear ramp of the isotropic pressure",
        integer(1),
        tests=CONFINED,
        loading=True,
    ),
    _p(
        "iso_tolerance",
        0.005,
        "biaxial: the isotropic phase ends when the axial reaction is within this relative "
        "tolerance of p (and at least after iso_steps)",
        real(0, 1, True, True),
        tests=(),
        loading=True,
    ),
    _p(
        "servo",
        0.0,
        "quasi-static servo: 0 = constant rate; > 0: speed = rate x clip(2 - u/servo, 0, 1), u the "
        "unbalanced force ratio, after the start-up ramp",
        real(0),
        loading=True,
    ),
    _p(
        "control",
        "adaptive",
        "the loading control (vgcm.controls): adaptive (fast pass, rewind, hold, slow pass; its strengths land on "
        "the reference's brackets in about half the constant rate's steps, docs/studies/reference.md), constant "
        "rate, or bracket (hold tests)",
        # read at each check: a new control is a class in vgcm.controls.REGISTRY and its name added to CONTROLS
        Rule("one of " + ", ".join(map(repr, CONTROLS)), lambda v: v in CONTROLS),
        per_test={"holds": "bracket"},
        loading=True,
    ),
    _p("fast", 4.0, "adaptive: the fast pass loads at fast x rate until the peak is confirmed", real(1), loading=True),
    _p("slow", 0.5, "adaptive: the slow pass loads at slow x rate", real(0, 1, lo_open=True), loading=True),
    _p(
        "rewind",
        0.9,
        "adaptive: after the fast pass the scene goes back to a strain <= rewind x the fast peak's",
        real(0, 1, True, True),
        loading=True,
    ),
    _p(
        "fallback",
        0.8,
        "adaptive: a hold that began past the quasi-static peak goes back to <= fallback x its strain",
        real(0, 1, True, True),
        loading=True,
    ),
    _p(
        "probe",
        0.06,
        "adaptive: E and nu from a rest at the strain probe x the fast peak / the fast pass's slope, "
        "reached from the start in 2 x ramp_steps; 0: from the curve",
        real(0, 1, hi_open=True),
        loading=True,
    ),
    _p(
        "snapshot_every",
        500,
        "adaptive, bracket: steps between two snapshots (O.saveTmp); >= sample_every",
        integer(1),
        loading=True,
    ),
    _p(
        "settle_steps",
        1000,
        "a rest (probe, hold) ends once no point has broken for this many steps and the "
        "unbalanced force ratio is <= settle_unbalanced; >= sample_every",
        integer(1),
        loading=True,
    ),
    _p("settle_unbalanced", 1e-4, "see settle_steps", real(0, lo_open=True), loading=True),
    _p(
        "hold_max",
        20000,
        "adaptive: a rest ends after this many steps (a hold so ended falls back); bracket: a hold "
        "neither stable nor failed after hold_max steps gets hold_max more, then is unclassified",
        integer(1),
        loading=True,
    ),
    _p(
        "after_peak",
        8.0,
        "adaptive: past the slow pass's confirmed peak the loading goes on at after_peak x rate",
        real(0, lo_open=True),
        loading=True,
    ),
    _p(
        "levels",
        (),
        "bracket: the strains to hold at (increasing, > 0; Brazilian: platen approach / D), or () to "
        "choose them by bisection (vgcm.brackets)",
        Rule("() or increasing strains > 0 (e.g. levels=(5.3e-3, 5.4e-3))", levels_ok, as_levels),
        loading=True,
    ),
    _p(
        "bracket_width",
        0.005,
        "bracket: the bisection ends once the bracket is this wide relative to its middle",
        real(0, 1, True, True),
        loading=True,
    ),
    _p("max_holds", 10, "bracket: ... or after this many holds", integer(1), loading=True),
    _p(
        "progress",
        10.0,
        "seconds of wall time between progress lines on stdout; 0: silent",
        real(0, unit="s"),
        loading=True,
    ),
    # the results
    _p(
        "modulus_range",
        ELASTIC_RANGE,
        "E, nu (the elastic moduli): regression over this range of the peak load (vgcm.macro), unless the "
        "control measured them at rest (the adaptive probe)",
        Rule("(lo, hi) with 0 <= lo < hi <= 1 (fractions of the peak load)", fraction_pair_ok),
    ),
    # the specimen (vgcm.GenerationParams)
    _p("dmin", 0.002, "smallest grain diameter", real(0, lo_open=True, unit="m"), unit="m"),
    _p("dmax", 0.004, "largest grain diameter", real(0, lo_open=True, unit="m"), unit="m"),
    _p("width", 0.08, "the rectangle's width", real(0, lo_open=True, unit="m"), unit="m"),
    _p("height", 0.16, "the rectangle's height", real(0, lo_open=True, unit="m"), unit="m"),
    _p("diameter", 0.08, "the Brazilian disc's diameter", real(0, lo_open=True, unit="m"), unit="m"),
    _p("porosity", 0.10, "generation porosity n: N = round((1 - n) A / (pi r_mean^2))", real(0, 1, True, True)),
    _p("plots", True, "write PNG files", BOOL),
    _p("vtk", True, "write VTK files of the final state", BOOL),
    _p(
        "vtk_every",
        0,
        "VTK time series (OUT/<test>.pvd): a frame every vtk_every samples of the curves; 0: none",
        integer(0),
    ),
    _p("assembly_cache", "~/.cache/vgcm/assemblies", "the on-disk cache of specimens; '': always generate", TEXT),
    # the material (vgcm.material; None: the Table-1 set of model and law)
    _p(
        "kn",
        None,
        "K_n: normal stiffness per unit contact area (F27)",
        real(0, lo_open=True, unit="Pa/m", none="Table 1"),
        unit="Pa/m",
        cxx="VgcmMat.kn",
    ),
    _p("eta", None, "k_s / k_n (F28)", real(0, none="Table 1"), cxx="VgcmMat.eta"),
    _p("mu", None, "contact friction coefficient mu_c (F30)", real(0, none="Table 1"), cxx="VgcmMat.mu"),
    _p(
        "sigma_t",
        None,
        "contact tensile strength sigma_n,t (F29)",
        real(0, unit="Pa", none="Table 1"),
        unit="Pa",
        cxx="VgcmMat.sigmaT",
    ),
    _p("tau", None, "contact cohesion (F30)", real(0, unit="Pa", none="Table 1"), unit="Pa", cxx="VgcmMat.tau"),
    _p(
        "gfn",
        None,
        "mode-I fracture energy, bilinear law only (>= sigma_t^2/(2 kn))",
        real(0, unit="N/m", none="Table 1"),
        unit="N/m",
        cxx="VgcmMat.gfn",
    ),
    _p(
        "gfs",
        None,
        "mode-II fracture energy, bilinear law only (>= tau^2/(2 eta kn))",
        real(0, unit="N/m", none="Table 1"),
        unit="N/m",
        cxx="VgcmMat.gfs",
    ),
    _p(
        "damage",
        None,
        "how the bilinear law grows its damage: from the current or the plastic displacements",
        Rule(
            "'plastic' or 'current' (None: VgcmMat's default, 'current')", lambda v: v in (None, "current", "plastic")
        ),
        cxx="VgcmMat.damage",
    ),
    _p(
        "fe_young",
        None,
        "E_fe: Young's modulus of the inner triangles (plane stress)",
        real(0, lo_open=True, unit="Pa", none="Table 1"),
        unit="Pa",
        cxx="VgcmMat.feYoung",
    ),
    _p(
        "fe_poisson",
        None,
        "nu_fe: Poisson's ratio of the inner triangles",
        real(0, 0.5, hi_open=True, none="Table 1"),
        cxx="VgcmMat.fePoisson",
    ),
    _p(
        "density",
        None,
        "grain density",
        real(0, lo_open=True, unit="kg/m^3", none="Table 1"),
        unit="kg/m^3",
        cxx="VgcmMat.density",
    ),
    _p(
        "thickness",
        None,
        "out-of-plane thickness t of cells and contacts",
        real(0, lo_open=True, unit="m", none="Table 1"),
        unit="m",
        cxx="VgcmMat.thickness",
    ),
    # the tests' own
    _p("confinement", 10e6, "biaxial: the lateral pressure sigma_3", real(0, unit="Pa"), unit="Pa", tests=("biaxial",)),
    _p(
        "confinements",
        (0.0, 5e6, 10e6, 20e6, 30e6),
        "envelope: the pressures sigma_3, the first 0 (the uniaxial test)",
        Rule("a list of two or more pressures >= 0 [Pa]", pressures_ok),
        unit="Pa",
        tests=("envelope",),
    ),
    _p(
        "fit_range",
        None,
        "envelope: None, or (lo, hi): the Mohr-Coulomb fits again over the peaks with lo <= sigma_3 "
        "<= hi (vgcm.macro.mohr_coulomb_fits)",
        Rule("None (every confinement) or (lo, hi) [Pa] on sigma_3 with 0 <= lo < hi", fit_range_ok),
        unit="Pa",
        tests=("envelope",),
    ),
    _p(
        "platen_width",
        Cxx(_IG2, "platenWidth"),
        "Brazilian: the platen contacts' width as a multiple of the disc cell's radius",
        real(0, lo_open=True),
        tests=("brazilian",),
        cxx=f"{_IG2}.platenWidth",
    ),
    _p(
        "platen_friction",
        None,
        "Brazilian: the platen contacts' friction coefficient",
        real(0, none="the material's mu_c"),
        tests=("brazilian",),
    ),
    _p(
        "platen_law",
        Cxx(_IP2, "platenLaw"),
        "Brazilian: the platen contacts' law, cohesionless ('frictional') or the material's own, bonded when they "
        "form ('material'; platen_friction must then be None; formulation §8)",
        choice(*PLATEN_LAWS),
        tests=("brazilian",),
        cxx=f"{_IP2}.platenLaw",
    ),
]

#: the parameters of the lab scripts, name -> Parameter
LAB = {p.name: p for p in _DECLARED}
assert len(LAB) == len(_DECLARED), "a parameter declared twice"
#: the material keywords of vgcm.material among them
MATERIAL_KEYS = tuple(p.name for p in _DECLARED if p.cxx.startswith("VgcmMat."))
#: old names, still accepted: old -> (new, message)
ALIASES = {
    "hold": ("hold_max", "hold is the older name of hold_max (steps of a hold's rest); use hold_max"),
}


def _takes(p, test):
    return p.tests is None or test in p.tests


def default(name, test=None):
    """The default of parameter `name` (for lab test `test` when it has its own)."""
    return LAB[name].value(test)


def defaults(test):
    """Every parameter of lab test `test` with its default, in declaration order."""
    if test not in TESTS:
        raise ValueError(f"test must be one of {sorted(TESTS)}, got {test!r}")
    return {p.name: p.value(test) for p in _DECLARED if _takes(p, test)}


def check(name, value):
    """`value` checked against parameter `name`'s range (ValueError naming it), converted."""
    return LAB[name].check(value)


def check_all(p):
    """Check every known parameter of dict p; returns a dict with the converted values of the checked ones."""
    return {k: (LAB[k].check(v) if k in LAB else v) for k, v in p.items()}


def literal(text):
    """A Python literal, else the text itself (a bare word)."""
    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


def parse(argv, known, what="parameter", aliases=None, literals=True):
    """key=value arguments -> dict of Python literals (bare words are strings; literals=False: the texts).
    `known`: the names allowed (None: any); a name of `aliases` ({old: (new, message)}) is read as its new
    name with a deprecation message; ValueError for an argument that is not key=value or names no known
    parameter."""
    aliases = ALIASES if aliases is None else aliases
    kv = {}
    for arg in argv:
        key, eq, value = arg.partition("=")
        if not eq:
            raise ValueError(f"arguments are key=value, got {arg!r}")
        if key in aliases and (known is None or aliases[key][0] in known):
            new, message = aliases[key]
            warnings.warn(message, DeprecationWarning, stacklevel=2)
            print(f"warning: {message}", file=sys.stderr)
            key = new
        if known is not None and key not in known:
            raise ValueError(f"unknown {what} {key!r}; known: {', '.join(sorted(known))}")
        kv[key] = literal(value) if literals else value
    return kv


def script_parameters(known, argv=None, aliases=None):
    """The parameters of a script: `known` (name -> default), then the yade-batch table line
    (yade.utils.readParamsFromTable), then key=value arguments (`parse`; default sys.argv[1:])."""
    from yade import utils

    aliases = ALIASES if aliases is None else aliases
    olds = {old: None for old, (new, _) in aliases.items() if new in known}
    utils.readParamsFromTable(noTableOk=True, **known, **olds)
    from yade.params import table

    p = {k: getattr(table, k) for k in known}
    for old in olds:  # a table column of an old name
        if getattr(table, old, None) is not None:
            new, message = aliases[old]
            print(f"warning: {message}", file=sys.stderr)
            p[new] = getattr(table, old)
    p.update(parse(sys.argv[1:] if argv is None else argv, known, aliases=aliases))
    return p


def reference(test=None):
    """The reference lines of the parameters (of one lab test, or all), for docs and --help."""
    return "\n".join(p.line() for p in _DECLARED if test is None or _takes(p, test))


def _shown(p, test=None):
    d = p.per_test.get(test, p.default)
    if isinstance(d, Cxx):
        try:
            return f"{d.value()!r} (`{d.cls}.{d.attr}`)"
        except RuntimeError:
            return f"`{d.cls}.{d.attr}`"
    return repr(d)


def markdown():
    """The reference table of every lab-script parameter (docs/parameters.md is this text)."""
    rows = [
        "| parameter | default | allowed | tests | meaning |",
        "|---|---|---|---|---|",
    ]
    for p in _DECLARED:
        if p.tests == ():
            continue  # a library field only (Loading.iso_tolerance)
        default = _shown(p) + "".join(f"; {t}: {_shown(p, t)}" for t in p.per_test)
        tests = "all" if p.tests is None else ", ".join(p.tests)
        allowed = p.rule.text if p.rule else "any"
        unit = f" [{p.unit}]" if p.unit and f"[{p.unit}" not in allowed else ""
        rows.append(f"| `{p.name}` | {default} | {allowed} | {tests} | {p.doc}{unit} |")
    old = "; ".join(f"`{o}` → `{n}`" for o, (n, _) in ALIASES.items())
    return "\n".join(rows) + f"\n\nOld names still read, with a deprecation message: {old}.\n"


PAGE_HEADER = """# Script parameters

Every parameter of the lab scripts (`scripts/uniaxial.py`, `biaxial.py`, `tension.py`, `brazilian.py`,
`envelope.py`, `holds.py`), as declared once in `vgcm.parameters`: its default, the values allowed, the
tests that take it and what it is.  A `key=value` argument (a Python literal; a bare word is a string)
or a column of a yade-batch table sets any of them; an unknown name is refused and every value is
checked before any work (`vgcm.config.check`).  A default written as a class attribute is the plugin's
own (read from it).  The material keys left None take the Table-1 set that `model` and `law` select
([formulation §9](formulation.md#9-parameters-table-1-of-the-source)).

This page is generated: `build/bin/yade -n -x scripts/parameters_page.py`
(tests/test_parameters.py fails when it is not current).

"""


def page():
    """docs/parameters.md."""
    return PAGE_HEADER + markdown()
