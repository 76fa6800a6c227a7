# SPDX-License-Identifier: GPL-2.0-or-later
"""The loading controls by name (`Loading.control`), each a vgcm.loading.Control:

    constant   vgcm.loading.Constant: the start-up ramp to `rate`, one pass (and the optional servo)
    adaptive   vgcm.adaptive.AdaptiveControl: fast pass, probe, rewind, hold, slow pass
    bracket    vgcm.brackets.BracketControl: a constant-rate base run, then hold tests that bracket
               the quasi-static strength

    control = vgcm.controls.make(load, scene)      # what vgcm.protocols does for each test

The protocols call the interface only (speed, drive, starting, record, peak_from, secants), so a new
control is a class here and a name in vgcm.parameters.CONTROLS (which Loading checks)."""

from .adaptive import AdaptiveControl
from .brackets import BracketControl
from .loading import Constant
from .parameters import CONTROLS

#: name -> class (the names are vgcm.parameters.CONTROLS, which Loading checks)
REGISTRY = {"constant": Constant, "adaptive": AdaptiveControl, "bracket": BracketControl}
assert tuple(REGISTRY) == CONTROLS


def make(load, scene):
    """The control of `load.control` for a run of `scene`."""
    return REGISTRY[load.control](load, scene)
