# SPDX-License-Identifier: GPL-2.0-or-later
"""A Brazilian test of a flexible disc between two rigid platens, on an engine list written here.

    build/bin/yade -n -x examples/brazilian.py [diameter=0.03 platen_law='material' platen_friction=None]

vgcm.boundary.add_platens appends the two platens (rigid VgcmCells of a very large generating circle)
after the disc's cells; their contacts with the disc are one-point circle contacts with the material's own
law, bonded when they form (Ip2's platenLaw 'material'; 'frictional': cohesionless), which VgcmCollider
creates as the disc flattens, so the collider must be in the engine list.
vgcm.protocols.brazilian moves the top platen down at `rate` per step and records
sigma_t = 2P / (pi D t).

Reference output (defaults, seed 1):
    RESULT cells=90 steps=8413 sigma_t=1.0987e+07 cracks=184/5

Model: N. Monteiro Azevedo, M. L. Braga Farinha, M. Candeias, "VGCM2D-Flexible: a generalized particle
contact model for rock fracture taking into account particle deformability" (LNEC)."""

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
from vgcm.boundary import add_platens
from vgcm.loading import Loading
from vgcm.scene import cell_body

utils.readParamsFromTable(diameter=0.03, seed=1, platen_law="material", platen_friction=None, noTableOk=True)
from yade.params import table as p  # noqa: E402

O = Omega()
asm = vgcm.generate(shape="disc", diameter=p.diameter, seed=p.seed)
mat = vgcm.material()
O.resetThisScene()
O.materials.append(mat)
O.bodies.append([cell_body(asm, c, mat, flexible=True) for c in range(len(asm.cells))])

O.engines = [
    ForceResetter(),
    VgcmCollider([Bo1_VgcmCell_Aabb()], margin=0.02 * float(asm.cells["radius"].min()), label="vgcmCollider"),
    InteractionLoop(
        [Ig2_VgcmCell_VgcmCell_VgcmGeom(points=3, circleWidth=2.0)],  # platenWidth: the platen contacts' width
        [
            Ip2_VgcmMat_VgcmMat_VgcmPhys()
        ],  # platenLaw 'material' (bonded, the material's law) or 'frictional'; platenFriction
        [Law2_VgcmGeom_VgcmPhys_CohesiveFrictional(label="vgcmLaw")],
        label="vgcmLoop",
    ),
    VgcmIntegrator(damping=0.7, massScaling=True, label="vgcmIntegrator"),
]
for a, b in zip(asm.edges["a"], asm.edges["b"]):
    utils.createInteraction(int(a), int(b))
O.dt = 1.0
O.engines[-1].refreshMasses()

scene = vgcm.Scene(asm, mat, "flexible", 3, np.ones(len(asm.cells), bool))
add_platens(scene, friction=p.platen_friction, law=p.platen_law)  # sets the Ig2/Ip2 platen attributes above
r = protocols.brazilian(scene, Loading(rate=3.90625e-8, ramp_steps=200, sample_every=5, progress=0))
c = r.curves
# the default control is adaptive: the Result seeks the peak after its rewind (docs/lab-tests.md, loading control)
print(
    f"RESULT cells={len(asm.cells)} steps={r.steps} sigma_t={r.peak()[0]:.4e} "
    f"cracks={int(c['cracks_tensile'][-1])}/{int(c['cracks_shear'][-1])}"
)
