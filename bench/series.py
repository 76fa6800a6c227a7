# SPDX-License-Identifier: GPL-2.0-or-later
"""The writers of a VTK time-series frame compared on one state of a specimen (docs/lab-tests.md, VTK time series):

    build/bin/yade -n -x bench/series.py [steps=40000] [width=0.08 height=0.16] [rounds=3]

Runs the uniaxial test (Table-1 flexible-brittle set, seed 1, default rate) for `steps` loading steps, then
writes the frame of that state (vgcm.series.frame_data: cells, triangles, contact points, cracks) `rounds`
times with each writer and reports, per writer, the bytes of one frame and the fastest round's milliseconds:

    vtk-zlib-f64, vtk-zlib-f32              VTK's vtkXMLUnstructuredGridWriter (vgcm.outputs.write_vtu), raw
                                            binary appended data, 64- or 32-bit floats, zlib
    vtk-lz4-f32, vtk-lzma-f32, vtk-none-f32 the same with float32, lz4, lzma or no compression
    meshio-zlib-f64, meshio-zlib-f32        meshio's .vtu writer (binary, zlib), if meshio is installed
    legacy-ascii                            vgcm.outputs.scene_vtk, the hand-written legacy ASCII of the final state
                                            (three files; fewer arrays)

and the time to read the frame's data from the scene (frame_data).  Writes bench/results/series.json."""

import json
import os
import shutil
import sys
import tempfile
import time

import numpy as np

import vgcm
from vgcm import outputs, protocols, series
from vgcm.loading import Loading

args = dict(a.split("=", 1) for a in sys.argv[1:])
steps, rounds = int(args.get("steps", 40000)), int(args.get("rounds", 3))
width, height = float(args.get("width", 0.08)), float(args.get("height", 0.16))
asm = vgcm.generate(width=width, height=height)
scene = vgcm.build(asm, vgcm.material())
t0 = time.time()
res = protocols.compression(scene, load=Loading(max_steps=steps, progress=0))
print(f"{len(asm.cells)} cells, {res.steps} steps in {time.time() - t0:.0f} s; cracks {sum(scene.law.crackCounts())}")


class Rows:
    """The sampler's view the frame needs (start, rows, strain key) for the cracks' strain."""

    start = 0
    strain_key = "eps_a"
    rows = [dict(step=int(s), eps_a=float(e)) for s, e in zip(res.curves["step"], res.curves["eps_a"])]


t_data = []
for _ in range(rounds):
    t = time.time()
    data = series.frame_data(scene, series.StrainAt(Rows))
    t_data.append(time.time() - t)


def vtk_writer(compressor, f32=False):
    def write(folder):
        for part, (pts, cells, pdata, cdata) in data.items():
            outputs.write_vtu(
                os.path.join(folder, part + ".vtu"), pts, cells, pdata, cdata, {"step": 1}, compressor, f32
            )

    return write


def meshio_writer(f32):
    def write(folder):
        import meshio

        narrow = lambda v: v.astype(np.float32) if f32 and v.dtype.kind == "f" else v
        for part, (pts, cells, pdata, cdata) in data.items():
            ((kind, block),) = cells
            if kind == "polygon":  # meshio: one block per polygon size
                sizes = np.array([len(c) for c in block])
                ks = np.unique(sizes)
                blocks = [("polygon", np.array([c for c in block if len(c) == k])) for k in ks]
                cd = {n: [narrow(v[sizes == k]) for k in ks] for n, v in cdata.items()}
            else:
                blocks, cd = [(kind, block)], {n: [narrow(v)] for n, v in cdata.items()}
            xyz = np.column_stack([pts, np.zeros(len(pts))]) if len(pts) else np.zeros((0, 3))
            pd = {
                n: narrow(np.column_stack([v, np.zeros(len(v))]) if v.ndim == 2 and v.shape[1] == 2 else v)
                for n, v in pdata.items()
            }
            meshio.Mesh(narrow(xyz), blocks, point_data=pd, cell_data=cd).write(
                os.path.join(folder, part + ".vtu"), binary=True, compression="zlib"
            )

    return write


def legacy_writer(folder):
    outputs.scene_vtk(os.path.join(folder, "frame"), scene)


writers = {
    "vtk-zlib-f64": vtk_writer("zlib"),
    "vtk-zlib-f32": vtk_writer("zlib", True),
    "vtk-lz4-f32": vtk_writer("lz4", True),
    "vtk-lzma-f32": vtk_writer("lzma", True),
    "vtk-none-f32": vtk_writer(None, True),
    "legacy-ascii": legacy_writer,
}
try:
    import meshio  # noqa: F401

    writers.update({"meshio-zlib-f64": meshio_writer(False), "meshio-zlib-f32": meshio_writer(True)})
except ImportError:
    print("meshio is not installed: not compared")
warm = tempfile.mkdtemp(prefix="vgcm-series-")  # the first write loads VTK's modules
writers["vtk-zlib-f32"](warm)
parts = {part: os.path.getsize(os.path.join(warm, part + ".vtu")) for part in data}
shutil.rmtree(warm)
out = {
    "cells": len(asm.cells),
    "triangles": len(asm.triangles),
    "nodes": len(asm.nodes),
    "steps": res.steps,
    "contact_points": len(data["points"][0]),
    "cracks": len(data["cracks"][0]),
    "frame_data_ms": 1e3 * min(t_data),
    "vtk_zlib_f32_bytes_by_part": parts,
    "writers": {},
}
for name, write in writers.items():
    times = []
    for _ in range(rounds):
        folder = tempfile.mkdtemp(prefix="vgcm-series-")
        t = time.time()
        write(folder)
        times.append(time.time() - t)
        size = sum(os.path.getsize(os.path.join(folder, f)) for f in os.listdir(folder))
        ok = None
        if name.startswith(("vtk", "meshio")):  # VTK's reader opens each file, with every array
            ok = True
            for part in data:
                d = outputs.read_vtu(os.path.join(folder, part + ".vtu"))
                ok &= len(d["points"]) == len(data[part][0]) and set(data[part][2]) <= set(d["point_data"])
        shutil.rmtree(folder)
    out["writers"][name] = {"bytes": size, "ms": 1e3 * min(times), "vtk_reads": ok}
print(
    f"frame data from the scene: {out['frame_data_ms']:.0f} ms ({out['contact_points']} contact points, "
    f"{out['cracks']} cracks, {out['nodes']} nodes)"
)
print("vtk-zlib-f32 by part [kB]: " + ", ".join(f"{k} {v / 1e3:.0f}" for k, v in parts.items()))
print(f"{'writer':14s} {'kB/frame':>9s} {'ms/frame':>9s}  VTK reads")
for name, w in out["writers"].items():
    print(f"{name:14s} {w['bytes'] / 1e3:9.0f} {w['ms']:9.1f}  {'-' if w['vtk_reads'] is None else w['vtk_reads']}")
os.makedirs("bench/results", exist_ok=True)
with open("bench/results/series.json", "w") as f:
    json.dump(out, f, indent=1)
print("wrote bench/results/series.json")
