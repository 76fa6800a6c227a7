# SPDX-License-Identifier: GPL-2.0-or-later
"""Bad generator input is refused with a ValueError naming the parameter,
before any packing or relaxation runs."""

import pytest

import vgcm
import vgcm.packing


@pytest.fixture(autouse=True)
def no_work(monkeypatch):
    def forbidden(*a, **k):
        raise AssertionError("packing started before the input was checked")

    monkeypatch.setattr(vgcm.packing, "pack", forbidden)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(dmin=0.005, dmax=0.004), "dmin"),
        (dict(dmin=0.0), "dmin"),
        (dict(dmin=-0.001), "dmin"),
        (dict(dmax=0.0), "dmax"),
        (dict(width=0.0), "width"),
        (dict(height=-0.1), "height"),
        (dict(width=float("nan")), "width"),
        (dict(shape="disc", diameter=0.0), "diameter"),
        (dict(porosity=0.0), "porosity"),
        (dict(porosity=1.0), "porosity"),
        (dict(porosity=-0.2), "porosity"),
        (dict(width=0.003), "width"),  # narrower than a grain (dmax = 4 mm)
        (dict(shape="disc", diameter=0.003), "diameter"),
        (dict(shape="hexagon"), "shape"),
        (dict(seed=-1), "seed"),
        (dict(seed=1.5), "seed"),
        (dict(thickness=0.0), "thickness"),
        (dict(shape="disc", segments=8), "segments"),
        (dict(max_steps=0), "max_steps"),
        (dict(inner_margin=0.7), "inner_margin"),
        (dict(snap=0.5), "snap"),
        (dict(colour="red"), "colour"),
    ],
)
def test_bad_input_names_the_parameter(kwargs, name):
    with pytest.raises(ValueError, match=name):
        vgcm.generate(**kwargs)


def test_tessellate_rejects_a_bad_outline():
    from yade.wrapper import VgcmLaguerre

    with pytest.raises(Exception, match="counter-clockwise"):
        VgcmLaguerre.tessellate([0.5], [0.5], [0.1], [0, 0, 1, 1], [0, 1, 1, 0], 0.0)
    with pytest.raises(Exception, match="convex"):
        VgcmLaguerre.tessellate([0.5], [0.5], [0.1], [0, 1, 0.5, 1, 0], [0, 0, 0.2, 1, 1], 0.0)
