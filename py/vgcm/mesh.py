# SPDX-License-Identifier: GPL-2.0-or-later
"""From circles to the mesh tables of an assembly (formulation §2, steps 4-6).

* Laguerre cells: `VgcmLaguerre.tessellate` (C++, CGAL Regular_triangulation_2,
  weights R^2), clipped to the specimen outline.  Seeds with an empty cell
  (hidden weighted points) are dropped and reported.
* Per cell: nodes at its vertices (never shared between cells) and one inner
  node; fan triangles (v_k, v_k+1, inner); triangle k is owned by edge k.
  Inner node rule: the circle centre if its distance to every edge line is at
  least inner_margin * sqrt(area), otherwise the area centroid (counted in
  Assembly.info['inner_moved']).
* Per shared edge (contact): the two cells and the triangles the edge owns,
  end points, length W, thickness t, normal n from a to b (F7) and the circle
  overlap (F8).  The contact geometry of the model (reference point, d_v and
  the Lobatto points, F9-F10) is computed by the C++ side when the contact is
  created (`VgcmGeom`).
"""

import numpy as np

from .geometry import edge_distances, polygon_moments

CELL_DTYPE = np.dtype(
    [
        ("center", "f8", 2),  # generating circle centre (the weighted seed)
        ("radius", "f8"),  # generating circle radius R
        ("area", "f8"),
        ("centroid", "f8", 2),  # area centroid
        ("inner", "f8", 2),  # inner node position
        ("inner_moved", "?"),  # inner node moved from the seed to the centroid
        ("seed", "i8"),  # index of the circle in Assembly.circles
        ("first_node", "i8"),  # nodes first_node .. +n_vertices-1 are the vertices (CCW), then the inner node
        ("n_vertices", "i8"),
        ("first_triangle", "i8"),  # triangle first_triangle + k is owned by edge k (vertex k -> k+1)
    ]
)

EDGE_DTYPE = np.dtype(
    [
        ("a", "i8"),
        ("b", "i8"),  # cells, a < b
        ("tri_a", "i8"),
        ("tri_b", "i8"),  # the triangles the edge owns in a and in b
        ("nodes_a", "i8", 2),  # nodes at p1, p2 in a's mesh (in b's: the triangle tri_b's
        # first two nodes, p2 then p1)
        ("p1", "f8", 2),
        ("p2", "f8", 2),  # end points, CCW as seen from a
        ("length", "f8"),  # W (contact length)
        ("thickness", "f8"),  # t; A_c = length * thickness
        ("normal", "f8", 2),  # n = (x_b - x_a)/d    (F7)
        ("overlap", "f8"),  # U^n = R_a + R_b - d  (F8)
    ]
)

BOUNDARY_DTYPE = np.dtype(
    [
        ("cell", "i8"),
        ("tri", "i8"),
        ("nodes", "i8", 2),
        ("p1", "f8", 2),
        ("p2", "f8", 2),
        ("length", "f8"),
        ("side", "i8"),  # outline side index (rectangle: 0 bottom, 1 right, 2 top, 3 left)
    ]
)


def tessellate(centers, radii, outline_pts, snap):
    """Raw power cells from the C++ side: (list of (k,2) arrays, list of label arrays, hidden)."""
    from yade.wrapper import VgcmLaguerre

    ol = np.asarray(outline_pts, float)
    raw = VgcmLaguerre.tessellate(
        centers[:, 0].tolist(),
        centers[:, 1].tolist(),
        np.asarray(radii).tolist(),
        ol[:, 0].tolist(),
        ol[:, 1].tolist(),
        float(snap),
    )
    verts = [np.array(v, float).reshape(-1, 2) for v in raw["vertices"]]
    labels = [np.array(l, np.int64) for l in raw["neighbours"]]
    hidden = list(raw["hidden"])
    _join_across_collapsed(verts, labels, hidden, snap)
    return verts, labels, hidden, int(raw["nHiddenPoints"])


def _join_across_collapsed(verts, labels, hidden, snap):
    """A cell thinner than snap collapses (its vertices merge: empty, listed in hidden) and leaves the edges of
    its neighbours labelled with it.  Two such edges with the same end points (the merged vertices) face each
    other across it: their cells become neighbours (labels rewritten in place).  An edge left without such a
    partner, or a pair of cells that would then share two edges, is refused naming snap."""
    gone = set(hidden)
    faces = {}
    for i, lab in enumerate(labels):
        k = len(lab)
        for e in np.flatnonzero(np.isin(lab, list(gone))) if gone else ():
            start, end = tuple(verts[i][e]), tuple(verts[i][(e + 1) % k])
            faces.setdefault((int(lab[e]), min(start, end), max(start, end)), []).append((i, int(e)))
    for (collapsed, _, _), sides in faces.items():
        if len(sides) != 2 or sides[0][0] == sides[1][0]:
            i, e = sides[0]
            raise ValueError(
                f"snap={snap!r} m collapses the cell of seed {collapsed} (thinner than snap) and its neighbour {i} "
                f"cannot be joined across it (edge {e}, {len(sides)} side(s)): lower snap below the width "
                "of the thinnest cell"
            )
        (a, ea), (b, eb) = sides
        if b in labels[a] or a in labels[b]:
            raise ValueError(
                f"snap={snap!r} m collapses the cell of seed {collapsed}, and joining across it would give cells of "
                f"seeds {a} and {b} a second common edge: lower snap below the width of the thinnest cell"
            )
        labels[a][ea], labels[b][eb] = b, a


def build(centers, radii, verts, labels, thickness, inner_margin):
    """Cells, nodes, triangles, contact edges and boundary edges from power cells."""
    keep = [i for i, v in enumerate(verts) if len(v) >= 3]
    cell_of_seed = -np.ones(len(verts), np.int64)
    cell_of_seed[keep] = np.arange(len(keep))
    cells = np.zeros(len(keep), CELL_DTYPE)
    nodes, node_cell, tris = [], [], []
    nn = nt = 0
    for c, i in enumerate(keep):
        v = verts[i]
        a, cen, _ = polygon_moments(v)
        seed = centers[i]
        moved = edge_distances(v, seed).min() < inner_margin * np.sqrt(a)
        inner = cen if moved else seed
        k = len(v)
        cells[c] = (seed, radii[i], a, cen, inner, moved, i, nn, k, nt)
        nodes.append(np.vstack([v, inner]))
        node_cell.append(np.full(k + 1, c))
        ring = np.arange(k)
        tris.append(np.column_stack([nn + ring, nn + (ring + 1) % k, np.full(k, nn + k)]))
        nn += k + 1
        nt += k
    nodes = np.vstack(nodes)
    triangles = np.vstack(tris).astype(np.int64)

    # edges: pair each labelled edge of a with the matching one of b
    owner = {}
    bnd = []
    for c, i in enumerate(keep):
        cl, k = cells[c], cells[c]["n_vertices"]
        for e, lab in enumerate(labels[i]):
            n1, n2 = cl["first_node"] + e, cl["first_node"] + (e + 1) % k
            if lab < 0:
                bnd.append(
                    (
                        c,
                        cl["first_triangle"] + e,
                        (n1, n2),
                        nodes[n1],
                        nodes[n2],
                        np.linalg.norm(nodes[n2] - nodes[n1]),
                        -lab - 1,
                    )
                )
                continue
            other = cell_of_seed[lab]
            if other < 0:
                raise RuntimeError(f"vgcm: cell of seed {i} borders the empty cell of seed {lab}")
            owner.setdefault((min(c, other), max(c, other)), {})[c] = (cl["first_triangle"] + e, n1, n2)
    pairs = sorted(owner)
    rows = []
    for a, b in pairs:
        sides = owner[(a, b)]
        if len(sides) != 2:
            raise RuntimeError(f"vgcm: the edge between cells {a} and {b} is seen from one side only")
        rows.append((a, b) + sides[a] + sides[b])
    rows = np.array(rows, np.int64).reshape(-1, 8)
    edges = np.zeros(len(rows), EDGE_DTYPE)
    a, b = rows[:, 0], rows[:, 1]
    edges["a"], edges["b"], edges["tri_a"], edges["tri_b"] = a, b, rows[:, 2], rows[:, 5]
    edges["nodes_a"] = rows[:, 3:5]
    p1, p2 = nodes[rows[:, 3]], nodes[rows[:, 4]]
    xa, xb = cells["center"][a], cells["center"][b]
    ra, rb = cells["radius"][a], cells["radius"][b]
    distance = np.linalg.norm(xb - xa, axis=1)
    edges["p1"], edges["p2"], edges["length"], edges["thickness"] = p1, p2, np.linalg.norm(p2 - p1, axis=1), thickness
    edges["normal"] = (xb - xa) / distance[:, None]  # (F7)
    edges["overlap"] = ra + rb - distance  # (F8)
    boundary = np.array(bnd, BOUNDARY_DTYPE) if bnd else np.zeros(0, BOUNDARY_DTYPE)
    return cells, nodes, np.concatenate(node_cell), triangles, edges, boundary
