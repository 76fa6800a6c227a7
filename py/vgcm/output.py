# SPDX-License-Identifier: GPL-2.0-or-later
"""Pictures and files of an Assembly: PNG (matplotlib) and legacy VTK."""
import numpy as np


def plot(asm, png_path, triangles=True, dpi=200, title=None):
    """Laguerre cells (filled, coloured by cell) with their inner triangles."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection, LineCollection
    xy = asm.nodes
    lo, hi = asm.outline.min(axis=0), asm.outline.max(axis=0)
    size = hi - lo
    fig, ax = plt.subplots(figsize=(6 * size[0] / size.max() + 1, 6 * size[1] / size.max() + 0.6))
    polys = [asm.cell_vertices(c) for c in range(len(asm.cells))]
    rng = np.random.default_rng(0)
    ax.add_collection(PolyCollection(polys, facecolors=plt.cm.Pastel1(rng.integers(0, 9, len(polys))),
                                     edgecolors="k", linewidths=0.4))
    if triangles:
        t = asm.triangles
        spokes = np.stack([xy[t[:, 0]], xy[t[:, 2]]], axis=1)   # vertex -> inner node
        ax.add_collection(LineCollection(spokes, colors="0.45", linewidths=0.15))
    ax.plot(*np.vstack([asm.outline, asm.outline[:1]]).T, "k-", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlim(lo[0] - 0.02 * size.max(), hi[0] + 0.02 * size.max())
    ax.set_ylim(lo[1] - 0.02 * size.max(), hi[1] + 0.02 * size.max())
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title or f"{len(asm.cells)} Laguerre cells, {len(asm.triangles)} triangles", fontsize=9)
    fig.tight_layout()
    fig.savefig(png_path, dpi=dpi)
    plt.close(fig)
    return png_path


def to_vtk(asm, path):
    """ASCII legacy VTK unstructured grid: the triangles (VTK_TRIANGLE) with
    cell data 'cell' (owning Laguerre cell) and 'area', and the Laguerre cells
    as polygons (VTK_POLYGON) in the same file, told apart by 'kind' (0 polygon,
    1 triangle).  z = 0."""
    xy = asm.nodes
    nc, nt = len(asm.cells), len(asm.triangles)
    first, nv = asm.cells["first_node"], asm.cells["n_vertices"]
    tri_area = 0.5 * np.cross(xy[asm.triangles[:, 1]] - xy[asm.triangles[:, 0]],
                              xy[asm.triangles[:, 2]] - xy[asm.triangles[:, 0]])
    with open(path, "w") as f:
        f.write("# vtk DataFile Version 3.0\nvgcm assembly\nASCII\nDATASET UNSTRUCTURED_GRID\n")
        f.write(f"POINTS {len(xy)} double\n")
        np.savetxt(f, np.column_stack([xy, np.zeros(len(xy))]), fmt="%.17g")
        size = int((nv + 1).sum()) + 4 * nt
        f.write(f"CELLS {nc + nt} {size}\n")
        for c in range(nc):
            f.write(f"{nv[c]} " + " ".join(str(i) for i in range(first[c], first[c] + nv[c])) + "\n")
        np.savetxt(f, np.column_stack([np.full(nt, 3), asm.triangles]), fmt="%d")
        f.write(f"CELL_TYPES {nc + nt}\n")
        np.savetxt(f, np.r_[np.full(nc, 7), np.full(nt, 5)], fmt="%d")
        f.write(f"CELL_DATA {nc + nt}\n")
        for name, values, fmt in (("kind", np.r_[np.zeros(nc), np.ones(nt)], "%d"),
                                  ("cell", np.r_[np.arange(nc), asm.node_cell[asm.triangles[:, 0]]], "%d"),
                                  ("area", np.r_[asm.cells["area"], tri_area], "%.9g")):
            f.write(f"SCALARS {name} {'int' if fmt == '%d' else 'double'} 1\nLOOKUP_TABLE default\n")
            np.savetxt(f, values, fmt=fmt)
    return path
