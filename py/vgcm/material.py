# SPDX-License-Identifier: GPL-2.0-or-later
"""VGCM2D materials (formulation §9): `TABLE1`, the four parameter sets of the
source, and `material()`, which builds a validated `yade.wrapper.VgcmMat`.

The flexible-brittle set and the inner mesh's values (FE_DEFAULTS) are VgcmMat's C++ defaults, read
from the plugin; the other three sets are written here as what differs from it (the rigid models'
K_n, the bilinear law's strengths and fracture energies).  A keyword of `material()` is its VgcmMat
attribute in snake_case (sigma_t: sigmaT, fe_young: feYoung, fe_poisson: fePoisson); its range is
declared in vgcm.parameters."""

from collections.abc import Mapping

from . import parameters

KPA = 1e3
#: what the other Table-1 sets change in the flexible-brittle one (K_n in Pa/m: 109.83e8 kPa/m)
RIGID = dict(kn=109.83e8 * KPA)
BILINEAR = dict(mu=0.50, sigma_t=11.5e6, tau=33.25e6, gfn=66.1, gfs=2078.7, law="bilinear")
#: the keywords of material() and the VgcmMat attributes they set (vgcm.parameters declares them; `law` is also
#: a lab-test parameter, VgcmMat.law)
CXX = dict({k: parameters.LAB[k].cxx.split(".", 1)[1] for k in parameters.MATERIAL_KEYS}, law="law")


class _FromPlugin(Mapping):
    """A mapping filled on first use from VgcmMat's C++ defaults (YADE must be loaded by then)."""

    def __init__(self, build):
        self._build, self._data = build, None

    def _get(self):
        if self._data is None:
            from yade.wrapper import VgcmMat

            self._data = self._build(VgcmMat())
        return self._data

    def __getitem__(self, key):
        return self._get()[key]

    def __iter__(self):
        return iter(self._get())

    def __len__(self):
        return len(self._get())

    def __repr__(self):
        return repr(self._get())


def _table1(m):
    base = dict(kn=m.kn, eta=m.eta, mu=m.mu, sigma_t=m.sigmaT, tau=m.tau, law=m.law)
    return {
        "flexible-brittle": base,
        "flexible-bilinear": dict(base, **BILINEAR),
        "rigid-brittle": dict(base, **RIGID),
        "rigid-bilinear": dict(base, **RIGID, **BILINEAR),
    }


#: Table 1 of the source: name -> the keywords of material() (K_n in Pa/m: 211.56e8 kPa/m = 2.1156e13 Pa/m)
TABLE1 = _FromPlugin(_table1)
#: the inner mesh of the flexible model (plane stress; Table 1: E_fe, nu_fe), the density and the
#: out-of-plane thickness, for every set
FE_DEFAULTS = _FromPlugin(
    lambda m: dict(fe_young=m.feYoung, fe_poisson=m.fePoisson, density=m.density, thickness=m.thickness)
)


def material(
    kn=None,
    eta=None,
    mu=None,
    sigma_t=None,
    tau=None,
    gfn=None,
    gfs=None,
    law=None,
    damage=None,
    fe_young=None,
    fe_poisson=None,
    density=None,
    thickness=None,
    label="",
):
    """A validated VgcmMat; a keyword left None takes VgcmMat's default (the flexible-brittle set of Table 1).

    kn [Pa/m]        normal stiffness per unit contact area, k_n = K_n A_c (F27)
    eta [-]          k_s / k_n (F28)
    mu [-]           contact friction coefficient mu_c (F30)
    sigma_t [Pa]     tensile strength sigma_n,t (F29)
    tau [Pa]         cohesion (F30)
    gfn, gfs [N/m]   fracture energies; required with law='bilinear', refused with 'brittle'
    law              'brittle' (Mohr-Coulomb + tension cut-off) or 'bilinear' (softening)
    damage           how the bilinear law grows its damage (VgcmMat.damage, formulation §4): 'current'
                     (from the current displacements, the source's wording) or 'plastic' (from the irreversible
                     displacement); no effect on law='brittle'
    fe_young [Pa], fe_poisson [-]   inner constant-strain triangles (plane stress)
    density [kg/m^3], thickness [m]

    Raises ValueError naming the parameter and its allowed range (vgcm.parameters; the rules that tie two
    together, gfn >= sigma_t^2/(2 kn) and gfs >= tau^2/(2 eta kn), are VgcmMat.validate's).
    Table 1 sets: material(**vgcm.TABLE1['rigid-bilinear'])."""
    from yade.wrapper import VgcmMat

    given = dict(
        kn=kn,
        eta=eta,
        mu=mu,
        sigma_t=sigma_t,
        tau=tau,
        law=law,
        damage=damage,
        fe_young=fe_young,
        fe_poisson=fe_poisson,
        density=density,
        thickness=thickness,
    )
    for name, value in dict(given, gfn=gfn, gfs=gfs).items():  # before the C++ converter, which names no parameter
        if value is not None:
            parameters.check(name, value)
    if not isinstance(label, str):
        raise ValueError(f"label must be a string, got {label!r}")
    m = VgcmMat(label=label)
    for name, value in given.items():
        if value is not None:
            setattr(m, CXX[name], value if name in ("law", "damage") else float(value))
    if m.law == "bilinear":
        for name, value in (("gfn", gfn), ("gfs", gfs)):
            if value is None:
                raise ValueError(f"{name} (fracture energy, N/m) is required with law='bilinear'")
    else:
        for name, value in (("gfn", gfn), ("gfs", gfs)):
            if value is not None:
                raise ValueError(f"{name} applies to law='bilinear' only; brittle contacts carry no softening")
    m.gfn, m.gfs = float(gfn or 0.0), float(gfs or 0.0)
    try:
        m.validate()
    except (ValueError, RuntimeError) as e:
        raise ValueError(str(e)) from None
    return m
