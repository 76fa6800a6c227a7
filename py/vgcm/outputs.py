# SPDX-License-Identifier: GPL-2.0-or-later
"""Every file vgcm writes except the pictures (those are `vgcm.plots` and `vgcm.render`), by format.

    write_json(path, data)            numbers and parameters (numpy values converted; non-finite -> null)
    write_csv(path, curves)           the curves of a test, one column per quantity
    assembly_vtk(asm, path)           a specimen as generated: one legacy VTK unstructured grid
                                      (also Assembly.to_vtk)
    scene_vtk(prefix, scene, title)   the scene now: PREFIX_cells.vtk (polygons), PREFIX_triangles.vtk
                                      (stress), PREFIX_points.vtk (contact points: damage, crack type)
    write_vtu(path, points, cells, ...)   a VTK XML unstructured grid by VTK's own writer (binary, zlib):
                                      2D and 3D cells (polygons ... tetrahedra, polyhedra), point, cell
                                      and field data;  read_vtu(path): the same back, by VTK's reader
    write_pvd(path, datasets)         a ParaView collection (.pvd: a time series of parts);  read_pvd(path)

A lab test (`vgcm.lab`) writes OUT/<test>.json, OUT/<test>.csv and the scene's VTK files with these, and
its VTK time series (`vgcm.series`) with write_vtu and write_pvd.  The legacy files are written by hand
(ASCII), the XML ones by VTK (python3-vtk9, imported when first used)."""

import csv
import json
import math

import numpy as np


def _plain(x):
    if isinstance(x, dict):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return _plain(x.tolist())
    if isinstance(x, (np.integer,)):
        return int(x)
    if isinstance(x, (np.floating, float)):
        return float(x) if math.isfinite(x) else None
    return x


def write_json(path, data):
    with open(path, "w") as f:
        json.dump(_plain(data), f, indent=1, sort_keys=True)
        f.write("\n")


def write_text(path, text):
    """A text file (a Markdown page, a table), with a final newline."""
    with open(path, "w") as f:
        f.write(text if text.endswith("\n") else text + "\n")


def write_csv(path, curves):
    keys = list(curves)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(keys)
        for row in zip(*(curves[k] for k in keys)):
            w.writerow([f"{v:.10g}" for v in row])


def assembly_vtk(asm, path):
    """ASCII legacy VTK unstructured grid: the triangles (VTK_TRIANGLE) with
    cell data 'cell' (owning Laguerre cell) and 'area', and the Laguerre cells
    as polygons (VTK_POLYGON) in the same file, told apart by 'kind' (0 polygon,
    1 triangle).  z = 0."""
    from .geometry import triangle_areas

    xy = asm.nodes
    nc, nt = len(asm.cells), len(asm.triangles)
    first, nv = asm.cells["first_node"], asm.cells["n_vertices"]
    tri_area = triangle_areas(xy, asm.triangles)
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
        for name, values, fmt in (
            ("kind", np.r_[np.zeros(nc), np.ones(nt)], "%d"),
            ("cell", np.r_[np.arange(nc), asm.node_cell[asm.triangles[:, 0]]], "%d"),
            ("area", np.r_[asm.cells["area"], tri_area], "%.9g"),
        ):
            f.write(f"SCALARS {name} {'int' if fmt == '%d' else 'double'} 1\nLOOKUP_TABLE default\n")
            np.savetxt(f, values, fmt=fmt)
    return path


def _vtk_header(f, title):
    f.write("# vtk DataFile Version 3.0\n" + title[:250] + "\nASCII\nDATASET POLYDATA\n")


def _vtk_points(f, pts):
    f.write(f"POINTS {len(pts)} double\n")
    for p in pts:
        f.write(f"{p[0]:.10g} {p[1]:.10g} 0\n")


def scene_vtk(prefix, scene, title="vgcm"):
    """Write the current state of `scene` as three legacy VTK polydata files; returns their paths."""
    from yade.wrapper import Omega

    O = Omega()
    asm = scene.assembly
    nodes = scene.node_positions()
    cells = asm.cells
    paths = [prefix + "_cells.vtk", prefix + "_triangles.vtk", prefix + "_points.vtk"]
    with open(paths[0], "w") as f:  # cells as polygons
        _vtk_header(f, title + " cells")
        _vtk_points(f, nodes)
        n = len(cells)
        f.write(f"POLYGONS {n} {int((cells['n_vertices'] + 1).sum())}\n")
        for fn, k in zip(cells["first_node"], cells["n_vertices"]):
            f.write(f"{k} " + " ".join(str(fn + i) for i in range(k)) + "\n")
        f.write(f"CELL_DATA {n}\nSCALARS cell int 1\nLOOKUP_TABLE default\n")
        f.write("\n".join(str(i) for i in range(n)) + "\n")
        f.write("SCALARS flexible int 1\nLOOKUP_TABLE default\n")
        f.write("\n".join(str(int(O.bodies[i].shape.flexible)) for i in range(n)) + "\n")
    stress = scene.triangle_stress()  # global frame, tension > 0
    with open(paths[1], "w") as f:  # triangles with their stress
        _vtk_header(f, title + " triangles")
        _vtk_points(f, nodes)
        t = asm.triangles
        f.write(f"POLYGONS {len(t)} {4 * len(t)}\n")
        for a, b, c in t:
            f.write(f"3 {a} {b} {c}\n")
        f.write(f"CELL_DATA {len(t)}\n")
        for i, name in enumerate(("sxx", "syy", "sxy")):
            f.write(f"SCALARS {name} double 1\nLOOKUP_TABLE default\n")
            f.write("\n".join(f"{v:.8g}" for v in stress[:, i]) + "\n")
    cp = scene.contact_points()
    pts, dmg, typ, coh = cp["pos"], cp["damage"], cp["crack_type"], cp["cohesive"]
    with open(paths[2], "w") as f:  # contact points
        _vtk_header(f, title + " contact points (crack_type 0 none, 1 tensile, 2 shear)")
        _vtk_points(f, pts)
        f.write(f"VERTICES {len(pts)} {2 * len(pts)}\n")
        f.write("".join(f"1 {i}\n" for i in range(len(pts))))
        f.write(f"POINT_DATA {len(pts)}\nSCALARS damage double 1\nLOOKUP_TABLE default\n")
        f.write("\n".join(f"{v:.6g}" for v in dmg) + "\n")
        f.write("SCALARS crack_type int 1\nLOOKUP_TABLE default\n" + "\n".join(map(str, typ)) + "\n")
        f.write("SCALARS cohesive int 1\nLOOKUP_TABLE default\n" + "\n".join(map(str, coh)) + "\n")
    return paths


# VTK XML files, by VTK's own Python package (python3-vtk9) ------------------------------------------
#: VTK's cell type codes (vtkCellType.h) by the names write_vtu takes
CELL_TYPES = {
    "vertex": 1,
    "line": 3,
    "triangle": 5,
    "polygon": 7,
    "quad": 9,
    "tetra": 10,
    "hexahedron": 12,
    "wedge": 13,
    "pyramid": 14,
    "polyhedron": 42,
}


def _cell_arrays(cells):
    """(types, offsets, connectivity, face locations, faces) of write_vtu's cell blocks, as numpy arrays (the
    last two None without polyhedra: VTK's face stream is, per polyhedron, n_faces then each face's n_points
    and point ids, its face location where that starts (-1 for other cells); a polyhedron's connectivity
    is its points, each once)."""
    types, sizes, conn, faceloc, faces = [], [], [], [], []
    for kind, block in cells:
        code = CELL_TYPES[kind]
        if kind == "polyhedron":
            for cell in block:
                ids = list(dict.fromkeys(int(i) for face in cell for i in face))
                faceloc.append(len(faces))
                faces.append(len(cell))
                for face in cell:
                    faces.extend([len(face), *map(int, face)])
                types.append(code)
                sizes.append(len(ids))
                conn.append(np.array(ids, np.int64))
            continue
        if isinstance(block, np.ndarray) and block.ndim == 2:  # cells of one size
            n, k = block.shape
            conn.append(block.astype(np.int64).ravel())
        else:  # polygons: any size each
            block = [np.asarray(c, np.int64) for c in block]
            n, k = len(block), [len(c) for c in block]
            conn.extend(block)
        types.extend([code] * n)
        sizes.extend(k if isinstance(k, list) else [k] * n)
        faceloc.extend([-1] * n)
    offsets = np.concatenate([[0], np.cumsum(sizes, dtype=np.int64)]).astype(np.int64)
    conn = np.concatenate(conn) if conn else np.zeros(0, np.int64)
    if not faces:
        return np.array(types, np.uint8), offsets, conn, None, None
    return np.array(types, np.uint8), offsets, conn, np.array(faceloc, np.int64), np.array(faces, np.int64)


def _vtk_array(name, values):
    """A named VTK data array of `values` ((n,) or (n, c); two components get a zero third, so that ParaView
    takes a 2D vector for a vector and can warp by it)."""
    from vtkmodules.util.numpy_support import numpy_to_vtk

    a = np.asarray(values)
    if a.dtype == bool:
        a = a.astype(np.uint8)
    if a.ndim == 2 and a.shape[1] == 2:
        a = np.column_stack([a, np.zeros(len(a), a.dtype)])
    arr = numpy_to_vtk(np.ascontiguousarray(a), deep=True)
    arr.SetName(name)
    return arr


def write_vtu(path, points, cells, point_data=None, cell_data=None, field_data=None, compressor="zlib", float32=False):
    """One VTK XML unstructured grid (.vtu) by VTK's writer (vtkXMLUnstructuredGridWriter): raw binary appended
    data, compressed (`compressor` 'zlib', 'lz4', 'lzma' or None), 32-bit point ids; returns path.

    points      (n, 2) or (n, 3) coordinates [m] (2D: z = 0)
    cells       [(kind, block), ...]: kind a name of CELL_TYPES, block a (m, k) int array of point indices
                (cells of one size: 'vertex', 'triangle', 'tetra', ...), a list of index sequences ('polygon':
                any size each), or for 'polyhedron' a list of cells, each a list of faces (index sequences)
    point_data, cell_data   {name: (n,) or (n, c) array}; (n, 2) vectors get z = 0; a symmetric tensor is 6
                components in VTK's order xx, yy, zz, xy, yz, xz
    field_data  {name: number or 1D array}: the dataset's own values (a frame's step, strain, ...)
    float32     the points and the floating-point arrays of point and cell data as 32-bit floats (half the
                bytes; 7 significant digits), field data as given"""
    from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkUnstructuredGrid
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

    xyz = np.asarray(points, float).reshape(len(points), -1) if len(points) else np.zeros((0, 3))
    if xyz.shape[1] == 2:
        xyz = np.column_stack([xyz, np.zeros(len(xyz))])
    narrow = (lambda a: a.astype(np.float32) if a.dtype.kind == "f" else a) if float32 else (lambda a: a)
    xyz = narrow(xyz)
    grid = vtkUnstructuredGrid()
    pts = vtkPoints()
    pts.SetData(numpy_to_vtk(np.ascontiguousarray(xyz), deep=True))
    grid.SetPoints(pts)
    types, offsets, conn, faceloc, faces = _cell_arrays(cells)
    ca = vtkCellArray()
    ca.SetData(numpy_to_vtkIdTypeArray(offsets, deep=True), numpy_to_vtkIdTypeArray(conn, deep=True))
    vtypes = numpy_to_vtk(types, deep=True, array_type=3)  # VTK_UNSIGNED_CHAR
    if faces is None:
        grid.SetCells(vtypes, ca)
    else:
        grid.SetCells(
            vtypes, ca, numpy_to_vtkIdTypeArray(faceloc, deep=True), numpy_to_vtkIdTypeArray(faces, deep=True)
        )
    for data, values in ((grid.GetPointData(), point_data), (grid.GetCellData(), cell_data)):
        for name, v in (values or {}).items():
            data.AddArray(_vtk_array(name, narrow(np.asarray(v))))
    for name, v in (field_data or {}).items():
        grid.GetFieldData().AddArray(_vtk_array(name, np.atleast_1d(v)))
    w = vtkXMLUnstructuredGridWriter()
    w.SetFileName(str(path))
    w.SetInputData(grid)
    w.SetDataModeToAppended()
    w.EncodeAppendedDataOff()
    w.SetIdTypeToInt32()
    {
        None: w.SetCompressorTypeToNone,
        "zlib": w.SetCompressorTypeToZLib,
        "lz4": w.SetCompressorTypeToLZ4,
        "lzma": w.SetCompressorTypeToLZMA,
    }[compressor]()
    if not w.Write():
        raise OSError(f"VTK could not write {path}")
    return path


def read_vtu(path):
    """A .vtu file read back by VTK's reader (vtkXMLUnstructuredGridReader): dict of numpy arrays points (n, 3),
    types, offsets, connectivity (the cells), point_data, cell_data, field_data ({name: array})."""
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader

    r = vtkXMLUnstructuredGridReader()
    r.SetFileName(str(path))
    r.Update()
    g = r.GetOutput()
    if r.GetErrorCode() or g is None:
        raise OSError(f"VTK could not read {path}")
    arrays = lambda d: {d.GetArrayName(i): vtk_to_numpy(d.GetArray(i)) for i in range(d.GetNumberOfArrays())}
    n, m = g.GetNumberOfPoints(), g.GetNumberOfCells()
    cells = g.GetCells()
    return {
        "points": vtk_to_numpy(g.GetPoints().GetData()) if n else np.zeros((0, 3)),
        "types": vtk_to_numpy(g.GetCellTypesArray()) if m else np.zeros(0, np.uint8),
        "offsets": vtk_to_numpy(cells.GetOffsetsArray()),
        "connectivity": vtk_to_numpy(cells.GetConnectivityArray()),
        "point_data": arrays(g.GetPointData()),
        "cell_data": arrays(g.GetCellData()),
        "field_data": arrays(g.GetFieldData()),
    }


def write_pvd(path, datasets):
    """A ParaView collection file (.pvd: what ParaView's PVD reader opens as a time series) listing `datasets`,
    [(time, part name, file), ...] (file relative to the .pvd's folder); each part name is one block
    (`part` its number in order of first appearance, `name` the name).  Returns path."""
    import xml.etree.ElementTree as ET

    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    coll = ET.SubElement(root, "Collection")
    parts = {}
    for time_, name, file in datasets:
        parts.setdefault(name, len(parts))
        ET.SubElement(
            coll, "DataSet", timestep=repr(float(time_)), group="", part=str(parts[name]), name=name, file=str(file)
        )
    ET.indent(root)
    ET.ElementTree(root).write(path, encoding="utf-8", xml_declaration=True)
    return path


def read_pvd(path):
    """The datasets of a .pvd file: [{time, part, name, file}, ...] in file order, `file` as a path from here."""
    import os
    import xml.etree.ElementTree as ET

    folder = os.path.dirname(str(path))
    return [
        {
            "time": float(d.get("timestep", 0)),
            "part": int(d.get("part", 0)),
            "name": d.get("name", ""),
            "file": os.path.join(folder, d.get("file")),
        }
        for d in ET.parse(path).getroot().iter("DataSet")
    ]
