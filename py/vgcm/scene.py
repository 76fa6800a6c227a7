# SPDX-License-Identifier: GPL-2.0-or-later
"""A VGCM2D scene in YADE from a `vgcm.Assembly` (formulation §1, §2).

    scene = vgcm.build(asm, vgcm.material(), model='flexible')   # resets YADE's current scene
    vgcm.run(1000)                       # O.run(1000, True) that never loses an engine's error
    scene.integrator.unbalanced, scene.law.crackCounts()

`build` returns a `Scene`: the assembly, material and model it was built from,
and the VGCM engines, looked up in O.engines by their labels at each access
(so they stay valid after O.loadTmp).  `cell_body` makes one YADE body for
cell c: flexible (a VgcmCell owning its nodes: the vertices, then the inner
node) or rigid (the body's state is the cell; no node data)."""

import os
import warnings

import numpy as np

from . import parameters
from .geometry import polygon_moments

# libgomp's wait policy, read once when YADE loads it (build/bin/yade and tools/yade-batch set it)
WAIT_POLICY_HINT = (
    "OMP_WAIT_POLICY is not set: with more than one thread, libgomp's threads spin between "
    "YADE's parallel loops and take the first chunk of the InteractionLoop at random, so the "
    "contacts and the cells of a step run on different cores and the step is slower "
    "(docs/design.md, the OpenMP wait policy). Start yade through build/bin/yade or export "
    "OMP_WAIT_POLICY=passive before starting it."
)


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
        nodes = [tuple(map(float, p)) for p in asm.nodes[first : first + nv + 1]]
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
        area, _, polar = polygon_moments(local)
        rho_t = material.density * material.thickness
        b.state.mass = rho_t * area
        b.state.inertia = (1.0, 1.0, rho_t * polar)
        b.state.blockedDOFs = "zXY"
    shape.check()
    return b


MODELS = {  # model -> (flexible cells, Lobatto points forced)
    "flexible": (True, None),
    "rigid": (False, None),
    "pcm-flexible": (True, 1),
    "pcm-rigid": (False, 1),
}
assert tuple(MODELS) == parameters.MODELS

#: crack type codes of `Scene.contact_points` (0: not cracked)
CRACK_TYPES = {1: "tensile", 2: "shear"}

#: labels of the VGCM engines in O.engines (the law: in the InteractionLoop's law dispatcher)
LABELS = {"law": "vgcmLaw", "integrator": "vgcmIntegrator", "collider": "vgcmCollider", "loop": "vgcmLoop"}


class Scene:
    """The YADE scene `build` made, and what it was made from.

    assembly        the vgcm.Assembly; body id = cell index
    material        the VgcmMat of every cell
    model, points   the model and the Lobatto points per edge used (PCM models: 1)
    flexible        per-cell booleans: True where the cell is flexible
    flexible_cells  how many cells are flexible
    platens         (top id, bottom id) once `vgcm.boundary.add_platens` added them, else None

    law, integrator, collider, loop: the engines, looked up by label in the current O.engines at
    each access (valid after O.loadTmp); collider is None when built with new_contacts=False."""

    def __init__(self, assembly, material, model, points, flexible):
        self.assembly, self.material, self.model, self.points = assembly, material, model, points
        self.flexible = flexible
        self.flexible_cells = int(np.count_nonzero(flexible))
        self.platens = None

    def __repr__(self):
        return (
            f"<vgcm.Scene {self.model}, {self.points} point(s) per edge: {len(self.assembly.cells)} cells, "
            f"{self.flexible_cells} flexible>"
        )

    @staticmethod
    def _engine(label):
        from yade.wrapper import Omega

        return next((e for e in Omega().engines if e.label == label), None)

    @property
    def loop(self):
        return self._engine(LABELS["loop"])

    @property
    def integrator(self):
        return self._engine(LABELS["integrator"])

    @property
    def collider(self):
        return self._engine(LABELS["collider"])

    @property
    def law(self):
        loop = self.loop
        return next((f for f in loop.lawDispatcher.functors if f.label == LABELS["law"]), None) if loop else None

    # the state of the cells and contacts now --------------------------------------
    def node_positions(self):
        """(Nn, 2) current positions of the assembly's nodes (rigid cells: their vertices moved
        with the body, and the body centre for the inner node)."""
        from yade.wrapper import Omega

        O, asm = Omega(), self.assembly
        out = asm.nodes.copy()
        for c in range(len(asm.cells)):
            f, k = asm.cells["first_node"][c], asm.cells["n_vertices"][c]
            b = O.bodies[c]
            if b.shape.flexible:
                out[f : f + k + 1] = [(p[0], p[1]) for p in b.shape.nodes]
            else:
                out[f : f + k] = vertices_xy(b, range(k))
                out[f + k] = (b.state.pos[0], b.state.pos[1])
        return out

    def node_velocities(self, positions=None):
        """(Nn, 2) current velocities of the assembly's nodes [m/s] (flexible cells: VgcmCell.nodeVel, the last
        half step's; rigid cells: the body's v + omega x r at each vertex, and v at the inner node).
        positions: node_positions() if the caller has them (rigid cells need them)."""
        from yade.wrapper import Omega

        O, asm = Omega(), self.assembly
        out = np.zeros_like(asm.nodes)
        xy = None if self.flexible.all() else (positions if positions is not None else self.node_positions())
        for c in range(len(asm.cells)):
            f, k = asm.cells["first_node"][c], asm.cells["n_vertices"][c]
            b = O.bodies[c]
            if b.shape.flexible:
                out[f : f + k + 1] = [(v[0], v[1]) for v in b.shape.nodeVel]
            else:
                v, w = b.state.vel, b.state.angVel[2]
                r = xy[f : f + k + 1] - (b.state.pos[0], b.state.pos[1])
                out[f : f + k + 1] = np.column_stack([v[0] - w * r[:, 1], v[1] + w * r[:, 0]])
        return out

    def triangle_stress(self):
        """(Nt, 3) stress (sxx, syy, sxy) of each triangle of the assembly now, in the global frame, tension > 0
        [Pa] (VgcmCell.stress rotated back from the co-rotated frames, vgcm.macro.rotate_stress); rigid cells: 0."""
        from yade.wrapper import Omega

        from .macro import rotate_stress

        O, cells = Omega(), self.assembly.cells
        stress = np.zeros((len(self.assembly.triangles), 3))
        for c in range(len(cells)):
            sh = O.bodies[c].shape
            if sh.flexible and len(sh.stress):
                f0 = cells["first_triangle"][c]
                for i, (s, a) in enumerate(zip(sh.stress, sh.triangleAngle)):
                    stress[f0 + i] = rotate_stress(tuple(s), a)
        return stress

    def contact_points(self):
        """The contact points now: dict of arrays pos (n, 2), damage (D_c in [0, 1]; 1 once broken),
        crack_type (CRACK_TYPES code, 0 none), cohesive (1 for a point of a cohesive contact), broken
        (1 once the point is a crack), fn (normal force F^N, compression > 0 [N]) and fs (shear force F^S
        along the contact's tangent [N]) of the last step."""
        from yade.wrapper import Omega

        code = {name: c for c, name in CRACK_TYPES.items()}
        types = {}
        for c in self.law.cracks:
            types[(c["id1"], c["id2"], c["point"])] = code["tensile"] if c["type"] == "tensile" else code["shear"]
        pos, dmg, typ, coh, brk, fn, fs = [], [], [], [], [], [], []
        for I in Omega().interactions:
            g, ph = I.geom, I.phys
            if not hasattr(ph, "broken"):
                continue
            bil = len(ph.dn) > 0
            broken, pfn, pfs = ph.broken, ph.fn, ph.fs
            for j, x in enumerate(g.points):
                pos.append((x[0], x[1]))
                dmg.append(min(1.0, ph.dn[j] + ph.ds[j]) if bil and not broken[j] else float(broken[j]))
                typ.append(types.get((I.id1, I.id2, j), 0))
                coh.append(int(ph.cohesive))
                brk.append(int(broken[j]))
                fn.append(pfn[j])
                fs.append(pfs[j])
        return {
            "pos": np.array(pos).reshape(-1, 2),
            "damage": np.array(dmg),
            "crack_type": np.array(typ, int),
            "cohesive": np.array(coh, int),
            "broken": np.array(brk, int),
            "fn": np.array(fn, float),
            "fs": np.array(fs, float),
        }

    def cracks(self):
        """The cracks so far (Law2_VgcmGeom_VgcmPhys_CohesiveFrictional.cracks): dict of arrays pos (n, 2) where the
        point broke, iteration (O.iter then) and crack_type (CRACK_TYPES code)."""
        code = {name: c for c, name in CRACK_TYPES.items()}
        recs = self.law.cracks
        return {
            "pos": np.array([(c["pos"][0], c["pos"][1]) for c in recs], float).reshape(-1, 2),
            "iteration": np.array([c["iter"] for c in recs], np.int64),
            "crack_type": np.array([code["tensile"] if c["type"] == "tensile" else code["shear"] for c in recs], int),
        }


def vertices_xy(body, ks):
    """Current positions [(2,), ...] of the vertices ks of a cell body: its nodes (flexible), or the
    body-frame vertices moved with the body (rigid)."""
    sh = body.shape
    if sh.flexible:
        nodes = sh.nodes  # one conversion of the node list
        return [np.array((nodes[k][0], nodes[k][1])) for k in ks]
    from yade import Vector3

    vs, st = sh.vertices, body.state
    pos, ori = st.pos, st.ori
    out = []
    for k in ks:
        x = pos + ori * Vector3(vs[k][0], vs[k][1], 0)
        out.append(np.array((x[0], x[1])))
    return out


def build(
    asm,
    material=None,
    model="flexible",
    points=None,
    threads=None,
    damping=None,
    mass_scaling=None,
    new_contacts=True,
    flexible=None,
    circle_width=None,
):
    """Turn an Assembly into a running YADE scene (the current scene is reset); returns its `Scene`.

    asm           a vgcm.Assembly (vgcm.generate)
    material      a VgcmMat (vgcm.material); default: the flexible-brittle set of Table 1
    model         'flexible' | 'rigid' | 'pcm-flexible' | 'pcm-rigid' (formulation §1)
    points        Lobatto points per Laguerre edge: 1, 2, 3 or 5 (PCM models: 1); None: the plugin's default
                  (Ig2_VgcmCell_VgcmCell_VgcmGeom.points, 3)
    threads       OpenMP threads; None (default): the count yade runs with (O.numThreads, yade -j N); a
                  different count is refused
    damping       local non-viscous damping alpha (F3), in [0, 1); None: VgcmIntegrator.damping's default (0.7)
    mass_scaling  None: VgcmIntegrator.massScaling's default (True); True: Gershgorin mass scaling and O.dt = 1 (quasi-static); False: real masses and
                  O.dt = 0.72 x the critical step (0.9 x VgcmIntegrator.dtSafety)
    new_contacts  detect contacts between cells that were not Laguerre neighbours (VgcmCollider, margin
                  2 % of the smallest radius); False runs no collider at all
    flexible      optional per-cell booleans: a mixed scene (flexible where True, rigid elsewhere);
                  default: all cells as the model says
    circle_width  width of a circle contact (cells that were not Laguerre neighbours) as a multiple of the
                  smaller radius, > 0; None: Ig2_VgcmCell_VgcmCell_VgcmGeom.circleWidth's default (2: the smaller
                  diameter); a stiffness choice: k_n = K_n x width x thickness, the contact is cohesionless
    Body id = cell index.  Engines: ForceResetter, VgcmCollider (new_contacts), the InteractionLoop
    (Ig2_VgcmCell_VgcmCell_VgcmGeom, Ip2_VgcmMat_VgcmMat_VgcmPhys, Law2_VgcmGeom_VgcmPhys_CohesiveFrictional),
    VgcmIntegrator; the Laguerre contacts are created bonded."""
    from yade import utils
    from yade.wrapper import (
        Bo1_VgcmCell_Aabb,
        ForceResetter,
        Ig2_VgcmCell_VgcmCell_VgcmGeom,
        InteractionLoop,
        Ip2_VgcmMat_VgcmMat_VgcmPhys,
        Law2_VgcmGeom_VgcmPhys_CohesiveFrictional,
        Omega,
        VgcmCollider,
        VgcmIntegrator,
    )

    from .material import material as make_material

    model = parameters.check("model", model)
    model_flexible, forced = MODELS[model]
    mask = np.full(len(asm.cells), model_flexible) if flexible is None else np.asarray(flexible, bool)
    if mask.shape != (len(asm.cells),):
        raise ValueError(f"flexible must hold one boolean per cell ({len(asm.cells)}), got shape {mask.shape}")
    # a keyword left None takes the registry's default (for these, the plugin attribute's, vgcm.parameters)
    points, damping, mass_scaling, circle_width = (
        parameters.check(name, parameters.default(name) if value is None else value)
        for name, value in (
            ("points", points),
            ("damping", damping),
            ("mass_scaling", mass_scaling),
            ("circle_width", circle_width),
        )
    )
    if forced is not None and points not in (forced, parameters.default("points")):
        raise ValueError(f"points must be {forced} for model={model!r} (point contact), got {points!r}")
    points = forced or points
    parameters.check("new_contacts", new_contacts)
    O = Omega()
    threads = O.numThreads if threads is None else threads
    if threads != O.numThreads:
        raise ValueError(
            f"threads={threads!r} but yade runs {O.numThreads} OpenMP thread(s): start it as yade -j {threads}"
        )
    if threads > 1 and "OMP_WAIT_POLICY" not in os.environ:
        warnings.warn(WAIT_POLICY_HINT, RuntimeWarning, stacklevel=2)
    mat = material if material is not None else make_material()
    mat.validate()
    O.resetThisScene()
    O.materials.append(mat)
    O.bodies.append([cell_body(asm, c, mat, flexible=bool(mask[c])) for c in range(len(asm.cells))])
    law = Law2_VgcmGeom_VgcmPhys_CohesiveFrictional(label=LABELS["law"])
    loop = InteractionLoop(
        [Ig2_VgcmCell_VgcmCell_VgcmGeom(points=points, circleWidth=float(circle_width))],
        [Ip2_VgcmMat_VgcmMat_VgcmPhys()],
        [law],
        label=LABELS["loop"],
    )
    integrator = VgcmIntegrator(damping=damping, massScaling=mass_scaling, label=LABELS["integrator"])
    engines = [ForceResetter()]
    if new_contacts:
        # boxes enlarged by a margin; the sort runs only when a cell may have left its box
        engines.append(
            VgcmCollider(
                [Bo1_VgcmCell_Aabb()], margin=0.02 * float(asm.cells["radius"].min()), label=LABELS["collider"]
            )
        )
    O.engines = engines + [loop, integrator]
    for a, b in zip(asm.edges["a"], asm.edges["b"]):  # the Laguerre contacts, bonded
        utils.createInteraction(int(a), int(b))
    O.dt = 1.0 if mass_scaling else 1e-30
    integrator.refreshMasses()
    if not mass_scaling:  # margin below dtSafety: the contact geometry (shape functions) moves a little
        O.dt = 0.9 * integrator.dtSafety * integrator.criticalDt
        integrator.refreshMasses()
    return Scene(asm, mat, model, points, mask)


def run(steps, intended_stop=None):
    """O.run(steps, True) that never loses an engine's error: YADE's wait() returns without raising when the
    engine thread has already stopped on an exception before the wait begins (a run that fails in its first
    steps), so the error a VgcmIntegrator or VgcmCollider recorded (`lastError`) is raised here as RuntimeError.
    A run that stopped before `steps` without such an error raises too (a lost error of another engine: YADE's
    log has it, "Exception occured"), unless `intended_stop` (a callable) returns True: an engine that pauses O
    on purpose (the protocols' sampler, when a stop rule fires).  Returns the number of steps taken."""
    from yade.wrapper import Omega

    O = Omega()
    if not (isinstance(steps, int) and not isinstance(steps, bool) and steps >= 1):
        raise ValueError(f"steps must be an integer >= 1, got {steps!r}")
    guards = [e for e in O.engines if hasattr(e, "lastError")]  # VgcmIntegrator, VgcmCollider
    for e in guards:
        e.lastError = ""
    start = O.iter
    O.run(steps, True)
    done = O.iter - start
    err = next((e.lastError for e in guards if e.lastError), "")
    if err:
        raise RuntimeError(err)
    if done < steps and not (intended_stop and intended_stop()):
        raise RuntimeError(
            f"the run stopped after {done} of {steps} steps (iteration {O.iter}) without an error of "
            "the vgcm engines: another engine stopped it; YADE's log above names the cause"
        )
    return done
