# SPDX-License-Identifier: GPL-2.0-or-later
"""The unbalanced force ratio (VgcmIntegrator.unbalanced) and the quasi-static loading servo
(vgcm.loading.Loading.servo) that reads it."""

import numpy as np
import pytest

import vgcm
from vgcm import loading, protocols
from vgcm.boundary import BOTTOM, TOP, Faces


@pytest.fixture(scope="module")
def block():
    return vgcm.generate(width=0.02, height=0.04, seed=3)


@pytest.mark.parametrize("model", ["flexible", "rigid"])
def test_unbalanced_is_its_definition(block, model):
    """sum |F| over the free nodes / dynamic rigid cells (free components of the last step's undamped
    resultant) over sum |F| of the contact points, recomputed from the Python side."""
    from yade import O

    mat = vgcm.material(**vgcm.TABLE1[f"{model}-brittle"])
    scene = vgcm.build(block, mat, model=model)
    f = Faces(block, mat.thickness)
    for axis in ("x", "y"):
        f.prescribe(BOTTOM, axis, 0.0)
    f.prescribe(TOP, "y", -1e-7)
    O.run(300, True)
    free = 0.0
    for b in (O.bodies[i] for i in range(len(block.cells))):
        sh = b.shape
        if sh.flexible:
            blocked = list(sh.nodeBlocked) or [0] * len(sh.nodes)
            for F, bits in zip(sh.nodeForce, blocked):
                free += np.hypot(*[F[a] if not bits & (1 << a) else 0.0 for a in (0, 1)])
        elif b.dynamic:
            F = O.forces.f(b.id)
            free += np.hypot(
                *[F[a] if a not in ("xy".index(c) for c in b.state.blockedDOFs if c in "xy") else 0.0 for a in (0, 1)]
            )
    contact = sum(np.hypot(*p) for i in O.interactions if i.isReal for p in i.phys.pointForce)
    u = scene.integrator.unbalanced
    assert 0 < u < 1
    assert u == pytest.approx(free / contact, rel=1e-9)


def test_servo_follows_its_rule(block):
    """Every sample: s = min(ramp, s_prev + d, max(s_prev - d, clip(2 - u/servo, 0, 1))) with
    d = sample_every/ramp_steps, the servo acting after the ramp; with a tolerance below the
    elastic floor of u the loading slows down (the mean speed after the ramp is < 1)."""
    mat = vgcm.material(**vgcm.TABLE1["flexible-brittle"])
    scene = vgcm.build(block, mat)
    load = loading.Loading(
        progress=0,
        rate=1e-7,
        ramp_steps=200,
        sample_every=5,
        max_strain=1e-3,
        servo=1e-3,
        max_steps=20000,
        control="constant",
    )
    c = protocols.compression(scene, load=load).curves
    d = load.sample_every / load.ramp_steps
    s_prev = 0.0
    for step, s, u in zip(c["step"], c["speed"], c["unbalanced"]):
        # the sampler runs at iteration multiples of sample_every; 'step' is counted from the start
        ramp = min(1.0, step / load.ramp_steps)
        target = min(1.0, max(0.0, 2 - u / load.servo)) if ramp >= 1 else 1.0
        assert s == pytest.approx(min(ramp, s_prev + d, max(s_prev - d, target)), abs=1e-12)
        s_prev = s
    after = c["step"] > load.ramp_steps
    assert c["speed"][after].mean() < 0.9
    assert np.diff(c["eps_a"])[after[1:]].min() >= -1e-12  # the face never moves back


def test_servo_must_be_non_negative():
    with pytest.raises(ValueError, match="servo must be >= 0"):
        loading.Loading(servo=-1e-3)


@pytest.mark.parametrize(
    "attr, value, message",
    [("blowupFactor", 1.0, "blowupFactor must be > 1"), ("blowupWindow", -1, "blowupWindow must be >= 0")],
)
def test_guard_parameters_are_checked(block, attr, value, message):
    scene = vgcm.build(block, vgcm.material())
    setattr(scene.integrator, attr, value)
    with pytest.raises(Exception, match=message):
        scene.integrator.refreshMasses()
