# SPDX-License-Identifier: GPL-2.0-or-later
"""The adaptive loading control (vgcm.loading.Loading.control = 'adaptive'): its logic on synthetic
inputs (vgcm.adaptive.Adaptive, no scene), its settings' checks, and one small specimen loaded at the
constant default rate and adaptively."""

import json

import pytest

from vgcm import loading
from vgcm.adaptive import Adaptive, late_peak
from vgcm.loading import Loading


def adaptive(**kw):
    kw = dict(
        dict(
            control="adaptive",
            ramp_steps=100,
            sample_every=10,
            fast=4.0,
            slow=0.5,
            settle_steps=50,
            settle_unbalanced=1e-4,
            hold_max=1000,
            snapshot_every=50,
        ),
        **kw,
    )
    return Adaptive(Loading(**kw))


def test_default_is_the_adaptive_control():
    load = Loading()
    assert load.control == "adaptive" and load.servo == 0
    assert loading.CONTROLS == ("constant", "adaptive", "bracket")


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("control", "fastest", "control must be one of 'constant', 'adaptive', 'bracket'"),
        ("fast", 0.5, "fast must be >= 1"),
        ("slow", 0.0, r"slow must be in \(0, 1\]"),
        ("slow", 2.0, r"slow must be in \(0, 1\]"),
        ("rewind", 1.0, r"rewind must be in \(0, 1\)"),
        ("rewind", 0.0, r"rewind must be in \(0, 1\)"),
        ("snapshot_every", 10, "snapshot_every must be >= sample_every"),
        ("settle_steps", 5, "settle_steps must be >= sample_every"),
        ("settle_unbalanced", 0.0, "settle_unbalanced must be > 0"),
        ("settle_unbalanced", float("nan"), "settle_unbalanced must be > 0"),
        ("hold_max", 0, "hold_max must be >= 1"),
        ("after_peak", 0.0, "after_peak must be > 0"),
        ("fallback", 1.0, r"fallback must be in \(0, 1\)"),
        ("fallback", 0.0, r"fallback must be in \(0, 1\)"),
        ("probe", 1.0, r"probe must be in \[0, 1\)"),
        ("probe", -0.1, r"probe must be in \[0, 1\)"),
        ("fast", True, "fast must be >= 1"),
    ],
)
def test_bad_settings_are_refused_by_name(field, value, message):
    with pytest.raises(ValueError, match=message):
        Loading(**dict({"control": "adaptive", "sample_every": 20}, **{field: value}))


def test_servo_and_adaptive_exclude_each_other():
    with pytest.raises(ValueError, match="servo must be 0 with control='adaptive'"):
        Loading(control="adaptive", servo=1e-3)


def test_bad_settings_fail_before_any_step():
    """The script parameters reach Loading through vgcm.config.check, which runs before the specimen."""
    from vgcm import config

    p = config.defaults("uniaxial")
    p.update(control="adaptive", rewind=1.5)
    with pytest.raises(ValueError, match="rewind must be"):
        config.check(p)


def test_speed_ramps_to_fast_then_stops_and_restarts_slow():
    """Every change of speed takes ramp_steps: 0 -> fast in the fast pass; after the rewind, the face
    stops (the hold), and once settled it restarts at slow x rate (< fast: the rate goes down); once
    the slow pass has confirmed the peak, it goes on at after_peak x rate."""
    ctl = adaptive()
    L = ctl.load
    it, speeds = 0, []
    for _ in range(L.ramp_steps // L.sample_every + 3):
        it += L.sample_every
        speeds.append(ctl.update(it, 0, 1e-2))
    assert speeds[0] == pytest.approx(L.fast * L.sample_every / L.ramp_steps)
    assert all(b >= a for a, b in zip(speeds, speeds[1:])) and speeds[-1] == L.fast
    ctl.add_snapshot(it, 10, 1e-3)
    snap = ctl.snapshots[-1]
    ctl.rewound(snap, it + 500, 0, 7, (1e8, 2e-3))
    assert ctl.phase == "hold" and ctl.record["discarded_steps"] == 500 and ctl.record["fast_peak"] == [1e8, 2e-3]
    it, speeds = snap.iteration, []
    while ctl.phase == "hold":
        it += L.sample_every
        speeds.append(ctl.update(it, 7, 1e-5))
    hold, restart = speeds[:-1], speeds[-1]  # the last update ended the hold: the slow pass begins
    assert hold[-1] == 0.0 and all(b <= a for a, b in zip(hold, hold[1:]))
    assert restart == pytest.approx(L.slow * L.sample_every / L.ramp_steps)  # 0 -> slow over ramp_steps
    for _ in range(20):
        it += L.sample_every
        s = ctl.update(it, 7, 1e-5)
    assert s == L.slow < L.fast
    ctl.peak_confirmed(it)
    assert ctl.phase == "after" and ctl.after_start == it
    for _ in range(L.ramp_steps // L.sample_every):
        it += L.sample_every
        s = ctl.update(it, 9, 1e-2)
    assert s == L.after_peak


def test_peak_in_the_fast_pass_or_hold_changes_nothing():
    """Only the slow pass's confirmed peak switches to after_peak (the fast pass's is the driver's)."""
    ctl = adaptive()
    ctl.peak_confirmed(100)
    assert ctl.phase == "fast"
    ctl.add_snapshot(0, 0, 0.0)
    ctl.rewound(ctl.snapshots[0], 100, 0, 0, (1.0, 1.0))
    ctl.peak_confirmed(120)
    assert ctl.phase == "hold"


def test_hold_ends_when_settled():
    """The hold ends once the face is stopped, no point has broken for settle_steps steps and the
    unbalanced force ratio is <= settle_unbalanced; new cracks or a high ratio keep it going."""
    ctl = adaptive()
    L = ctl.load
    ctl.factor = 0.0
    ctl.add_snapshot(0, 0, 0.0)
    ctl.rewound(ctl.snapshots[0], 100, 0, 5, (1.0, 1.0))
    ctl.factor = ctl.span = 0.0
    it, cracks = 0, 5
    for _ in range(10):  # cracks still growing: no end
        it += L.sample_every
        cracks += 1
        ctl.update(it, cracks, 1e-6)
    assert ctl.phase == "hold"
    for _ in range(10):  # quiet, but the ratio is high: no end
        it += L.sample_every
        ctl.update(it, cracks, 1e-3)
    assert ctl.phase == "hold"
    quiet_from = it
    it += L.sample_every
    ctl.update(it, cracks, 1e-5)  # quiet for settle_steps already, ratio low: ends
    assert ctl.phase == "slow" and it - quiet_from < L.settle_steps + 2 * L.sample_every
    assert ctl.record["hold_end"] == "settled" and ctl.record["hold_steps"] == it
    assert ctl.record["hold_cracks"] == [5, cracks]


def test_the_probe_settles_a_loaded_start_then_moves_by_its_travel():
    """A loaded start (after the isotropic phase): the specimen rests at the start until settled (the secants'
    origin), then the face moves by the probe's travel, accelerating and braking over ramp_steps each, then rests:
    the travel covered (sum of factor x steps) is the one asked, to a sample's worth of braking."""
    ctl = adaptive()
    L = ctl.load
    ctl.add_snapshot(0, 0, 0.0)
    travel = 2.0 * L.ramp_steps  # at most travel / ramp_steps = 2 x rate
    ctl.approaching(ctl.snapshots[0], travel, settle_first=True)
    it, moved, phases = 0, 0.0, []
    while ctl.phase != "probed" and it < 10_000:
        f = ctl.update(it, 7, 1e-6 if it >= 200 else 1e-2)  # unsettled for the first 200 steps
        phases.append(ctl.phase)
        moved += f * L.sample_every
        it += L.sample_every
    assert ctl.record["origin_end"] == "settled" and phases[0] == "origin"
    first_move = phases.index("approach")
    assert 200 <= first_move * L.sample_every <= 200 + L.sample_every  # no move before the unbalanced force settles
    assert moved == pytest.approx(travel, rel=0.05)
    assert ctl.record["probe_end"] == "settled" and ctl.factor == 0.0


def test_hold_ends_at_hold_max():
    ctl = adaptive(hold_max=200)
    ctl.add_snapshot(0, 0, 0.0)
    ctl.rewound(ctl.snapshots[0], 100, 0, 0, (1.0, 1.0))
    it = 0
    while ctl.phase == "hold":
        it += 10
        ctl.update(it, it, 1.0)  # a crack per step: never quiet
    assert it == 200 and ctl.record["hold_end"] == "hold_max 200 steps"


def test_rate_goes_down_when_the_cracks_burst():
    """A synthetic fast pass (the strain follows the speed: kappa per unit of travel, factor x steps):
    the load rises linearly, then the cracks burst and the load falls (the peak the sampler's rule
    confirms); the control rewinds to the last snapshot from which the face, braked over ramp_steps,
    stops before rewind x the peak strain, and the speed after it is below the fast pass's.  Every
    snapshot is kept (the probe, the hold and the fallbacks each go back to one)."""
    from vgcm.macro import FirstPeak

    ctl = adaptive(rewind=0.8)
    L = ctl.load
    kappa = 2.5e-7
    fp = FirstPeak(L.peak_drop, loading.peak_skip(L))
    ctl.mark()
    ctl.add_snapshot(0, 0, 0.0)
    rows, it, eps, s, found = [], 0, 0.0, 0.0, None
    for k in range(1, 400):
        it += L.sample_every
        eps += s * L.sample_every * kappa
        cracks = k if eps < 1e-3 else k + int(1e9 * (eps - 1e-3) ** 2)  # the burst beyond 1e-3
        load = 1e9 * eps if eps <= 1e-3 else 1e9 * 1e-3 - 2e10 * (eps - 1e-3)
        s = ctl.update(it, cracks, 1e-2)
        rows.append((eps, load, cracks, s))
        found = fp.add(load, eps)
        if found:
            break
        if ctl.wants_snapshot(it):
            ctl.mark()
            ctl.add_snapshot(it, len(rows), eps)
    assert found is not None and found[1] == pytest.approx(1e-3, rel=0.02)
    assert len(ctl.snapshots) == 1 + sum(1 for _ in range(L.snapshot_every, it, L.snapshot_every))
    limit = L.rewind * found[1]
    snap = ctl.choose(limit)
    braking = 0.5 * snap.factor * L.ramp_steps * kappa  # the face stops this far beyond the snapshot
    assert ctl.stop_strain(snap) == pytest.approx(snap.strain + braking, rel=0.02) and ctl.stop_strain(snap) <= limit
    assert all(ctl.stop_strain(x) > limit for x in ctl.snapshots if x.iteration > snap.iteration)
    assert 0 < snap.strain and limit - ctl.stop_strain(snap) <= L.fast * L.snapshot_every * kappa
    fast = rows[-1][3]
    ctl.rewound(snap, it, 0, rows[snap.rows - 1][2], found)
    assert ctl.record["hold_strain"] == ctl.stop_strain(snap)
    after = [ctl.update(snap.iteration + L.sample_every * j, 0, 1e-6) for j in range(1, 60)]
    assert max(after) <= fast and after[-1] == L.slow < fast


def test_choose_falls_back_to_the_start():
    ctl = adaptive()
    ctl.mark()
    ctl.add_snapshot(0, 0, 0.0)
    ctl.mark()
    ctl.add_snapshot(50, 5, 5e-4)
    assert ctl.choose(1e-4).iteration == 0 and ctl.choose(1e-3).iteration == 50


@pytest.fixture(scope="module")
def small_runs(tmp_path_factory):
    """The 20 x 40 mm specimen (seed 1) at the constant default rate, adaptively (defaults) and adaptively
    with a fast pass at 6 x rate (its peak overshoots: the first hold fails and the control falls back)."""
    from vgcm import config, lab

    out = {}
    for name, kw in (
        ("constant", {"control": "constant"}),
        ("adaptive", {"control": "adaptive"}),
        ("fast6", {"control": "adaptive", "fast": 6.0}),
        ("probe3", {"control": "adaptive", "probe": 0.03}),
    ):
        p = config.defaults("uniaxial")
        p.update(
            width=0.02, height=0.04, plots=False, vtk=False, progress=0, OUT=str(tmp_path_factory.mktemp(name)), **kw
        )
        lab.run("uniaxial", p)
        out[name] = json.loads(open(f"{p['OUT']}/uniaxial.json").read())
    return out


def test_small_specimen_adaptive_matches_the_constant_rate(small_runs):
    """sigma_c and E within 1 % of the constant default rate, in fewer steps (measured, constant /
    adaptive: sigma_c 160.72 / 160.45 MPa, E 26.18 / 26.14 GPa, 29 101 / 20 383 steps)."""
    c, a = small_runs["constant"], small_runs["adaptive"]
    assert a["peak_stress"] == pytest.approx(c["peak_stress"], rel=0.01)
    assert a["E"] == pytest.approx(c["E"], rel=0.01)
    assert a["steps"] < c["steps"]
    r = a["control"]
    # every step spent counts: the fast pass (its discarded part included), the probe, the hold, the slow pass, the rest
    assert (
        r["steps_spent"]
        == a["steps"]
        == (r["fast_steps"] + r["probe_steps"] + r["hold_steps"] + r["slow_steps"] + r["after_steps"])
    )
    assert r["after_steps"] > 0 and r["fallbacks"] == [] and r["late_peak"] is None
    assert r["hold_end"] == "settled" and r["hold_strain"] <= 0.9 * r["fast_peak"][1]
    assert a["peak_strain"] > r["hold_strain"]  # the peak is the slow pass's, after the hold
    assert r["peak_from"] > 0


def test_probe_gives_the_secants_at_rest(small_runs):
    """E and nu of an adaptive run are the secants to the probe's settled state, in the elastic range
    (vgcm.parameters.ELASTIC_RANGE of the peak, before any contact point has broken); the fast pass's own
    curve gives them too (E_curve, nu_curve), and the second figure over 5-25 % (E_5_25, nu_5_25)."""
    from vgcm.macro import secant_moduli
    from vgcm.parameters import ELASTIC_RANGE

    a = small_runs["adaptive"]
    r = a["control"]
    assert r["probe_end"] == "settled" and r["probe_row"]["speed"] == 0.0
    assert r["probe_row"]["cracks_tensile"] + r["probe_row"]["cracks_shear"] == 0
    lo, hi = ELASTIC_RANGE
    assert lo * a["peak_stress"] <= r["probe_row"]["load"] <= hi * a["peak_stress"]
    assert a["modulus_range"] == [r["probe_row"]["load"] / a["peak_stress"]] * 2
    assert (a["E"], a["nu"]) == pytest.approx(secant_moduli(r["probe_origin"], r["probe_row"]))
    assert a["modulus_method"].startswith("secants") and a["E_curve"] > 0 and a["nu_curve"] > 0
    assert a["E_5_25"] > 0 and a["nu_5_25"] > 0


def test_the_probe_s_secants_do_not_depend_on_its_level(small_runs):
    """The assembly is linear below the first cracks: a probe at half the load (probe 0.03 against 0.06) gives
    the same secants (measured: E and nu equal to 4 digits)."""
    a, b = small_runs["adaptive"], small_runs["probe3"]
    assert b["control"]["probe_row"]["load"] == pytest.approx(0.5 * a["control"]["probe_row"]["load"], rel=0.2)
    assert b["E"] == pytest.approx(a["E"], rel=1e-3) and b["nu"] == pytest.approx(a["nu"], rel=2e-3)
    assert b["peak_stress"] == a["peak_stress"]  # the probe is off the path: loadTmp goes back to the fast pass


def test_a_late_peak_falls_back(small_runs):
    """At 6 x rate the fast peak overshoots: the hold at 0.9 x its strain is past the quasi-static peak,
    the specimen fails at rest or does not rise after it, and the control goes back to <= 0.9 x that hold's strain; the steps of the
    failed attempt count, and the peak is the second slow pass's (within 2.5 % of the constant rate:
    the fast pass at 6 x rate leaves more damage than one at 4 x)."""
    c, f = small_runs["constant"], small_runs["fast6"]
    r = f["control"]
    assert len(r["fallbacks"]) == 1 and r["fallbacks"][0]["why"] in (
        "the load fell during the hold",
        "the peak came within the restart ramp",
    )
    assert r["hold_strain"] <= 0.9 * r["fallbacks"][0]["hold_strain"] and r["late_peak"] is None
    assert (
        r["steps_spent"]
        == f["steps"]
        == (
            r["fast_steps"]
            + r["probe_steps"]
            + r["fallbacks"][0]["steps"]
            + r["hold_steps"]
            + r["slow_steps"]
            + r["after_steps"]
        )
    )
    assert r["hold_strain"] < f["peak_strain"] < r["fallbacks"][0]["hold_strain"]
    assert f["peak_stress"] == pytest.approx(c["peak_stress"], rel=0.025)


def test_late_peak_and_collapse_rules():
    """The slow pass's peak (fed from its first row) is late if it came within the restart ramp; at rest
    the specimen has collapsed once the load is below stop_fraction x its value at the rest's start."""
    from vgcm.adaptive import collapsed
    from vgcm.macro import FirstPeak

    L = Loading(control="adaptive", ramp_steps=100, sample_every=10)  # restart ramp: 10 samples
    rule = FirstPeak(L.peak_drop, 0)
    for v in (10.0, 9.9, 9.0):  # no rise after the rest
        rule.add(v, 0.0)
    assert rule.found is not None and late_peak(rule, L) == "the peak came within the restart ramp"
    rule = FirstPeak(L.peak_drop, 0)
    for k, v in enumerate([9.0 + 0.1 * j for j in range(30)] + [9.0]):
        rule.add(v, 1e-4 * k)
    assert rule.found is not None and late_peak(rule, L) == ""
    assert collapsed(6.9, 10.0, L) and not collapsed(7.1, 10.0, L)  # stop_fraction 0.7


def test_a_hold_that_does_not_settle_falls_back():
    """A hold that ends at hold_max (cracks still growing at rest) began past the quasi-static peak."""
    from vgcm.adaptive import unsettled

    ctl = adaptive(hold_max=200)
    ctl.add_snapshot(0, 0, 0.0)
    ctl.add_snapshot(50, 5, 1e-4)
    ctl.rewound(ctl.snapshots[1], 100, 0, 10, (1.0, 2e-4))
    cracks = 10
    for it in range(50, 400, 10):  # a crack every sample: never quiet
        cracks += 1
        ctl.update(it, cracks, 0.0)
        if ctl.phase != "hold":
            break
    assert ctl.phase == "slow" and ctl.record["hold_end"] == "hold_max 200 steps" and unsettled(ctl.record["hold_end"])
    assert not unsettled("settled") and not unsettled(None)


def test_json_carries_the_evidence(small_runs):
    c, a = small_runs["constant"], small_runs["adaptive"]
    assert c["loading"]["control"] == "constant" and c["control"] is None
    assert c["quasi_static"]["speed_at_peak"] == 1.0 and c["quasi_static"]["rate_at_peak_vs_default"] == 1.0
    assert a["loading"]["control"] == "adaptive" and a["loading"]["fast"] == 4.0 and a["loading"]["probe"] == 0.06
    assert a["quasi_static"]["rate_at_peak_vs_default"] == pytest.approx(a["loading"]["slow"])
    assert a["quasi_static"]["unbalanced_at_peak"] > 0


def test_the_steps_left_follow_the_phases_lengths():
    """The progress line's estimate: none in the fast pass; at the hold's start its rest (ramp_steps +
    settle_steps), the slow pass (at slow x rate) from the hold's strain to the fast peak's, and the rest to
    post_peak_strain x the peak strain at after_peak x rate, at the fast pass's strain per unit of travel; once the
    peak is confirmed, from its strain."""
    ctl = adaptive(after_peak=8.0, post_peak_strain=1.5)
    L = ctl.load
    ctl.add_snapshot(0, 0, 0.0)
    ctl.travel = 1000.0  # factor x steps: 1e-3 of strain, 1e-6 a unit of travel
    ctl.add_snapshot(250, 25, 1e-3)
    assert ctl.steps_left(250, 1e-3, None) is None  # the fast pass: its peak is not known yet
    ctl.factor = 4.0
    ctl.rewound(ctl.snapshots[0], 300, 0, 0, (1.0, 1e-3))
    ctl.record["hold_strain"] = 0.8e-3  # a snapshot there (the test's shortcut)
    after = 0.5e-3 / (8.0 * 1e-6)  # from the fast peak's strain to 1.5 x it
    rest = L.ramp_steps + L.settle_steps
    assert ctl.steps_left(0, 0.8e-3, None) == (int(rest + 0.2e-3 / (0.5 * 1e-6) + after), "hold")
    assert ctl.steps_left(10**4, 0.8e-3, None)[0] == int(L.sample_every + 0.2e-3 / 0.5e-6 + after)  # a long hold
    ctl.phase = "slow"
    assert ctl.steps_left(500, 0.9e-3, None) == (int(0.1e-3 / 0.5e-6 + after), "slow pass")
    ctl.peak_confirmed(700)
    assert ctl.steps_left(800, 1.1e-3, (1.0, 0.96e-3)) == (int((1.44e-3 - 1.1e-3) / 8e-6), "after the peak")
