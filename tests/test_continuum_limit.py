# SPDX-License-Identifier: GPL-2.0-or-later
"""Stiff-contact limit: with K_n x 1e4 (and unbreakable contacts)
a flexible specimen is one plane-stress body: macroscopic E and nu equal E_fe, nu_fe."""

import numpy as np
import pytest

import vgcm


def test_stiff_contacts_give_the_continuum(small):
    from yade.wrapper import Omega

    O = Omega()
    base = vgcm.material()
    mat = vgcm.material(kn=base.kn * 1e4, sigma_t=1e12, tau=1e12)  # stiff and unbreakable
    vgcm.build(small, mat, model="flexible", new_contacts=False)
    W, H, t = small.params["width"], small.params["height"], small.params["thickness"]
    strain = -1e-4
    top, bottom, faces = [], [], {"left": [], "right": []}
    for b in O.bodies:
        s = b.shape
        blocked = [0] * len(s.nodes)
        nodes = [tuple(p) for p in s.nodes]
        for i, (x, y) in enumerate(nodes[:-1]):
            if abs(y - H) < 1e-12:  # top face: displaced, x free
                blocked[i] |= 2
                top.append((b.id, i))
            elif abs(y) < 1e-12:  # bottom face: y fixed, x free
                blocked[i] |= 2
                bottom.append((b.id, i))
            if abs(x) < 1e-12:
                faces["left"].append((b.id, i))
            if abs(x - W) < 1e-12:
                faces["right"].append((b.id, i))
        # only the top face is moved: the load must cross every contact on its way down (with the
        # default K_n this gives E = 0.52 E_fe, so the contacts are really in the load path)
        nodes = [((x, y * (1 + strain)) if abs(y - H) < 1e-12 else (x, y)) for (x, y) in nodes]
        s.nodes = nodes
        s.nodeBlocked = blocked
    first = min(bottom)  # one bottom node also fixed in x
    O.bodies[first[0]].shape.nodeBlocked = [
        (3 if i == first[1] else v) for i, v in enumerate(O.bodies[first[0]].shape.nodeBlocked)
    ]
    O.run(40000, True)
    force = sum(O.bodies[i].shape.nodeForce[k][1] for i, k in top)  # internal force on the top nodes
    sigma = -force / (W * t)  # platen stress; compression < 0
    x = {f: np.mean([O.bodies[i].shape.nodes[k][0] for i, k in faces[f]]) for f in faces}
    lateral = (x["right"] - x["left"]) / W - 1
    E = sigma / strain
    nu = -lateral / strain
    assert E == pytest.approx(mat.feYoung, rel=2e-2)
    assert nu == pytest.approx(mat.fePoisson, rel=2e-2)
