# SPDX-License-Identifier: GPL-2.0-or-later
"""The flat-array reference kernel of the benchmarks (bench/ref/kernel.cpp) runs the plugin's own
math headers (pkg/vgcm) on flat arrays: the same node positions and stresses, bit for bit, after a
loaded, cracking stretch of steps, and the same diagnostics the step computes for its stability guard
and unbalanced force (so its timing compares like with like)."""

import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import pytest

import vgcm
from vgcm.boundary import BOTTOM, LEFT, RIGHT, TOP, Faces

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "bench", "ref"))
from export_flat import compile_kernel, export, node_positions, read_diag  # noqa: E402


@pytest.mark.skipif(shutil.which("g++") is None, reason="needs g++ to build the reference kernel")
def test_reference_kernel_is_bit_identical_to_yade():
    from yade import O

    tmp = tempfile.mkdtemp()
    exe = os.path.join(tmp, "kernel")
    compile_kernel(exe)
    asm = vgcm.generate(width=0.02, height=0.04, seed=3)
    mat = vgcm.material()
    scene = vgcm.build(asm, mat, model="flexible")
    f = Faces(asm, mat.thickness)
    f.prescribe(BOTTOM, "y", 0.0)
    f.prescribe(TOP, "y", -1e-6)  # fast: points break during the compared steps
    f.set_pressure({LEFT: 1e6, RIGHT: 1e6})
    O.run(1500, True)
    path = os.path.join(tmp, "scene.bin")
    export(path)
    x0 = node_positions()
    subprocess.run([exe, path, "300", "1"], check=True, capture_output=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    law, integ = scene.law, scene.integrator
    cracks0, work0 = sum(law.crackCounts()), integ.dampingWork
    O.run(300, True)
    assert sum(law.crackCounts()) > cracks0  # the compared steps include breaking points
    x = node_positions()
    xk = np.fromfile(path + ".out", dtype=np.float64).reshape(-1, 2)
    assert np.abs(x - x0).max() > 1e-5  # and real motion
    np.testing.assert_array_equal(xk, x)
    # the diagnostics of the last step: the same sums of the same terms in the same order
    diag = read_diag(path)
    for k in ("kinetic", "elastic", "unbalanced"):
        assert getattr(integ, k) > 0
        assert diag[k] == getattr(integ, k), k
    np.testing.assert_allclose(diag["springs"], law.elasticEnergy(), rtol=1e-12)  # summed in another order
    np.testing.assert_allclose(diag["dampingWork"], integ.dampingWork - work0, rtol=1e-9)
    assert diag["dampingWork"] < 0
    stress = np.fromfile(path + ".stress", dtype=np.float64).reshape(-1, 3)
    np.testing.assert_array_equal(stress, np.array([s for b in O.bodies for s in b.shape.stress]))
