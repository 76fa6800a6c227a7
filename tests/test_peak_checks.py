# SPDX-License-Identifier: GPL-2.0-or-later
"""A peak without a crack is no strength: the lab JSON says why (`not_a_strength`) and vgcm.jobs keeps such a run
out of the results.  Frictionless platens on a small disc let it turn between them (two vertical forces at the
ends of a slightly tilted chord): the load rises and falls with no broken contact."""

import json

import pytest

from test_lab_scripts import yade
from vgcm import jobs

DISC = ["diameter=0.03", "plots=False", "vtk=False"]


@pytest.mark.parametrize("friction", [0.0, None])
def test_frictionless_platens_turn_a_small_disc(tmp_path, friction):
    out = tmp_path / "b"
    law = ["platen_law='frictional'"] if friction is not None else []  # a platen friction is the frictional law's
    text = yade("brazilian.py", DISC + law + [f"platen_friction={friction}", f"OUT={out}"], tmp_path)
    d = json.loads((out / "brazilian.json").read_text())
    n = d["cracks_at_peak"]["tensile"] + d["cracks_at_peak"]["shear"]
    if friction == 0.0:
        assert n == 0 and d["cracks"]["tensile"] + d["cracks"]["shear"] == 0
        assert d["not_a_strength"].startswith("no crack at the peak nor after it: the disc turned or slid")
        assert "WARNING: no crack at the peak" in text
        assert d["tensile_strength_indirect"] < 0.2 * 11e6  # far below the strength with friction
        assert jobs.failure(d).startswith("no crack at the peak")
    else:
        assert n > 10 and d["not_a_strength"] == "" and jobs.failure(d) == ""
        assert d["tensile_strength_indirect"] > 5e6


def test_a_softening_peak_before_the_first_break_is_a_strength():
    """Bilinear law: the contact points soften before they break, so the peak can come with no broken point;
    cracks after it make it a fracture (a Brazilian disc of the calibration: 0 at the peak, 73 at the end)."""
    import numpy as np

    from vgcm.summary import _cracks_at_peak

    c = {"cracks_tensile": np.array([0, 0, 0, 40, 73]), "cracks_shear": np.zeros(5, int)}
    assert _cracks_at_peak(c, 2, "x") == {"cracks_at_peak": {"tensile": 0, "shear": 0}, "not_a_strength": ""}
    c["cracks_tensile"][:] = 0
    assert (
        _cracks_at_peak(c, 2, "x")["not_a_strength"]
        == "no crack at the peak nor after it: x; the peak is not a strength"
    )


def test_failure_names_the_confinement_of_an_envelope_run():
    d = {
        "stop": "load below 0.7 x peak",
        "runs": [
            {"confinement": 0.0, "not_a_strength": ""},
            {"confinement": 20e6, "not_a_strength": "no crack at the peak: x"},
        ],
    }
    assert jobs.failure(d) == "no crack at the peak: x at confinement 20 MPa"
    assert jobs.failure({"stop": "load below 0.7 x peak", "not_a_strength": ""}) == ""


def test_a_strain_limit_after_the_peak_keeps_the_peak():
    """Sampler: the strain limit (or the step budget) reached after a confirmed peak says after_peak, and a
    campaign takes the run; before any peak it stays a 'no peak' failure.  Decided on the values
    (vgcm.stops), not on the words: a reworded message changes nothing; results written before
    stop_reason existed are read by their words."""
    from types import SimpleNamespace

    from vgcm import stops
    from vgcm.loading import Sampler
    from vgcm.macro import FirstPeak

    assert jobs.failure(stops.as_json(stops.strain_limit(0.04, True))) == ""
    assert jobs.failure(stops.as_json(stops.strain_limit(0.04, False))).startswith("no peak")
    assert jobs.failure({"stop": "reworded", "stop_reason": "strain_limit", "stop_after_peak": True}) == ""
    assert jobs.failure({"stop": "reworded", "stop_reason": "step_budget", "stop_after_peak": False}).startswith(
        "no peak"
    )
    assert jobs.failure({"stop": "reworded", "stop_reason": "load_drop", "stop_after_peak": True}) == ""
    assert jobs.failure({"stop": stops.AFTER_PEAK + "strain limit 0.04"}) == ""  # older results
    assert jobs.failure({"stop": "strain limit 0.04"}).startswith("no peak")
    fp = FirstPeak(0.05, 0)
    for v in (1.0, 2.0, 3.0):
        fp.add(v, v)
    s = SimpleNamespace(peak=fp, stop="", observers=())
    stop = Sampler.finish(s, 10)
    assert (stop, stop.why, stop.after_peak, stop.no_peak) == ("step budget 10", stops.Why.STEP_BUDGET, False, True)
    fp.add(2.5, 4.0)  # a drop of more than 5 %: the peak is confirmed
    s.stop = ""
    stop = Sampler.finish(s, 10)
    assert (stop, stop.after_peak, stop.no_peak) == (stops.AFTER_PEAK + "step budget 10", True, False)
    import json
    import pickle

    assert (
        json.loads(json.dumps({"stop": stop})) == {"stop": str(stop)}
        and pickle.loads(pickle.dumps(stop)).why is stop.why
    )


def test_a_drop_without_a_crack_confirms_no_peak():
    """A confined specimen's faces wobble after the isotropic phase: a small maximum, then a dip with no broken
    point, is no peak; the load rises past it and the real peak, with cracks, is found."""
    from vgcm import macro

    load = [0.0, 0.1, 0.3, 0.09, 0.05, 0.5, 1.0, 2.0, 3.0, 2.8, 2.0]
    strain = [1e-5 * i for i in range(len(load))]
    cracks = [0, 0, 0, 0, 0, 0, 0, 1, 5, 40, 90]
    assert macro.peak(strain, load, skip=1, cracks=cracks) == (3.0, 8e-5)
    assert macro.peak(strain, load, skip=1) == (0.3, 2e-5)  # without crack counts: the old reading
    rule = macro.FirstPeak(0.05, 1)
    assert [rule.add(v, e, n) for v, e, n in zip(load, strain, cracks)][4] is None
    assert rule.found == (3.0, 8e-5)
    # a softening peak confirmed once the first point breaks, at its own maximum
    rule = macro.FirstPeak(0.05, 1)
    for v, n in ((1.0, 0), (2.0, 0), (1.8, 0), (1.7, 0), (1.6, 3)):
        rule.add(v, 0.0, n)
    assert rule.found == (2.0, 0.0)


def test_the_progress_line_s_eta_is_bounded_by_the_stop_rules():
    from vgcm.loading import Loading, eta_bound

    L = Loading(max_strain=0.02, max_steps=400_000, post_peak_strain=1.5)
    # before the peak: max_strain (1e-4 strain per second: 150 s) or the step budget (1000 steps/s: 300 s)
    assert eta_bound(L, 5e-3, 1e-4, None, 100_000, 1000.0) == 150.0
    assert eta_bound(L, 5e-3, 1e-4, None, 390_000, 1000.0) == 10.0
    # after the peak at 5.4e-3: 1.5 x 5.4e-3 = 8.1e-3, i.e. 25 s from 5.6e-3
    assert eta_bound(L, 5.6e-3, 1e-4, (127e6, 5.4e-3), 100_000, 1000.0) == pytest.approx(25.0)
    assert eta_bound(L, 9e-3, 1e-4, (127e6, 5.4e-3), 100_000, 1000.0) == 0.0
