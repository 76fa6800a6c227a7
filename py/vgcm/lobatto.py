# SPDX-License-Identifier: GPL-2.0-or-later
"""Gauss-Lobatto contact points on a Laguerre edge (formulation §3-4).

Edge coordinate xi in [-1, 1] (both ends included); `WEIGHTS` are the
fractions of the contact area A_c = W t carried by each point.  One point is
the PCM case: at the reference point, with d_v = 0.
"""
import math
import numpy as np

_S = math.sqrt(3.0 / 7.0)
XI = {
    1: np.array([0.0]),
    2: np.array([-1.0, 1.0]),
    3: np.array([-1.0, 0.0, 1.0]),
    5: np.array([-1.0, -_S, 0.0, _S, 1.0]),
}
WEIGHTS = {
    1: np.array([1.0]),
    2: np.array([0.5, 0.5]),
    3: np.array([1 / 6, 2 / 3, 1 / 6]),
    5: np.array([1 / 20, 49 / 180, 16 / 45, 49 / 180, 1 / 20]),
}
COUNTS = tuple(XI)


def offsets(w1, w2, npoints):
    """Signed tangential offsets W^[J] of the points of edges whose ends sit at
    offsets w1, w2 from the reference point (arrays of shape (E,)) -> (E, npoints).
    One point (PCM) sits at the reference point itself: offset 0."""
    if npoints not in XI:
        raise ValueError(f"npoints must be one of {COUNTS}, got {npoints!r}")
    w1, w2 = np.asarray(w1, float), np.asarray(w2, float)
    if npoints == 1:
        return np.zeros((w1.size, 1))
    mid, half = 0.5 * (w1 + w2), 0.5 * (w2 - w1)
    return mid[:, None] + half[:, None] * XI[npoints][None, :]
