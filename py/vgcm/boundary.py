# SPDX-License-Identifier: GPL-2.0-or-later
"""Boundary conditions of the lab tests (formulation §8): the faces of a
specimen, and the loading platens of the Brazilian test.

`Faces` turns the outline edges of an `Assembly` (`Assembly.boundary`,
rectangle sides 0 bottom, 1 right, 2 top, 3 left) into YADE boundary
conditions, for flexible and rigid cells alike:

* prescribed velocity of a face (`prescribe`): flexible cells — the
  face's nodes get that velocity component blocked (`VgcmCell.nodeBlocked`,
  `VgcmCell.nodeVel`); rigid cells — the body's translation along the axis
  and its rotation are blocked (a smooth rigid platen), the other
  translation stays free;
* edge pressure (`set_pressure`): flexible cells — p t L/2 on both nodes of
  each face edge, along the inward normal of the *current* edge
  (`VgcmCell.nodeExtForce`); rigid cells — the equivalent resultant force
  and moment about the body centre, as YADE permanent forces;
* measurements: the reaction of a face (sum of the node forces of its
  constrained nodes, or of the forces on its rigid cells), the mean
  coordinate of its vertices, its current length.

`specimen_faces` holds the bottom face of a rectangular specimen as the
compression and tension tests do; `add_platens` adds the two rigid platens of
the Brazilian test to a disc (with their contact width, friction and law).

Body id = cell index (as `vgcm.build` makes them)."""

import numpy as np

from . import parameters
from .scene import vertices_xy

BOTTOM, RIGHT, TOP, LEFT = 0, 1, 2, 3
AXES = {"x": 0, "y": 1}


class Faces:
    """Faces of the built scene of `asm`; `thickness` [m] converts pressure to force."""

    def __init__(self, asm, thickness):
        from yade.wrapper import Omega

        self.O = Omega()
        self.thickness = float(thickness)
        b = asm.boundary
        first = asm.cells["first_node"]
        self.sides = sorted(set(int(s) for s in b["side"]))
        # per side: edges as (body id, local vertex k1, local vertex k2)
        self.edges = {}
        for s in self.sides:
            e = b[b["side"] == s]
            self.edges[s] = [
                (int(c), int(n1 - first[c]), int(n2 - first[c])) for c, (n1, n2) in zip(e["cell"], e["nodes"])
            ]
        self.vertices = {s: sorted({(c, k) for c, k1, k2 in self.edges[s] for k in (k1, k2)}) for s in self.sides}
        self.pressure = {}
        self._pressed = set()
        self.prescribed = {}

    def _body(self, c):
        return self.O.bodies[c]

    # geometry -----------------------------------------------------------------
    def positions(self, side):
        """(n, 2) current positions of the vertices of a face (in the order of `vertices[side]`)."""
        out = []
        for c, ks in _grouped(self.vertices[side]):  # one read of a cell's nodes for all its face vertices
            out.extend(vertices_xy(self._body(c), ks))
        return np.array(out)

    def mean(self, side, axis):
        """Mean coordinate (axis 'x' or 'y') of the vertices of a face [m]."""
        return float(self.positions(side)[:, AXES[axis]].mean())

    # prescribed velocity ------------------------------------------------------
    def prescribe(self, side, axis, velocity, vertices=None):
        """Hold the velocity component `axis` of face `side` at `velocity` [m/s].

        vertices: optional subset [(body, k)] of the face (default: all of it)."""
        a = AXES[axis]
        todo = self.vertices[side] if vertices is None else vertices
        self.prescribed.setdefault(side, set()).update(todo)
        for c, ks in _grouped(todo):
            b = self._body(c)
            sh = b.shape
            if sh.flexible:
                nn = len(sh.nodes)
                blocked = list(sh.nodeBlocked) or [0] * nn
                vel = list(sh.nodeVel)
                for k in ks:
                    blocked[k] |= 1 << a
                    v = vel[k]
                    vel[k] = (velocity, v[1]) if a == 0 else (v[0], velocity)
                sh.nodeBlocked = blocked
                sh.nodeVel = vel
            else:
                st = b.state
                st.blockedDOFs = "".join(sorted(set(st.blockedDOFs) | {axis, "Z"}))
                v = st.vel
                v[a] = velocity
                st.vel = v
                st.angVel = (0, 0, 0)

    def reaction(self, side):
        """Force (2,) that the specimen exerts on the constrained part of a face [N]
        (compression pushes the top face up: positive y at the top, negative at the bottom)."""
        f = np.zeros(2)
        held = self.prescribed.get(side, set())
        for c, ks in _grouped(sorted(held)):
            b = self._body(c)
            sh = b.shape
            if sh.flexible:
                nf = sh.nodeForce
                for k in ks:
                    f += (nf[k][0], nf[k][1])
            else:
                g = self.O.forces.f(c)
                f += (g[0], g[1])
        return f

    def length(self, side):
        """Current length of a face: the summed lengths of its edges [m]."""
        total = 0.0
        for p1, p2 in self._edge_points(side):
            total += float(np.hypot(*(p2 - p1)))
        return total

    def _edge_points(self, side):
        for c, k1, k2 in self.edges[side]:
            p1, p2 = vertices_xy(self._body(c), (k1, k2))
            yield p1, p2

    # pressure -----------------------------------------------------------------
    def set_pressure(self, pressures):
        """Apply {side: p [Pa]} as edge pressure on the current geometry (compression > 0);
        sides left out carry none.  Call it again to follow the deformation."""
        self.pressure = {int(s): float(p) for s, p in pressures.items()}
        flex, rigid = {}, {}
        for s, pressure in self.pressure.items():
            for (c, k1, k2), (p1, p2) in zip(self.edges[s], self._edge_points(s)):
                chord = p2 - p1
                f = (
                    pressure * self.thickness * np.array((-chord[1], chord[0]))
                )  # p t L along the inward normal (CCW outline)
                b = self._body(c)
                if b.shape.flexible:
                    nf = flex.setdefault(c, np.zeros((len(b.shape.nodes), 2)))
                    nf[k1] += 0.5 * f
                    nf[k2] += 0.5 * f
                else:
                    F, T = rigid.setdefault(c, [np.zeros(2), 0.0])
                    r = 0.5 * (p1 + p2) - np.array(b.state.pos)[:2]
                    rigid[c] = [F + f, T + r[0] * f[1] - r[1] * f[0]]
        for c in self._pressed - set(flex) - set(rigid):  # faces released since the last call
            b = self._body(c)
            if b.shape.flexible:
                b.shape.nodeExtForce = []
            else:
                self.O.forces.setPermF(c, (0, 0, 0))
                self.O.forces.setPermT(c, (0, 0, 0))
        for c, nf in flex.items():
            self._body(c).shape.nodeExtForce = [tuple(v) for v in nf]
        for c, (F, T) in rigid.items():
            self.O.forces.setPermF(c, (F[0], F[1], 0))
            self.O.forces.setPermT(c, (0, 0, T))
        self._pressed = set(flex) | set(rigid)

    def applied_force(self, side):
        """Resultant (2,) of the pressure now applied on a face [N]."""
        pressure = self.pressure.get(side, 0.0)
        f = np.zeros(2)
        for p1, p2 in self._edge_points(side):
            chord = p2 - p1
            f += pressure * self.thickness * np.array((-chord[1], chord[0]))
        return f


def _grouped(pairs):
    """[(c, k), ...] sorted by c -> [(c, [k, ...]), ...]"""
    out = []
    for c, k in pairs:
        if out and out[-1][0] == c:
            out[-1][1].append(k)
        else:
            out.append((c, [k]))
    return out


def specimen_faces(scene):
    """The faces of the rectangular specimen of `scene` with the bottom held: y on the whole face, x at
    one vertex (`bottom_anchor`)."""
    faces = Faces(scene.assembly, scene.material.thickness)
    faces.prescribe(BOTTOM, "y", 0.0)
    faces.prescribe(BOTTOM, "x", 0.0, vertices=bottom_anchor(faces))
    return faces


def bottom_anchor(faces):
    """The bottom vertex nearest the bottom face's middle: its x is held to remove the rigid drift."""
    pos = faces.positions(BOTTOM)
    mid = 0.5 * (pos[:, 0].min() + pos[:, 0].max())
    return [faces.vertices[BOTTOM][int(np.argmin(abs(pos[:, 0] - mid)))]]


def add_platens(scene, radius_factor=1e4, width=None, friction=None, law=None):
    """Two rigid loading platens on the disc of `scene` (Brazilian test, formulation §8), appended
    after its cells: returns (top id, bottom id), also kept as `scene.platens`.

    A platen is a non-dynamic rigid VgcmCell (`VgcmCell.platen` = True) whose generating circle has
    radius R_p = radius_factor x D: platen-cell contacts are then one-point (PCM) circle contacts,
    created as the disc flattens (by VgcmCollider: the scene must be built with new_contacts=True).
    Over a contact zone of half-width a the platen departs from a plane by a^2/(2 R_p) (1.6e-8 m at
    a = 5 mm for the default D = 80 mm).  Each platen starts touching the outermost circle (zero overlap).

    width     the width of a platen contact as a multiple of the disc cell's radius, > 0; None: the default
              of Ig2_VgcmCell_VgcmCell_VgcmGeom.platenWidth (2: the cell's diameter, as any circle contact);
              sets its stiffness k_n = K_n x width x t (the script parameter platen_width)
    friction  the friction coefficient of the platen contacts, >= 0; None (default): the material's
              mu_c (Ip2_VgcmMat_VgcmMat_VgcmPhys.platenFriction = -1); the script parameter platen_friction
    law       the law of the platen contacts: 'frictional' (cohesionless, friction only) or 'material' (bonded
              when they form, the material's own law: tensile strength, cohesion, friction, the bilinear
              softening; friction must then be None); None: the default of
              Ip2_VgcmMat_VgcmMat_VgcmPhys.platenLaw ('material'); the script parameter platen_law"""
    from yade.wrapper import Body, Omega, State, VgcmCell

    if not radius_factor >= 100:
        raise ValueError(f"radius_factor must be >= 100 (a flat platen), got {radius_factor!r}")
    width = float(parameters.check("platen_width", parameters.default("platen_width") if width is None else width))
    friction = parameters.check("platen_friction", friction)
    law = check_platen_law(
        parameters.check("platen_law", parameters.default("platen_law") if law is None else law), friction
    )
    if scene.collider is None:
        raise ValueError(
            "add_platens: the scene was built with new_contacts=False: the platens touch the disc through new "
            "(circle) contacts only, which VgcmCollider finds"
        )
    loop = scene.loop
    ig2 = [f for f in loop.geomDispatcher.functors if f.__class__.__name__ == "Ig2_VgcmCell_VgcmCell_VgcmGeom"]
    ip2 = [f for f in loop.physDispatcher.functors if f.__class__.__name__ == "Ip2_VgcmMat_VgcmMat_VgcmPhys"]
    if len(ig2) != 1 or len(ip2) != 1:
        raise ValueError(
            "add_platens: the scene's InteractionLoop must hold one Ig2_VgcmCell_VgcmCell_VgcmGeom and one "
            "Ip2_VgcmMat_VgcmMat_VgcmPhys (as vgcm.build makes it)"
        )
    O = Omega()
    asm = scene.assembly
    n = len(asm.cells)
    if len(O.bodies) != n:
        raise ValueError("add_platens: call it right after vgcm.build (the scene must hold the cells only)")
    c, r = asm.cells["center"], asm.cells["radius"]
    lo, hi = asm.outline.min(axis=0), asm.outline.max(axis=0)
    diameter = float(hi[1] - lo[1])
    rp = radius_factor * diameter
    half = 0.6 * float(hi[0] - lo[0])
    ids = []
    for sign, y in ((1, float((c[:, 1] + r).max())), (-1, float((c[:, 1] - r).min()))):
        b = Body()
        b.shape = VgcmCell(
            radius=rp,
            flexible=False,
            platen=True,
            vertices=[
                (-half, -sign * rp),
                (half, -sign * rp),
                (half, -sign * (rp - 0.05 * diameter)),
                (-half, -sign * (rp - 0.05 * diameter)),
            ][::sign],
        )
        b.material = scene.material
        b.state = State()
        b.state.pos = (0.5 * float(lo[0] + hi[0]), y + sign * rp, 0.0)
        b.state.mass = 1.0
        b.state.inertia = (1.0, 1.0, 1.0)
        b.state.blockedDOFs = "xyzXYZ"
        ids.append(O.bodies.append(b))
    ig2[0].platenWidth = width
    ip2[0].platenFriction = -1.0  # each assignment is checked against the other attribute: the law first
    ip2[0].platenLaw = law
    ip2[0].platenFriction = -1.0 if friction is None else friction
    scene.platens = tuple(ids)
    return scene.platens


def check_platen_law(law, friction):
    """The rule that ties the two platen parameters: ValueError if platen_law 'material' comes with a
    platen_friction (not None: the material's law has its own friction, mu_c); returns the law."""
    if law == "material" and friction is not None:
        raise ValueError(
            f"platen_friction must be None with platen_law='material' (the material's law has its own friction, "
            f"mu_c), got {friction!r}: platen_law='frictional' takes a platen friction"
        )
    return law
