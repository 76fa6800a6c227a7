# SPDX-License-Identifier: GPL-2.0-or-later
"""VgcmCollider's stride: with boxes enlarged by a margin the sort runs rarely, yet every
contact that the every-step sort finds is found at the same step (the runs are identical)."""

import numpy as np
import pytest

import vgcm
from vgcm import boundary


@pytest.fixture(scope="module")
def disc():
    return vgcm.generate(shape="disc", diameter=0.02, seed=4)


def _brazilian(disc, model, margin, steps=1500, rate=2e-7):
    """A small disc squeezed between platens: the platen contacts are all new (non-Laguerre)."""
    from yade import O

    mat = vgcm.material(**vgcm.TABLE1[f"{'rigid' if model == 'rigid' else 'flexible'}-brittle"])
    scene = vgcm.build(disc, mat, model=model)
    col = scene.collider
    col.margin = margin
    top, bottom = boundary.add_platens(scene)
    O.bodies[top].state.vel = (0, -rate, 0)
    O.run(steps, True)
    platen = sorted(
        (i.id1, i.id2) for i in O.interactions if i.isReal and top in (i.id1, i.id2) or bottom in (i.id1, i.id2)
    )
    pos = np.array(
        [
            list(b.shape.nodes) if b.shape.flexible else [tuple(b.state.pos)[:2]]
            for b in [O.bodies[i] for i in range(len(disc.cells))]
        ],
        dtype=object,
    )
    x = np.concatenate([np.asarray(p, float).reshape(-1, 2) for p in pos])
    return col.sorts, platen, x


@pytest.mark.parametrize("model", ["flexible", "rigid"])
def test_stride_finds_the_same_contacts_at_the_same_steps(disc, model):
    margin = 0.02 * float(disc.cells["radius"].min())
    sorts_every, platen_every, x_every = _brazilian(disc, model, 0.0)
    sorts, platen, x = _brazilian(disc, model, margin)
    assert sorts_every == 1500  # margin 0: a sort per step
    assert sorts < 150  # the stride skips most of them
    assert len(platen) >= 3 and platen == platen_every  # the platens made new contacts, the same ones
    np.testing.assert_array_equal(x, x_every)  # bit for bit: every contact began at the same step


def test_negative_margin_is_refused(disc):
    from yade import O

    vgcm.build(disc, vgcm.material(), model="rigid")
    O.engines[1].margin = -1e-6
    with pytest.raises(RuntimeError, match="margin must be >= 0"):
        vgcm.run(1)
