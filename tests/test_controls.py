# SPDX-License-Identifier: GPL-2.0-or-later
"""The loading controls behind one interface (vgcm.loading.Control, vgcm.controls): the registry, a new
control plugged in without touching the protocols, and protocols/sampler/lab that name no control."""

import ast
import json
from pathlib import Path

import pytest

from vgcm import controls, loading

PKG = Path(controls.__file__).parent


def test_registry_names_are_the_loading_controls():
    assert tuple(controls.REGISTRY) == loading.CONTROLS == ("constant", "adaptive", "bracket")
    for name, cls in controls.REGISTRY.items():
        assert issubclass(cls, loading.Control), name


@pytest.mark.parametrize("module", ["protocols.py", "loading.py", "lab.py"])
def test_protocols_sampler_and_lab_name_no_control(module):
    """They import no control module and never compare Loading.control with a name."""
    tree = ast.parse((PKG / module).read_text())
    imported = {a.name for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) for a in n.names} | {
        n.module for n in ast.walk(tree) if isinstance(n, ast.ImportFrom) and n.module
    }
    assert not imported & {"adaptive", "brackets", "Adaptive", "Bracket", "AdaptiveControl", "BracketControl"}

    def is_control(node):  # load.control, p["control"], control
        return (
            isinstance(node, ast.Attribute)
            and node.attr == "control"
            or isinstance(node, ast.Name)
            and node.id == "control"
            or isinstance(node, ast.Subscript)
            and isinstance(node.slice, ast.Constant)
            and node.slice.value == "control"
        )

    names = {
        c.value
        for n in ast.walk(tree)
        if isinstance(n, ast.Compare) and any(map(is_control, [n.left, *n.comparators]))
        for c in [n.left, *n.comparators]
        if isinstance(c, ast.Constant)
    }
    assert not names - {"constant"}, names


class HalfSpeed(loading.Control):
    """A control for the test: the start-up ramp to half the rate, then one pass; it records its samples."""

    def __init__(self, load, scene):
        super().__init__(load, scene)
        self.inner, self.samples = loading.Speed(load, scene), 0

    def speed(self):
        self.samples += 1
        return 0.5 * self.inner()

    def drive(self, sampler, restore, moduli):
        start = sampler.O.iter
        wall = loading.run_sampled(sampler, self.load.sample_every, self.load.max_steps)
        return wall, sampler.O.iter - start

    @property
    def record(self):
        return {"samples": self.samples}


def test_a_new_control_plugs_in(tmp_path, monkeypatch):
    """A control registered under a new name runs every protocol unchanged: half the rate gives the same
    curve as the constant control at half the rate, and its record reaches the JSON."""
    from vgcm import config, lab

    monkeypatch.setitem(controls.REGISTRY, "half", HalfSpeed)
    from vgcm import parameters

    monkeypatch.setattr(parameters, "CONTROLS", parameters.CONTROLS + ("half",))
    base = dict(width=0.01, height=0.02, plots=False, vtk=False, progress=0, ramp_steps=200, sample_every=5)
    out = {}
    for name, kw in (
        ("half", dict(control="half", rate=2 * loading.RATE)),
        ("constant", dict(control="constant", rate=loading.RATE)),
    ):
        p = config.defaults("uniaxial")
        p.update(base, OUT=str(tmp_path / name), **kw)
        lab.run("uniaxial", p)
        out[name] = json.loads((tmp_path / name / "uniaxial.json").read_text())
    h, c = out["half"], out["constant"]
    assert h["control"]["samples"] > 100 and c["control"] is None
    assert h["peak_stress"] == pytest.approx(c["peak_stress"], rel=1e-9) and h["steps"] == c["steps"]
