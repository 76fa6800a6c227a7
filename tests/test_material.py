# SPDX-License-Identifier: GPL-2.0-or-later
"""VgcmMat: Table-1 defaults and validation (formulation §9)."""

import pytest

import vgcm


def test_defaults_are_flexible_brittle_table1():
    m = vgcm.material()
    assert m.kn == pytest.approx(2.1156e13, rel=1e-12)
    assert (m.eta, m.mu, m.sigmaT, m.tau, m.law) == (0.285, 0.40, 13.7e6, 48.8e6, "brittle")
    assert (m.feYoung, m.fePoisson, m.thickness) == (51.6e9, 0.23, 0.08)


def test_cpp_defaults_are_the_python_table1():
    """VgcmMat's C++ defaults and vgcm.material()'s (TABLE1['flexible-brittle'] and FE_DEFAULTS) are the same set."""
    from yade.wrapper import VgcmMat

    from vgcm.material import FE_DEFAULTS

    cpp, py = VgcmMat(), dict(vgcm.TABLE1["flexible-brittle"], **FE_DEFAULTS)
    assert (cpp.kn, cpp.eta, cpp.mu, cpp.sigmaT, cpp.tau, cpp.law) == (
        py["kn"],
        py["eta"],
        py["mu"],
        py["sigma_t"],
        py["tau"],
        py["law"],
    )
    assert (cpp.feYoung, cpp.fePoisson, cpp.density, cpp.thickness) == (
        py["fe_young"],
        py["fe_poisson"],
        py["density"],
        py["thickness"],
    )


def test_elastic_energy_at_peak():
    m = vgcm.material(**vgcm.TABLE1["flexible-bilinear"])
    assert m.elasticEnergyTension == pytest.approx(0.5 * 11.5e6**2 / 2.1156e13, rel=1e-12)  # 3.13 N/m
    assert m.elasticEnergyShear == pytest.approx(0.5 * 33.25e6**2 / (0.285 * 2.1156e13), rel=1e-12)
    assert m.gfn > m.elasticEnergyTension and m.gfs > m.elasticEnergyShear


@pytest.mark.parametrize("preset", sorted(vgcm.TABLE1))
def test_table1_sets_validate(preset):
    """Each Table-1 set reaches VgcmMat as given (keyword -> C++ attribute), validates, and fails once one of
    its values leaves its range; a bilinear set's fracture energies exceed the elastic energies at the peak."""
    s = vgcm.TABLE1[preset]
    m = vgcm.material(**s)
    m.validate()
    assert (m.kn, m.eta, m.mu, m.sigmaT, m.tau, m.law) == (s["kn"], s["eta"], s["mu"], s["sigma_t"], s["tau"], s["law"])
    if s["law"] == "bilinear":
        assert (m.gfn, m.gfs) == (s["gfn"], s["gfs"])
        assert m.gfn > m.elasticEnergyTension and m.gfs > m.elasticEnergyShear
    with pytest.raises(ValueError, match="sigma_t"):
        vgcm.material(**dict(s, sigma_t=-s["sigma_t"]))


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(kn=0.0), "kn"),
        (dict(kn=-1.0), "kn"),
        (dict(eta=-0.1), "eta"),
        (dict(mu=-0.2), "mu"),
        (dict(sigma_t=-1.0), "sigma_t"),
        (dict(tau=-1.0), "tau"),
        (dict(fe_poisson=0.5), "fe_poisson"),
        (dict(fe_poisson=-0.1), "fe_poisson"),
        (dict(fe_young=0.0), "fe_young"),
        (dict(thickness=0.0), "thickness"),
        (dict(density=-5.0), "density"),
        (dict(law="plastic"), "law"),
        (dict(law="bilinear", gfs=100.0), "gfn"),  # missing
        (dict(law="brittle", gfn=10.0), "gfn"),  # not for brittle
        (dict(law="bilinear", sigma_t=11.5e6, gfn=3.0, gfs=1e4), "gfn"),  # below sigma^2/(2 kn) = 3.13 N/m
        (dict(law="bilinear", tau=33.25e6, gfn=66.1, gfs=90.0), "gfs"),  # below 91.7 N/m
    ],
)
def test_bad_material_names_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        vgcm.material(**kwargs)


def test_brittle_limit_is_admissible():
    base = vgcm.material()
    en = 0.5 * base.sigmaT**2 / base.kn
    es = 0.5 * base.tau**2 / (base.eta * base.kn)
    m = vgcm.material(law="bilinear", gfn=en, gfs=es)  # G_f = elastic energy at peak: brittle limit
    assert m.gfn == pytest.approx(en)
