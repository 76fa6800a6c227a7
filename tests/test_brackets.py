# SPDX-License-Identifier: GPL-2.0-or-later
"""The hold-test bracket (vgcm.brackets, Loading.control = 'bracket'): the bracket and the bisection on
synthetic holds, the hold classification one sample at a time, and small specimens of each test whose
base run is the constant-rate run to the last bit."""

import json

import pytest

from vgcm import brackets
from vgcm.brackets import FAILED, STABLE, UNCLASSIFIED, Bracket, bracket, next_level
from vgcm.loading import Loading


def hold(level, outcome, start, end=None):
    return {"level": level, "strain": level, "outcome": outcome, "start_load": start, "end_load": end if end else start}


def test_bracket_from_the_holds():
    holds = [
        hold(5.0, STABLE, 120.0, 119.5),
        hold(5.3, STABLE, 126.7, 126.2),
        hold(5.4, FAILED, 128.8, 104.0),
        hold(5.5, FAILED, 129.9, 58.0),
        hold(5.35, UNCLASSIFIED, 127.5, 127.0),
    ]
    lo, hi, width, why = bracket(holds, 133.1)
    assert (lo, hi, why) == (126.2, 128.8, "")
    assert width == pytest.approx(2.6 / 127.5, rel=1e-12)
    # no failed level: the base run's peak is the upper bound; an unclassified level bounds nothing
    lo, hi, _, _ = bracket([hold(5.3, STABLE, 126.7, 126.2), hold(5.35, UNCLASSIFIED, 127.5)], 130.0)
    assert (lo, hi) == (126.2, 130.0)
    # a failed level below the highest stable one bounds nothing
    lo, hi, _, _ = bracket([hold(5.0, FAILED, 110.0), hold(5.3, STABLE, 126.7, 126.2)], 130.0)
    assert (lo, hi) == (126.2, 130.0)
    assert bracket([hold(5.4, FAILED, 128.8)], 130.0)[::3] == (None, "no stable level")
    # a failed level that started below the highest stable relaxed load was failing while braked: no bound
    lo, hi, width, why = bracket(
        [hold(5.45, STABLE, 129.83, 129.80), hold(5.459, FAILED, 129.50, 123.0), hold(5.47, FAILED, 129.95, 123.1)],
        130.54,
    )
    assert (lo, hi) == (129.80, 129.95) and width > 0 and why.startswith("1 failed level(s) started below")
    lo, hi, _, why = bracket([hold(5.45, STABLE, 129.83, 129.80), hold(5.459, FAILED, 129.50, 123.0)], 130.54)
    assert (lo, hi) == (129.80, 130.54) and why


def test_bisection_steps_down_then_halves():
    e = 6.0
    first, _ = next_level([], e, 10)
    assert first == pytest.approx(0.95 * e)
    # not stable at 0.95: down to 0.90, then 0.80 (steps of 0.05 x 2^k)
    h = [hold(first, FAILED, 1.0)]
    e2, _ = next_level(h, e, 10)
    assert e2 == pytest.approx(0.90 * e)
    h.append(hold(e2, UNCLASSIFIED, 1.0))
    e3, _ = next_level(h, e, 10)
    assert e3 == pytest.approx(0.80 * e)
    # stable there: halve between it and the lowest level above that was not stable
    h.append(hold(e3, STABLE, 1.0))
    e4, _ = next_level(h, e, 10)
    assert e4 == pytest.approx(0.85 * e)
    # stable at 0.95 first: halve towards the base peak strain
    assert next_level([hold(first, STABLE, 1.0)], e, 10)[0] == pytest.approx(0.975 * e)
    # the budget and the resolution end the search, saying why
    assert next_level(h, e, 3) == (None, "max_holds 3 holds run")
    close = [hold(5.0, STABLE, 1.0), hold(5.0 + 1e-4, FAILED, 1.0)]
    assert next_level(close, e, 10)[0] is None
    apart = [hold(5.0, STABLE, 1.0), hold(5.1, FAILED, 1.0)]
    assert next_level(apart, e, 10)[0] == pytest.approx(5.05) and next_level(apart, e, 10, resolution=0.2)[0] is None
    # the strains where the holds came to rest decide, not the levels asked
    moved = [dict(hold(5.0, STABLE, 1.0), strain=5.02), dict(hold(5.1, FAILED, 1.0), strain=5.12)]
    assert next_level(moved, e, 10)[0] == pytest.approx(5.07)


def control(**kw):
    kw = dict(
        dict(
            control="bracket",
            ramp_steps=100,
            sample_every=10,
            settle_steps=50,
            settle_unbalanced=1e-4,
            hold_max=200,
            peak_drop=0.05,
        ),
        **kw,
    )
    return Bracket(Loading(**kw))


def rest(ctl, loads, unbalanced, cracks, it0=1000):
    """Feed a hold at rest: the braking done, then rows every sample_every steps; the outcome and the step."""
    ctl.begin_hold(brackets.Snapshot("m", it0 - 500, 1.0, 1.0), 2.0, it0 - 500)
    ctl.phase, ctl.factor = "brake", 0.0
    out = None
    for i, (v, u, c) in enumerate(zip(loads, unbalanced, cracks)):
        out = ctl.watch(it0 + 10 * i, {"strain": 2.0, "load": v}, c, u)
        if out:
            return out, i
    return out, None


def test_a_hold_settles_fails_or_stays_unclassified():
    n = 100
    # settles: no crack for settle_steps steps and the unbalanced ratio low
    out, i = rest(control(), [100.0] * n, [1e-3] * 10 + [1e-5] * (n - 10), [5] * 3 + [6] * (n - 3))
    assert out == STABLE and i == 10
    # fails: the load falls below 0.95 x its value at the start of the rest
    ctl = control()
    out, i = rest(ctl, [100.0, 99.0, 96.0, 94.9] + [90.0] * n, [1e-2] * n, list(range(n)))
    assert out == FAILED and i == 3 and ctl.holds[-1]["end_load"] == 94.9 and ctl.holds[-1]["cracks"] == [0, 3]
    # neither within hold_max: extended once, then unclassified, never stable
    ctl = control()
    out, i = rest(ctl, [100.0] * n, [1e-2] * n, list(range(n)))
    assert out == UNCLASSIFIED and i == 40 and ctl.holds[-1]["extended"] and ctl.holds[-1]["rest_steps"] == 400


def test_bad_bracket_settings_refused():
    for kw, msg in (
        ({"levels": (5e-3, 4e-3)}, "levels must be"),
        ({"levels": (-1.0,)}, "levels must be"),
        ({"bracket_width": 0.0}, "bracket_width must be"),
        ({"max_holds": 0}, "max_holds must be"),
        ({"servo": 1e-3}, "servo must be 0 with control='bracket'"),
    ):
        with pytest.raises(ValueError, match=msg):
            Loading(control="bracket", **kw)


SMALL = dict(
    width=0.02,
    height=0.04,
    diameter=0.03,
    plots=False,
    vtk=False,
    progress=0,
    rate=3.90625e-8,
    ramp_steps=200,
    sample_every=5,
)


@pytest.fixture(scope="module")
def small_brackets(tmp_path_factory):
    """Each test at the constant rate and with control='bracket' (bisection, at most 4 holds)."""
    from vgcm import config, lab

    out = {}
    for test in ("uniaxial", "tension", "brazilian"):
        for name, kw in (
            ("constant", {"control": "constant"}),
            ("bracket", {"control": "bracket", "max_holds": 4, "hold_max": 8000}),
        ):
            p = config.defaults(test)
            p.update(SMALL, OUT=str(tmp_path_factory.mktemp(f"{test}-{name}")), **kw)
            lab.run(test, p)
            out[test, name] = (
                json.loads(open(f"{p['OUT']}/{test}.json").read()),
                open(f"{p['OUT']}/{test}.csv").read(),
            )
    return out


@pytest.mark.parametrize("test", ["uniaxial", "tension", "brazilian"])
def test_small_brackets(small_brackets, test):
    (c, c_csv), (b, b_csv) = small_brackets[test, "constant"], small_brackets[test, "bracket"]
    # the base run is the constant-rate run, bit for bit, and the scene ends in its final state
    assert b_csv == c_csv
    for k in ("peak_stress", "peak_strain", "cracks", "E", "nu"):
        assert b.get(k) == c.get(k), k
    r = b["control"]
    assert r["base_steps"] == c["steps"] and b["steps"] == r["steps_spent"] == r["base_steps"] + r["hold_steps"]
    assert 1 <= len(r["holds"]) <= 4 and r["end"]
    base_peak = r["base_peak"][0]
    for h in r["holds"]:
        assert h["outcome"] in (STABLE, FAILED, UNCLASSIFIED)
        assert h["snapshot_strain"] <= h["strain"]
        # braked to rest at the level, to a sample's travel at the base rate
        travel = SMALL["sample_every"] * b["params"]["rate"] / (0.03 if test == "brazilian" else 0.04)
        assert abs(h["strain"] - h["level"]) <= max(0.005 * h["level"], 1.5 * travel), (h, travel)
        assert h["start_load"] <= 1.01 * base_peak
    lo, hi = r["bracket"]["lower"], r["bracket"]["upper"]
    if lo is not None:
        assert hi <= base_peak and (lo <= hi or r["bracket"]["why"])
        assert r["bracket"]["width"] == pytest.approx((hi - lo) / (0.5 * (hi + lo)), rel=1e-12)
