# SPDX-License-Identifier: GPL-2.0-or-later
"""A flexible uniaxial compression built step by step, the YADE way: bodies, engines, O.run().

    build/bin/yade -n -x examples/uniaxial_step_by_step.py
    build/bin/yade-batch examples/batch.txt examples/uniaxial_step_by_step.py      # a parameter table

The specimen, the material and the cell bodies come from vgcm; the engine list is written here, so
changing a functor or an attribute is an edit of one line (e.g. VgcmIntegrator's damping).  The top face
moves down at `rate` metres per step after a ramp over 1000 steps; a PyRunner records the axial stress
and strains every 20 steps.  Prints one line: cells, steps, E, nu and sigma_c (vgcm.macro, as the lab
tests compute them).

Reference output (defaults, seed 1, 102 cells; bit for bit on any host):
    RESULT cells=102 steps=12000 E=2.6398e+10 nu=0.2427 sigma_c=1.6214e+08
`scripts/uniaxial.py width=0.02 height=0.04 rate=3.90625e-8` gives 163.62 MPa: the same scene, but its
ramp accumulates the speed in steps of sample_every/ramp_steps, which differs from O.iter/1000 in the
last bit, and fracture amplifies that (0.9 % here: the scatter of a small specimen).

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
    PyRunner,
    VgcmCollider,
    VgcmIntegrator,
)

import vgcm
from vgcm import macro
from vgcm.boundary import BOTTOM, LEFT, RIGHT, TOP, specimen_faces
from vgcm.scene import cell_body

utils.readParamsFromTable(width=0.02, height=0.04, seed=1, rate=3.90625e-8, steps=12000, noTableOk=True)
from yade.params import table as p  # noqa: E402  (filled by the line above)

O = Omega()
asm = vgcm.generate(width=p.width, height=p.height, seed=p.seed)  # Laguerre cells with their meshes
mat = vgcm.material()  # Table 1: flexible cells, brittle law
O.resetThisScene()
O.materials.append(mat)
O.bodies.append([cell_body(asm, c, mat, flexible=True) for c in range(len(asm.cells))])  # body id = cell index

O.engines = [
    ForceResetter(),
    # contacts between cells that were not Laguerre neighbours (after fracture)
    VgcmCollider([Bo1_VgcmCell_Aabb()], margin=0.02 * float(asm.cells["radius"].min()), label="vgcmCollider"),
    InteractionLoop(
        [Ig2_VgcmCell_VgcmCell_VgcmGeom(points=3, circleWidth=2.0)],  # 3 Lobatto points per edge
        [Ip2_VgcmMat_VgcmMat_VgcmPhys()],
        [Law2_VgcmGeom_VgcmPhys_CohesiveFrictional(label="vgcmLaw")],  # Mohr-Coulomb with tension cut-off
        label="vgcmLoop",
    ),
    VgcmIntegrator(damping=0.7, massScaling=True, label="vgcmIntegrator"),  # local damping, Gershgorin masses
    PyRunner(iterPeriod=20, command="record()", label="recorder"),
]
for a, b in zip(asm.edges["a"], asm.edges["b"]):  # the Laguerre contacts, created bonded
    utils.createInteraction(int(a), int(b))
O.dt = 1.0  # mass scaling: a unit time step
O.engines[3].refreshMasses()

# the faces: bottom held (y everywhere, x at one vertex), top moved down
scene = vgcm.Scene(asm, mat, "flexible", 3, np.ones(len(asm.cells), bool))
faces = specimen_faces(scene)
faces.prescribe(TOP, "y", 0.0)
height0 = faces.mean(TOP, "y") - faces.mean(BOTTOM, "y")
width0 = faces.mean(RIGHT, "x") - faces.mean(LEFT, "x")
rows, velocity = [], [0.0]


def record():
    """Set the top face's velocity (the ramp; only when it changes: prescribing rewrites the face cells'
    node velocities) and record (eps_a, eps_l, sigma_a)."""
    v = -min(1.0, O.iter / 1000) * p.rate / O.dt
    if v != velocity[0]:
        faces.prescribe(TOP, "y", v)
        velocity[0] = v
    height = faces.mean(TOP, "y") - faces.mean(BOTTOM, "y")
    width = faces.mean(RIGHT, "x") - faces.mean(LEFT, "x")
    top, bottom = faces.reaction(TOP), faces.reaction(BOTTOM)
    rows.append(
        ((height0 - height) / height0, (width0 - width) / width0, 0.5 * (top[1] - bottom[1]) / (width * mat.thickness))
    )


O.run(p.steps, True)
eps_a, eps_l, sigma = (np.array(c) for c in zip(*rows))
E, nu = macro.elastic_moduli(eps_a, sigma, eps_l, lo=0.05, hi=0.25)
sc = macro.peak(eps_a, sigma)[0]
print(f"RESULT cells={len(asm.cells)} steps={O.iter} E={E:.4e} nu={nu:.4f} sigma_c={sc:.4e}")
