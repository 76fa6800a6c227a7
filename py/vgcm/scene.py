# SPDX-License-Identifier: GPL-2.0-or-later
"""Bodies of a VGCM2D scene from a `vgcm.Assembly` (formulation §1, §2).

`cell_body` makes one YADE body for cell c: flexible (a VgcmCell owning its
nodes: the vertices, then the inner node) or rigid (the body's state is the
cell; no node data).  Contacts and the full `vgcm.build` come with the
contact law (issue 3)."""
import numpy as np


def _polygon_moments(v):
    """Area, centroid and polar second moment about the origin of a CCW polygon."""
    x, y = v[:, 0], v[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cr = x * yn - xn * y
    a = 0.5 * cr.sum()
    cx, cy = ((x + xn) * cr).sum() / (6 * a), ((y + yn) * cr).sum() / (6 * a)
    jz = ((x * x + x * xn + xn * xn + y * y + y * yn + yn * yn) * cr).sum() / 12
    return a, np.array([cx, cy]), jz


def cell_body(asm, c, material, flexible=True, body_ids=None):
    """A YADE Body for cell c of assembly `asm` with VgcmMat `material`.

    body_ids maps cell index -> body id for the `neighbours` of the edges
    (default: the identity)."""
    from yade.wrapper import Body, State, VgcmCell
    cell = asm.cells[c]
    v = asm.cell_vertices(c)
    center = cell["center"]
    nv = len(v)
    first = cell["first_node"]
    neigh = []
    # the neighbour across edge k, from the edge tables
    owner = {}
    for side, other in (("a", "b"), ("b", "a")):
        m = asm.edges[side] == c
        for e in np.nonzero(m)[0]:
            k = asm.edges["tri_" + side][e] - cell["first_triangle"]
            owner[int(k)] = int(asm.edges[other][e])
    for k in range(nv):
        o = owner.get(k, -1)
        neigh.append(-1 if o < 0 else (o if body_ids is None else int(body_ids[o])))
    shape = VgcmCell(radius=float(cell["radius"]), flexible=bool(flexible), neighbours=neigh)
    b = Body()
    b.shape = shape
    b.material = material
    b.state = State()
    b.state.pos = (float(center[0]), float(center[1]), 0.0)
    if flexible:
        nodes = [tuple(map(float, p)) for p in asm.nodes[first:first + nv + 1]]
        shape.vertices = nodes[:nv]
        shape.refNodes = nodes
        shape.nodes = nodes
        shape.nodeVel = [(0.0, 0.0)] * (nv + 1)
        inner = np.array(nodes[nv])
        shape.centerOffset = tuple(map(float, center - inner))
        b.state.blockedDOFs = "zXYZ"
    else:
        local = v - center
        shape.vertices = [tuple(map(float, p)) for p in local]
        a, _, jz = _polygon_moments(local)
        rho_t = material.density * material.thickness
        b.state.mass = rho_t * a
        b.state.inertia = (1.0, 1.0, rho_t * jz)
        b.state.blockedDOFs = "zXY"
    shape.check()
    return b
