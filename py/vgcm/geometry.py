# SPDX-License-Identifier: GPL-2.0-or-later
"""Plane polygon and triangle formulas, the one copy the package uses.

    polygon_area(v)             signed area of a polygon (> 0 for CCW vertices)
    polygon_moments(v)          area, area centroid and polar second moment about the origin
    edge_distances(v, q)        signed distances from a point to the lines of a CCW polygon's edges
    triangle_areas(xy, tri)     signed areas of triangles given by node indices

`v` is an (n, 2) array of vertices, the last joined back to the first (shoelace
formulas: the cross products x_k y_k+1 - x_k+1 y_k of consecutive vertices)."""

import numpy as np


def _shoelace(v):
    """The coordinates, those of the next vertex, and the cross products of consecutive vertices."""
    x, y = v[:, 0], v[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    return x, y, xn, yn, x * yn - xn * y


def _area(cross):
    return 0.5 * cross.sum()


def polygon_area(v):
    """Signed area of the polygon v (> 0 when its vertices run CCW)."""
    return _area(_shoelace(v)[4])


def polygon_moments(v):
    """(area A, centroid (2,), J) of the CCW polygon v; J = integral of x^2 + y^2 over it (the polar
    second moment about the origin: a rigid cell's rotational inertia per unit density and thickness,
    with v relative to its centre)."""
    x, y, xn, yn, cross = _shoelace(v)
    a = _area(cross)
    centroid = np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (6 * a)
    polar = ((x * x + x * xn + xn * xn + y * y + y * yn + yn * yn) * cross).sum() / 12
    return a, centroid, polar


def edge_distances(v, q):
    """Signed distances from point q to the lines of the CCW polygon's edges (> 0 inside)."""
    side = np.roll(v, -1, axis=0) - v
    cross = side[:, 0] * (q[1] - v[:, 1]) - side[:, 1] * (q[0] - v[:, 0])
    return cross / np.hypot(side[:, 0], side[:, 1])


def triangle_areas(xy, triangles):
    """Signed areas (> 0 for CCW) of the triangles (T, 3) of node indices into the points xy (N, 2)."""
    p = xy[triangles]
    return 0.5 * (
        (p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1]) - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0])
    )
