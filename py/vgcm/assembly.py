# SPDX-License-Identifier: GPL-2.0-or-later
"""`vgcm.Assembly`: a Laguerre-cell specimen with its inner meshes and contacts;
`generate` and `from_circles` make one, `generate_cached` keeps them on disk.

Arrays (numpy; structured dtypes in `vgcm.mesh`):

  cells      (Nc,)   CELL_DTYPE: circle centre and radius, area, centroid,
                     inner node, where its nodes and triangles start
  nodes      (Nn, 2) node coordinates; a cell's vertices (CCW) then its inner
                     node; vertices are never shared between cells
  node_cell  (Nn,)   owning cell of each node
  triangles  (Nt, 3) node indices, CCW; triangle first_triangle + k of a cell
                     is owned by its edge k
  edges      (Ne,)   EDGE_DTYPE: one per shared Laguerre edge (= contact)
  boundary   (Nb,)   BOUNDARY_DTYPE: cell edges on the specimen outline
  outline    (M, 2)  the specimen outline polygon (CCW)
  circles    (N, 3)  all packed circles (x, y, R), including hidden ones

  params     dict    the GenerationParams used
  info       dict    hidden seeds, inner nodes moved, relaxation steps, ...
"""

import hashlib
import json
import os

import numpy as np

from .geometry import polygon_area
from .mesh import BOUNDARY_DTYPE, CELL_DTYPE, EDGE_DTYPE

_ARRAYS = {
    "cells": CELL_DTYPE,
    "nodes": None,
    "node_cell": None,
    "triangles": None,
    "edges": EDGE_DTYPE,
    "boundary": BOUNDARY_DTYPE,
    "outline": None,
    "circles": None,
}


class Assembly:
    """A generated specimen; see the module docstring for the arrays."""

    def __init__(self, params, info, **arrays):
        missing = set(_ARRAYS) - set(arrays)
        if missing:
            raise ValueError(f"Assembly needs arrays {sorted(missing)}")
        for name, dtype in _ARRAYS.items():
            a = np.asarray(arrays[name])
            if dtype is not None and a.dtype != dtype:
                raise ValueError(f"Assembly.{name} must have dtype vgcm.mesh.{name.upper()}_DTYPE")
            setattr(self, name, a)
        self.params = dict(params)
        self.info = dict(info)

    # sizes and sums ---------------------------------------------------------
    def area(self):
        """Summed cell area [m^2]."""
        return float(self.cells["area"].sum())

    def outline_area(self):
        """Area of the outline polygon (equals area() up to round-off)."""
        return float(polygon_area(self.outline))

    def cell_vertices(self, c):
        """(k, 2) vertex coordinates of cell c, CCW."""
        f, k = self.cells["first_node"][c], self.cells["n_vertices"][c]
        return self.nodes[f : f + k]

    def __repr__(self):
        return (
            f"<vgcm.Assembly {self.params.get('shape')}: {len(self.cells)} cells, {len(self.nodes)} nodes, "
            f"{len(self.triangles)} triangles, {len(self.edges)} contacts>"
        )

    # files --------------------------------------------------------------------
    def save(self, path):
        """Write to a numpy .npz file (no pickles; portable)."""
        meta = json.dumps({"format": "vgcm.Assembly", "version": 1, "params": self.params, "info": self.info})
        with open(path, "wb") as f:
            np.savez_compressed(f, meta=np.array(meta), **{n: getattr(self, n) for n in _ARRAYS})

    @classmethod
    def load(cls, path):
        """Read a file written by `save` (files with more edge-table fields than EDGE_DTYPE: those are dropped)."""
        with np.load(path, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            if meta.get("format") != "vgcm.Assembly":
                raise ValueError(f"{path} is not a vgcm.Assembly file")
            arrays = {n: z[n] for n in _ARRAYS}
        arrays["edges"] = _as_dtype(arrays["edges"], EDGE_DTYPE)
        return cls(meta["params"], meta["info"], **arrays)

    def plot(self, png_path, **kw):
        """PNG of the Laguerre cells and their inner triangles (see vgcm.plots.plot_assembly)."""
        from .plots import plot_assembly

        return plot_assembly(self, png_path, **kw)

    def to_vtk(self, path):
        """Legacy VTK unstructured grid (see vgcm.outputs.assembly_vtk)."""
        from .outputs import assembly_vtk

        return assembly_vtk(self, path)


def _as_dtype(table, dtype):
    """The structured array `table` with the fields of `dtype` only (unchanged if it has exactly those)."""
    if table.dtype == dtype or not set(dtype.names) <= set(table.dtype.names or ()):
        return table
    out = np.zeros(len(table), dtype)
    for name in dtype.names:
        out[name] = table[name]
    return out


#: bumped whenever `generate` makes a different assembly from the same parameters (the on-disk cache,
#: `generate_cached`, keys on it): 2 = cells numbered along a Morton curve (vgcm.packing.spatial_order)
GENERATOR_VERSION = 2


def generate(
    shape="rectangle", width=0.08, height=0.16, dmin=0.002, dmax=0.004, porosity=0.10, seed=1, diameter=0.08, **options
):
    """Generate a specimen (formulation §2): pack, relax in YADE, tessellate, mesh.

    generate(shape='rectangle', width=0.08, height=0.16, dmin=0.002, dmax=0.004, porosity=0.10, seed=1)
    generate(shape='disc', diameter=0.08, ...)

    Further keywords (thickness, segments, unbalanced, max_steps, inner_margin,
    snap) are the fields of `vgcm.GenerationParams`.  All parameters are checked
    before any work; bad ones raise ValueError naming them.  Must run inside
    YADE (`yade -x script.py`, or `import yadeimport`)."""
    import time

    from . import packing
    from .generation import GenerationParams, outline

    known = set(GenerationParams.__dataclass_fields__)
    unknown = set(options) - known
    if unknown:
        raise ValueError(f"unknown parameter(s) {sorted(unknown)}; allowed: {sorted(known)}")
    gp = GenerationParams(
        shape=shape,
        width=width,
        height=height,
        diameter=diameter,
        dmin=dmin,
        dmax=dmax,
        porosity=porosity,
        seed=seed,
        **options,
    )
    t0 = time.perf_counter()
    circles = packing.pack(gp)
    t1 = time.perf_counter()
    asm = from_circles(
        circles.centers,
        circles.radii,
        outline(gp),
        thickness=gp.thickness,
        inner_margin=gp.inner_margin,
        snap=gp.snap * gp.dmin,
        params=gp.as_dict(),
    )
    asm.info.update(
        {"relax_steps": int(circles.steps), "relax_unbalanced": circles.unbalanced, "time_packing": t1 - t0}
    )
    return asm


def generate_cached(cache, **kw):
    """`generate(**kw)`, kept in the folder `cache` as an .npz file named by a hash of kw and
    GENERATOR_VERSION, and read from there when it already exists.  cache '' or None: always generate.
    The file is written under a temporary name and renamed: parallel batch jobs may race."""
    cache = os.path.expanduser(cache or "")
    if not cache:
        return generate(**kw)
    key = hashlib.sha256(json.dumps(dict(kw, generator=GENERATOR_VERSION), sort_keys=True).encode()).hexdigest()[:16]
    path = os.path.join(cache, f"{kw['shape']}-{key}.npz")
    if os.path.exists(path):
        return Assembly.load(path)
    asm = generate(**kw)
    os.makedirs(cache, exist_ok=True)
    tmp = f"{path}.{os.getpid()}.tmp.npz"
    asm.save(tmp)
    os.replace(tmp, path)
    return asm


def from_circles(centers, radii, outline_pts, thickness=0.08, inner_margin=0.05, snap=0.0, params=None):
    """An Assembly from given circles (centres (N, 2), radii (N,)) and a convex CCW outline:
    Laguerre tessellation, cell meshes and contacts (formulation §2, steps 4-6).

    snap [m]: power vertices closer than this are merged (generate uses snap * dmin).  Exactly
    co-circular seeds (a square grid) leave edges of round-off length (~1e-18 m) unless snap merges
    them; an edge shorter than ROUND_OFF x the outline size is refused (its triangle is round-off and
    a run on it ends in a non-finite force).  A cell thinner than snap
    collapses: it is dropped (listed in info['hidden']) and the two cells on either side of it become
    neighbours across the merged edge (refused naming snap when they cannot be joined).
    Bad input raises ValueError naming the parameter and its allowed range."""
    import time

    from . import mesh

    centers, radii, ol = _checked_circles(centers, radii, outline_pts, thickness, inner_margin, snap)
    t1 = time.perf_counter()
    verts, labels, hidden, n_hidden_points = mesh.tessellate(centers, radii, ol, snap)
    t2 = time.perf_counter()
    cells, nodes, node_cell, tris, edges, boundary = mesh.build(centers, radii, verts, labels, thickness, inner_margin)
    t3 = time.perf_counter()
    _check_round_off(edges, boundary, ol, snap)
    info = {
        "n_circles": int(len(radii)),
        "hidden": [int(h) for h in hidden],
        "hidden_points": n_hidden_points,
        "inner_moved": int(cells["inner_moved"].sum()),
        "time_tessellation": t2 - t1,
        "time_mesh": t3 - t2,
        "min_edge": float(edges["length"].min()) if len(edges) else 0.0,
    }
    params = dict(params or {"shape": "custom", "thickness": thickness})
    return Assembly(
        params,
        info,
        cells=cells,
        nodes=nodes,
        node_cell=node_cell,
        triangles=tris,
        edges=edges,
        boundary=boundary,
        outline=ol,
        circles=np.column_stack([centers, radii]),
    )


ROUND_OFF = 1e-12  # relative to the outline size: ~5000 ulp of the coordinates


def _check_round_off(edges, boundary, outline_pts, snap):
    """ValueError naming snap if a contact or boundary edge is at the round-off of the coordinates."""
    limit = ROUND_OFF * float(np.ptp(outline_pts, axis=0).max())
    for what, e in (("contact", edges), ("boundary", boundary)):
        if len(e) and e["length"].min() < limit:
            i = int(np.argmin(e["length"]))
            where = f"cells {e['a'][i]} and {e['b'][i]}" if what == "contact" else f"cell {e['cell'][i]}"
            raise ValueError(
                f"snap must be >= {limit:.3g} m for these circles, got snap={snap!r}: the {what} edge of {where} "
                f"is {e['length'][i]:.3g} m long, below {ROUND_OFF:g} x the outline size (co-circular seeds?)"
            )


def _checked_circles(centers, radii, outline_pts, thickness, inner_margin, snap):
    """The inputs of `from_circles` as arrays; ValueError naming the parameter and its allowed range."""

    def array(name, value, shape):
        try:
            a = np.asarray(value, float)
        except (TypeError, ValueError):
            raise ValueError(f"{name} must be an array of numbers of shape {shape}, got {value!r}") from None
        return a

    c = array("centers", centers, "(N, 2)")
    if c.ndim != 2 or c.shape[1] != 2 or len(c) < 1:
        raise ValueError(f"centers must have shape (N, 2) with N >= 1, got shape {c.shape}")
    r = array("radii", radii, "(N,)")
    if r.shape != (len(c),):
        raise ValueError(f"radii must have shape (N,) = ({len(c)},) like centers, got shape {r.shape}")
    ol = array("outline_pts", outline_pts, "(M, 2)")
    if ol.ndim != 2 or ol.shape[1] != 2 or len(ol) < 3:
        raise ValueError(f"outline_pts must have shape (M, 2) with M >= 3 (a convex CCW polygon), got shape {ol.shape}")
    for name, a in (("centers", c), ("outline_pts", ol)):
        if not np.all(np.isfinite(a)):
            raise ValueError(
                f"{name} must be finite, got a non-finite value at row {int(np.nonzero(~np.isfinite(a))[0][0])}"
            )
    bad = np.nonzero(~(np.isfinite(r) & (r > 0)))[0]
    if len(bad):
        raise ValueError(f"radii must be finite and > 0, got radii[{int(bad[0])}] = {r[bad[0]]!r}")
    for name, value, ok, allowed in (
        ("thickness", thickness, lambda v: v > 0, "> 0 [m]"),
        ("inner_margin", inner_margin, lambda v: 0 < v < 0.5, "in (0, 0.5)"),
        ("snap", snap, lambda v: v >= 0, ">= 0 [m]"),
    ):
        if (
            isinstance(value, bool)
            or not isinstance(value, (int, float, np.number))
            or not np.isfinite(value)
            or not ok(value)
        ):
            raise ValueError(f"{name} must be a finite number {allowed}, got {value!r}")
    return c, r, ol
