# SPDX-License-Identifier: GPL-2.0-or-later
"""A mixed scene: flexible cells in a central band, rigid cells elsewhere, loaded by the library's uniaxial
procedure (vgcm.protocols.compression) on an engine list written here.

    build/bin/yade -n -x examples/mixed_band.py [band=0.5]

Rigid cells are one rigid body each (3 DOF); flexible cells carry their inner mesh of constant-strain
triangles.  Every contact uses the flexible Table-1 set (K_n = 211.56e8 kPa/m), rigid ones included.
`vgcm.protocols.compression` adds its own PyRunner (the sampler) after these engines and moves the top
face; it needs the engine labels used here (vgcm.scene.LABELS).

Reference output (defaults, seed 1):
    RESULT cells=102 flexible=52 steps=8083 E=3.5900e+10 nu=0.2095 sigma_c=1.5327e+08

Models: N. Monteiro Azevedo, M. L. Braga Farinha, M. Candeias, "VGCM2D-Flexible: a generalized particle
contact model for rock fracture taking into account particle deformability" (LNEC); N. Monteiro Azevedo,
M. Candeias, F. Gouveia, "A rigid particle model for rock fracture following the Voronoi tessellation of
the grain structure: formulation and validation", Rock Mechanics and Rock Engineering 48(2), 535-557 (2015)."""

import numpy as np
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

import vgcm
from vgcm import protocols
from vgcm.loading import Loading
from vgcm.scene import cell_body

utils.readParamsFromTable(band=0.5, seed=1, noTableOk=True)
from yade.params import table as p  # noqa: E402

O = Omega()
asm = vgcm.generate(width=0.02, height=0.04, seed=p.seed)
mat = vgcm.material()  # the flexible Table-1 set, for every contact
y = asm.cells["centroid"][:, 1]
flexible = np.abs(y - 0.5 * (y.min() + y.max())) <= 0.5 * p.band * (asm.outline[:, 1].max() - asm.outline[:, 1].min())
O.resetThisScene()
O.materials.append(mat)
O.bodies.append([cell_body(asm, c, mat, flexible=bool(flexible[c])) for c in range(len(asm.cells))])

O.engines = [
    ForceResetter(),
    VgcmCollider([Bo1_VgcmCell_Aabb()], margin=0.02 * float(asm.cells["radius"].min()), label="vgcmCollider"),
    InteractionLoop(
        [Ig2_VgcmCell_VgcmCell_VgcmGeom(points=3, circleWidth=2.0)],
        [Ip2_VgcmMat_VgcmMat_VgcmPhys()],
        [Law2_VgcmGeom_VgcmPhys_CohesiveFrictional(label="vgcmLaw")],
        label="vgcmLoop",
    ),
    VgcmIntegrator(damping=0.7, massScaling=True, label="vgcmIntegrator"),
]
for a, b in zip(asm.edges["a"], asm.edges["b"]):
    utils.createInteraction(int(a), int(b))
O.dt = 1.0
O.engines[-1].refreshMasses()

scene = vgcm.Scene(asm, mat, "flexible", 3, flexible)
r = protocols.compression(scene, load=Loading(rate=3.90625e-8, ramp_steps=200, sample_every=5, progress=0))
# the default control is adaptive (fast pass, rewind, hold, slow pass): the Result seeks the peak after its
# rewind, and E and nu are the secants to the probe's state at rest (docs/lab-tests.md, loading control)
E, nu = r.moduli()
print(
    f"RESULT cells={len(asm.cells)} flexible={int(flexible.sum())} steps={r.steps} E={E:.4e} nu={nu:.4f} "
    f"sigma_c={r.peak()[0]:.4e}"
)
