# SPDX-License-Identifier: GPL-2.0-or-later
"""VGCM2D materials (formulation §9): `TABLE1`, the four parameter sets of the
source, and `material()`, which builds a validated `yade.wrapper.VgcmMat`.

TABLE1 and FE_DEFAULTS are the one Python source of these numbers; the C++
defaults of VgcmMat are the same flexible-brittle set (tests/test_material.py
checks that they agree)."""

import math
import numbers

KPA = 1e3

#: Table 1 of the source.  K_n in Pa/m (211.56e8 kPa/m = 2.1156e13 Pa/m).
TABLE1 = {
    "flexible-brittle": dict(kn=211.56e8 * KPA, eta=0.285, mu=0.40, sigma_t=13.7e6, tau=48.8e6, law="brittle"),
    "flexible-bilinear": dict(
        kn=211.56e8 * KPA, eta=0.285, mu=0.50, sigma_t=11.5e6, tau=33.25e6, gfn=66.1, gfs=2078.7, law="bilinear"
    ),
    "rigid-brittle": dict(kn=109.83e8 * KPA, eta=0.285, mu=0.40, sigma_t=13.7e6, tau=48.8e6, law="brittle"),
    "rigid-bilinear": dict(
        kn=109.83e8 * KPA, eta=0.285, mu=0.50, sigma_t=11.5e6, tau=33.25e6, gfn=66.1, gfs=2078.7, law="bilinear"
    ),
}
#: allowed ranges, as VgcmMat.validate checks them
_RANGES = dict(
    kn="> 0 [Pa/m]",
    eta=">= 0",
    mu=">= 0",
    sigma_t=">= 0 [Pa]",
    tau=">= 0 [Pa]",
    fe_young="> 0 [Pa]",
    fe_poisson="in [0, 0.5)",
    density="> 0 [kg/m^3]",
    thickness="> 0 [m]",
    gfn=">= sigma_t^2/(2 kn) [N/m]",
    gfs=">= tau^2/(2 eta kn) [N/m]",
)
#: the inner mesh of the flexible model (plane stress; Table 1: E_fe, nu_fe), the density and the
#: out-of-plane thickness, for every set
FE_DEFAULTS = dict(fe_young=51.6e9, fe_poisson=0.23, density=2650.0, thickness=0.08)
_DEFAULT = dict(TABLE1["flexible-brittle"], **FE_DEFAULTS)


def material(
    kn=_DEFAULT["kn"],
    eta=_DEFAULT["eta"],
    mu=_DEFAULT["mu"],
    sigma_t=_DEFAULT["sigma_t"],
    tau=_DEFAULT["tau"],
    gfn=None,
    gfs=None,
    law=_DEFAULT["law"],
    damage="current",
    fe_young=_DEFAULT["fe_young"],
    fe_poisson=_DEFAULT["fe_poisson"],
    density=_DEFAULT["density"],
    thickness=_DEFAULT["thickness"],
    label="",
):
    """A validated VgcmMat (defaults: the flexible-brittle set of Table 1).

    kn [Pa/m]        normal stiffness per unit contact area, k_n = K_n A_c (F27)
    eta [-]          k_s / k_n (F28)
    mu [-]           contact friction coefficient mu_c (F30)
    sigma_t [Pa]     tensile strength sigma_n,t (F29)
    tau [Pa]         cohesion (F30)
    gfn, gfs [N/m]   fracture energies; required with law='bilinear', refused with 'brittle'
    law              'brittle' (Mohr-Coulomb + tension cut-off) or 'bilinear' (softening)
    damage           how the bilinear law grows its damage (VgcmMat.damage, formulation §4): 'current' (default)
                     (from the current displacements, the source's wording) or 'plastic' (from the irreversible
                     displacement); no effect on law='brittle'
    fe_young [Pa], fe_poisson [-]   inner constant-strain triangles (plane stress)
    density [kg/m^3], thickness [m]

    Raises ValueError naming the parameter and its allowed range.
    Table 1 sets: material(**vgcm.TABLE1['rigid-bilinear'])."""
    from yade.wrapper import VgcmMat

    values = dict(
        kn=kn,
        eta=eta,
        mu=mu,
        sigma_t=sigma_t,
        tau=tau,
        fe_young=fe_young,
        fe_poisson=fe_poisson,
        density=density,
        thickness=thickness,
        gfn=gfn,
        gfs=gfs,
    )
    for name, value in values.items():  # before the C++ converter, which names no parameter
        if value is None and name in ("gfn", "gfs"):
            continue
        if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
            raise ValueError(f"{name} must be a finite number {_RANGES[name]}, got {value!r}")
    if not isinstance(label, str):
        raise ValueError(f"label must be a string, got {label!r}")
    kn, eta, mu, sigma_t, tau, fe_young, fe_poisson, density, thickness = (
        float(v) for v in (kn, eta, mu, sigma_t, tau, fe_young, fe_poisson, density, thickness)
    )
    if law not in ("brittle", "bilinear"):
        raise ValueError(f"law must be 'brittle' or 'bilinear', got {law!r}")
    if damage not in ("plastic", "current"):
        raise ValueError(f"damage must be 'plastic' or 'current', got {damage!r}")
    if law == "bilinear":
        for name, value in (("gfn", gfn), ("gfs", gfs)):
            if value is None:
                raise ValueError(f"{name} (fracture energy, N/m) is required with law='bilinear'")
    else:
        for name, value in (("gfn", gfn), ("gfs", gfs)):
            if value is not None:
                raise ValueError(f"{name} applies to law='bilinear' only; brittle contacts carry no softening")
    m = VgcmMat(
        kn=kn,
        eta=eta,
        mu=mu,
        sigmaT=sigma_t,
        tau=tau,
        gfn=float(gfn or 0.0),
        gfs=float(gfs or 0.0),
        law=law,
        damage=damage,
        feYoung=fe_young,
        fePoisson=fe_poisson,
        density=density,
        thickness=thickness,
        label=label,
    )
    try:
        m.validate()
    except (ValueError, RuntimeError) as e:  # name the Python keyword, not only the C++ attribute
        msg = str(e)
        for cpp, py in (("sigmaT", "sigma_t"), ("feYoung", "fe_young"), ("fePoisson", "fe_poisson")):
            msg = msg.replace(f"VgcmMat.{cpp} ", f"{py} (VgcmMat.{cpp}) ")
        raise ValueError(msg) from None
    return m
