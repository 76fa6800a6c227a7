# SPDX-License-Identifier: GPL-2.0-or-later
"""The parameter registry (vgcm.parameters): every script parameter's default comes from its one declaration
(or from the C++ attribute it names), the library objects take theirs from it, one parser reads key=value."""

import dataclasses
import inspect
import math
import re
from pathlib import Path

import pytest

import vgcm
from vgcm import boundary, config, parameters, scene
from vgcm.generation import GenerationParams
from vgcm.loading import Loading
from vgcm.material import FE_DEFAULTS, TABLE1

ROOT = Path(__file__).resolve().parents[1]
LAB = parameters.LAB


@pytest.mark.parametrize("test", parameters.TESTS)
def test_every_script_parameter_is_declared_and_its_default_is_the_registry_s(test):
    d = config.defaults(test)
    assert set(d) <= set(LAB)
    for name, value in d.items():
        assert value == parameters.default(name, test), name
    p = config.parameters(test, [])  # the script's values without arguments are the defaults
    assert p == d


def test_the_tests_own_defaults():
    assert config.defaults("brazilian")["rate"] == parameters.BRAZILIAN_RATE == parameters.SOURCE_RATE / 256
    assert config.defaults("uniaxial")["rate"] == parameters.RATE == parameters.SOURCE_RATE / 64
    assert config.defaults("biaxial")["max_steps"] == config.defaults("envelope")["max_steps"] == 1_000_000
    assert config.defaults("uniaxial")["max_steps"] == Loading().max_steps == 400_000
    assert config.defaults("holds")["control"] == "bracket"
    assert "confinement" in config.defaults("biaxial") and "confinement" not in config.defaults("uniaxial")
    assert "platen_width" in config.defaults("brazilian") and "platen_width" not in config.defaults("biaxial")


def test_loading_fields_are_the_registry_s():
    fields = {f.name: f.default for f in dataclasses.fields(Loading)}
    declared = {p.name for p in LAB.values() if p.loading}
    assert set(fields) == declared
    for name, value in fields.items():
        assert value == LAB[name].default, name
        assert f"{name}  " in Loading.__doc__, f"Loading's doc lacks {name}"


def test_specimen_fields_are_the_registry_s():
    gp = GenerationParams()
    for name in ("width", "height", "diameter", "dmin", "dmax", "porosity", "seed"):
        assert getattr(gp, name) == LAB[name].default, name
    assert gp.thickness == FE_DEFAULTS["thickness"]


@pytest.mark.parametrize("name", [p.name for p in LAB.values() if isinstance(p.default, parameters.Cxx)])
def test_cxx_backed_defaults_are_read_from_the_plugin(name):
    import yade.wrapper as w

    c = LAB[name].default
    assert parameters.default(name) == getattr(getattr(w, c.cls)(), c.attr)
    assert LAB[name].cxx == f"{c.cls}.{c.attr}"


def test_library_keywords_take_no_copy_of_a_default():
    """A keyword of build/add_platens/material that is a registry parameter defaults to None (resolved from the
    registry or the plugin), never to a literal of its own."""
    keyword_of = {"material": {"sigma_t", "kn", "eta", "mu", "tau", "fe_young", "fe_poisson", "density", "thickness"}}
    for fn in (scene.build, boundary.add_platens, vgcm.material):
        for name, prm in inspect.signature(fn).parameters.items():
            reg = (
                {"width": "platen_width", "friction": "platen_friction"}.get(name, name)
                if fn is boundary.add_platens
                else name
            )
            if reg in LAB and (isinstance(LAB[reg].default, parameters.Cxx) or reg in keyword_of.get(fn.__name__, ())):
                assert prm.default is None, f"{fn.__name__}({name}={prm.default!r}): a copy of a default"


COPY = re.compile(r"""\b(circle_width|platen_width|damping|points)["']?\s*[:=]\s*[0-9]""")


def test_no_literal_copy_of_a_plugin_default_in_the_python():
    """circle_width, platen_width, damping and points are the plugin's attributes: no Python file writes a
    number for them (tests and studies may set other values explicitly; the library and scripts may not)."""
    offenders = []
    for path in list((ROOT / "py" / "vgcm").glob("*.py")) + list((ROOT / "scripts").glob("*.py")):
        for k, line in enumerate(path.read_text().splitlines(), 1):
            if COPY.search(line.split("#")[0]):
                offenders.append(f"{path.relative_to(ROOT)}:{k}: {line.strip()}")
    assert not offenders, "\n".join(offenders)


def test_table1_is_the_source_s_and_its_flexible_brittle_set_is_the_plugin_s():
    from yade.wrapper import VgcmMat

    cpp = VgcmMat()
    fb = TABLE1["flexible-brittle"]
    assert (fb["kn"], fb["eta"], fb["mu"], fb["sigma_t"], fb["tau"]) == (cpp.kn, cpp.eta, cpp.mu, cpp.sigmaT, cpp.tau)
    assert FE_DEFAULTS == dict(
        fe_young=cpp.feYoung, fe_poisson=cpp.fePoisson, density=cpp.density, thickness=cpp.thickness
    )
    # the source's Table 1 (K_n in kPa/m)
    expect = {
        "flexible-brittle": (211.56e8, 0.285, 0.40, 13.7e6, 48.8e6, None, None),
        "flexible-bilinear": (211.56e8, 0.285, 0.50, 11.5e6, 33.25e6, 66.1, 2078.7),
        "rigid-brittle": (109.83e8, 0.285, 0.40, 13.7e6, 48.8e6, None, None),
        "rigid-bilinear": (109.83e8, 0.285, 0.50, 11.5e6, 33.25e6, 66.1, 2078.7),
    }
    assert set(TABLE1) == set(expect)
    for name, (kn, eta, mu, st, tau, gfn, gfs) in expect.items():
        s = TABLE1[name]
        assert math.isclose(s["kn"], kn * 1e3, rel_tol=1e-15) and (s["eta"], s["mu"], s["sigma_t"], s["tau"]) == (
            eta,
            mu,
            st,
            tau,
        )
        assert (s.get("gfn"), s.get("gfs")) == (gfn, gfs)
        assert s["law"] == name.split("-")[1]
    assert (FE_DEFAULTS["fe_young"], FE_DEFAULTS["fe_poisson"]) == (51.6e9, 0.23)


@pytest.mark.parametrize(
    "name, bad, allowed",
    [
        ("rate", 0.0, "> 0"),
        ("damping", 1.0, "in [0, 1)"),
        ("points", 4, "one of 1, 2, 3, 5"),
        ("model", "flexbile", "one of 'flexible'"),
        ("ramp_steps", 0, ">= 1 (an integer)"),
        ("ramp_steps", 10.5, ">= 1 (an integer)"),
        ("peak_drop", 1.0, "in (0, 1)"),
        ("circle_width", -1.0, "> 0"),
        ("platen_friction", -0.1, "None (the material's mu_c) or >= 0"),
        ("modulus_range", (0.3, 0.2), "(lo, hi) with 0 <= lo < hi <= 1"),
        ("levels", (6e-3, 5e-3), "increasing strains > 0"),
        ("fe_poisson", 0.5, "in [0, 0.5)"),
        ("vtk_every", -1, ">= 0 (an integer)"),
        ("new_contacts", 1, "True or False"),
    ],
)
def test_a_bad_value_is_refused_naming_the_parameter_and_its_range(name, bad, allowed):
    with pytest.raises(ValueError, match=re.escape(f"{name} must be ") + ".*" + re.escape(allowed)):
        parameters.check(name, bad)


def test_good_values_pass_and_integers_may_be_written_as_floats():
    assert parameters.check("max_steps", 1e6) == 1_000_000 and isinstance(parameters.check("max_steps", 1e6), int)
    assert parameters.check("levels", 5.3e-3) == (5.3e-3,)
    assert parameters.check("platen_friction", None) is None
    for p in LAB.values():  # every default passes its own rule
        if p.tests != ():
            for test in parameters.TESTS:
                if p.tests is None or test in p.tests:
                    p.check(p.value(test))


def test_one_parser_refuses_unknown_names_and_reads_literals():
    known = config.defaults("uniaxial")
    assert parameters.parse(["rate=1e-9", "model=rigid", "levels=(1e-3,2e-3)", "plots=False"], known) == dict(
        rate=1e-9, model="rigid", levels=(1e-3, 2e-3), plots=False
    )
    with pytest.raises(ValueError, match="unknown parameter 'confinment'; known: "):
        parameters.parse(["confinment=5e6"], known)
    with pytest.raises(ValueError, match="arguments are key=value, got 'rigid'"):
        parameters.parse(["rigid"], known)
    from vgcm import jobs

    with pytest.raises(ValueError, match="unknown setting 'x'"):
        jobs.settings_from(["x=1"], ("workers",))


def test_an_old_name_is_read_as_the_new_one_with_a_deprecation_message(capsys):
    with pytest.warns(DeprecationWarning, match="hold is the older name of hold_max"):
        p = config.parameters("holds", ["hold=3000"])
    assert p["hold_max"] == 3000 and "hold" not in p
    assert "hold_max" in capsys.readouterr().err


def test_the_specimen_script_refuses_an_unknown_name():
    with pytest.raises(ValueError, match="unknown parameter 'colour'"):
        config.specimen_parameters(["colour=red"])
    p = config.specimen_parameters(["shape=disc", "diameter=0.05"])
    assert p["shape"] == "disc" and p["diameter"] == 0.05 and p["out"] == "out/specimen"


def test_the_reference_lines_name_every_parameter_once():
    text = parameters.reference()
    for name in LAB:
        assert re.search(rf"^{re.escape(name)}  ", text, re.M), name


def test_the_parameters_page_is_current():
    page = (ROOT / "docs" / "parameters.md").read_text()
    assert page == parameters.page(), "regenerate: build/bin/yade -n -x scripts/parameters_page.py"
