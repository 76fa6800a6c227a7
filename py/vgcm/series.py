# SPDX-License-Identifier: GPL-2.0-or-later
"""The VTK time series of a run: a frame of the scene every `every` samples of the curves, for ParaView.

    s = vgcm.series.Series("out", "uniaxial", every=200)
    res = vgcm.protocols.compression(scene, observers=[s])     # frames while the loading runs
    s.pvd                                                      # out/uniaxial.pvd: open it in ParaView

A `Series` is an observer of the loading's `vgcm.loading.Sampler`: it sees each row of the curves
(`sample`) and the end of the loading (`finish`).  Each frame is four VTK XML unstructured grids
(`vgcm.outputs.write_vtu`: VTK's writer, binary, zlib-compressed, 32-bit floats) in OUT/<name>_series/, and
OUT/<name>.pvd lists them with the loading step as the time (`vgcm.outputs.write_pvd`):

    cells      the Laguerre cells as polygons (VTK_POLYGON) at the current node positions; point data
               displacement (from the assembly's reference configuration) [m], velocity [m/s]; cell data
               cell (index), flexible (0/1)
    triangles  the inner triangles (VTK_TRIANGLE) on the same points, with the same point data; cell data
               cell (owning cell), stress (symmetric tensor xx, yy, zz, xy, yz, xz, plane stress, global frame,
               tension > 0) [Pa], von_mises [Pa] (rigid cells: 0)
    points     the contact points (VTK_VERTEX); point data damage, broken (0/1), crack_type (0 none,
               1 tensile, 2 shear), cohesive (0/1), fn (normal force, compression > 0) [N], fs (shear force) [N]
    cracks     the cracks so far where they opened (VTK_VERTEX); point data step (loading step of the break),
               crack_type, strain (the curves' strain at that step, interpolated)

Every file has the frame's field data: step, strain and load (the row's, Sampler.strain_key and key),
cracks_tensile, cracks_shear.  Frames follow the curves that are kept: a control that rewinds the scene
(O.loadTmp: 'adaptive', 'bracket') makes rows that the final curves drop, and `finish` deletes their
frames, so the series is the history of the final curves (frame k at row k x every); it adds a last
frame of the final state when the last row has none.  The series only reads the scene."""

import os
import re

import numpy as np

from .loading import Observer

#: the datasets of a frame, in the order of the .pvd's parts
PARTS = ("cells", "triangles", "points", "cracks")


def von_mises(stress):
    """Plane-stress von Mises stress of (n, 3) stresses (sxx, syy, sxy): sqrt(sxx^2 - sxx syy + syy^2 + 3 sxy^2)."""
    sxx, syy, sxy = np.asarray(stress, float).T
    return np.sqrt(sxx * sxx - sxx * syy + syy * syy + 3 * sxy * sxy)


def frame_data(scene, strain_at=None):
    """The datasets of a frame of `scene` now: {part: (points, cells, point_data, cell_data)} (the arguments of
    vgcm.outputs.write_vtu).  strain_at: None (the cracks' strain is 0, their step the iteration), or a
    `StrainAt` (the curves' strain at a loading step; its `start`, the loading's first iteration, is where the
    cracks' steps count from)."""
    asm = scene.assembly
    cells = asm.cells
    xy = scene.node_positions()
    nodes = {"displacement": xy - asm.nodes, "velocity": scene.node_velocities(xy)}
    polygons = [np.arange(f, f + k) for f, k in zip(cells["first_node"], cells["n_vertices"])]
    flexible = np.asarray(scene.flexible, np.uint8)
    stress = scene.triangle_stress()
    owner = asm.node_cell[asm.triangles[:, 0]]
    tensor = np.column_stack(
        [stress[:, 0], stress[:, 1], np.zeros(len(stress)), stress[:, 2], np.zeros(len(stress)), np.zeros(len(stress))]
    )
    cp = scene.contact_points()
    cr = scene.cracks()
    start = getattr(strain_at, "start", 0)
    steps = cr["iteration"] - start
    vertices = lambda n: np.arange(n).reshape(-1, 1)
    return {
        "cells": (
            xy,
            [("polygon", polygons)],
            nodes,
            {"cell": np.arange(len(cells), dtype=np.int32), "flexible": flexible},
        ),
        "triangles": (
            xy,
            [("triangle", asm.triangles)],
            nodes,
            {"cell": owner.astype(np.int32), "stress": tensor, "von_mises": von_mises(stress)},
        ),
        "points": (
            cp["pos"],
            [("vertex", vertices(len(cp["pos"])))],
            {
                "damage": cp["damage"],
                "broken": cp["broken"].astype(np.uint8),
                "crack_type": cp["crack_type"].astype(np.uint8),
                "cohesive": cp["cohesive"].astype(np.uint8),
                "fn": cp["fn"],
                "fs": cp["fs"],
            },
            {},
        ),
        "cracks": (
            cr["pos"],
            [("vertex", vertices(len(cr["pos"])))],
            {
                "step": steps.astype(np.int64),
                "crack_type": cr["crack_type"].astype(np.uint8),
                "strain": strain_at(steps) if strain_at is not None else np.zeros(len(steps)),
            },
            {},
        ),
    }


class StrainAt:
    """The strain of the curves at given loading steps (linear between rows; before the first row, 0 at step
    0 to the first row), with the loading's first iteration as `start`."""

    def __init__(self, sampler):
        self.start = sampler.start
        self.steps = np.array([0] + [r["step"] for r in sampler.rows], float)
        self.strain = np.array([0.0] + [r[sampler.strain_key] for r in sampler.rows], float)

    def __call__(self, steps):
        return np.interp(np.asarray(steps, float), self.steps, self.strain)


class Series(Observer):
    """The VTK time series of one loading run, a vgcm.loading.Observer (module docstring).

    folder, name   the files: folder/<name>.pvd and folder/<name>_series/<part>_<k>.vtu
    every          samples between two frames, >= 1 (frame k at row k x every, the first at row 0)
    frames         after `finish`: [(step, {part: path})] of the frames kept, in order
    write_time_s   wall time spent writing frames (data from the scene and files), discarded ones included"""

    def __init__(self, folder, name, every):
        if isinstance(every, bool) or not isinstance(every, int) or every < 1:
            raise ValueError(f"every must be an integer >= 1 (samples between two frames), got {every!r}")
        self.folder, self.name, self.every = folder, name, every
        self.dir = os.path.join(folder, name + "_series")
        self.pvd = os.path.join(folder, name + ".pvd")
        self.written, self.frames, self.count, self.write_time_s = [], [], 0, 0.0
        os.makedirs(self.dir, exist_ok=True)
        pattern = re.compile(rf"({'|'.join(PARTS)})_\d+\.vtu$")
        for f in os.listdir(self.dir):  # an earlier run's frames
            if pattern.match(f):
                os.remove(os.path.join(self.dir, f))

    def sample(self, sampler, row):
        """A new row of the curves: a frame at every `every`-th row."""
        if (len(sampler.rows) - 1) % self.every == 0:
            self._write(sampler, row, row["step"])

    def finish(self, sampler):
        """The loading has ended (the sampler's rows are the curves kept, the scene in its final state): delete
        the frames of dropped rows, add one of the final state if the last row has none, write the .pvd."""
        kept = {id(r) for r in sampler.rows}
        frames = []
        for row, step, paths in self.written:
            if id(row) in kept:
                frames.append((row, step, paths))
            else:
                for p in paths.values():
                    os.remove(p)
        step = sampler.O.iter - sampler.start
        if sampler.rows and (not frames or frames[-1][1] != step):  # the final state, with the last row's figures
            self._write(sampler, sampler.rows[-1], step)
            frames.append(self.written[-1])
        self.written = []
        self.frames = []
        for k, (_row, step, paths) in enumerate(frames):  # numbered 0, 1, ... (a name is freed before it is reused)
            new = {part: os.path.join(self.dir, f"{part}_{k:05d}.vtu") for part in paths}
            for part in paths:
                os.replace(paths[part], new[part])
            self.frames.append((step, new))
        from .outputs import write_pvd

        write_pvd(
            self.pvd,
            [(step, part, os.path.relpath(p, self.folder)) for step, paths in self.frames for part, p in paths.items()],
        )
        return self.pvd

    def _write(self, sampler, row, step):
        import time

        from .outputs import write_vtu

        t0 = time.time()
        cracks = sampler.scene.law.crackCounts()
        field = {
            "step": int(step),
            "strain": float(row[sampler.strain_key]),
            "load": float(row[sampler.key]),
            "cracks_tensile": int(cracks[0]),
            "cracks_shear": int(cracks[1]),
        }
        paths = {}
        for part, (pts, cells, pdata, cdata) in frame_data(sampler.scene, StrainAt(sampler)).items():
            paths[part] = write_vtu(
                os.path.join(self.dir, f"{part}_{self.count:05d}.vtu"), pts, cells, pdata, cdata, field, float32=True
            )
        self.count += 1
        self.written.append((row, step, paths))
        self.write_time_s += time.time() - t0
