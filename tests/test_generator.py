# SPDX-License-Identifier: GPL-2.0-or-later
"""Laguerre assembly generator (formulation §2), and the contact geometry the C++ side computes on its
edges (formulation §3-4)."""

import math

import numpy as np
import pytest

import vgcm


def cell_polys(a):
    return [a.cell_vertices(c) for c in range(len(a.cells))]


def nodes_b(a):
    """The nodes at p1, p2 of each contact edge in cell b's mesh: the first two nodes of the triangle the
    edge owns in b (b runs p2 -> p1, CCW in b)."""
    return a.triangles[a.edges["tri_b"]][:, [1, 0]]


@pytest.fixture(scope="module")
def contact_geometry(rect):
    """What the contact geometry (Ig2_VgcmCell_VgcmCell_VgcmGeom, at creation in vgcm.build) holds for the
    Laguerre contacts of the default specimen, per Lobatto point count n: arrays over the edges of
    rect.edges of normal (E, 2), overlap, dv, ref (the reference point x0, (E, 2)), offsets (E, n), width."""
    from yade.wrapper import Omega

    O = Omega()
    out = {}
    for n in vgcm.lobatto.COUNTS:
        vgcm.build(rect, vgcm.material(), points=n, new_contacts=False)
        geoms = [O.interactions[int(a), int(b)].geom for a, b in zip(rect.edges["a"], rect.edges["b"])]
        out[n] = {
            "normal": np.array([tuple(g.normal) for g in geoms]),
            "overlap": np.array([g.overlap for g in geoms]),
            "dv": np.array([g.dv for g in geoms]),
            "ref": np.array([tuple(g.refPoint) for g in geoms]),
            "offsets": np.array([list(g.offsets) for g in geoms]),
            "width": np.array([g.width for g in geoms]),
        }
    return out


# --- areas ---------------------------------------------------------------------


def test_rectangle_cell_areas_sum_to_specimen_area(rect):
    assert rect.area() == pytest.approx(0.08 * 0.16, rel=1e-9)
    assert rect.outline_area() == pytest.approx(0.08 * 0.16, rel=1e-12)


def test_disc_cell_areas_sum_to_outline_and_circle(disc):
    # the cells tile the outline polygon exactly ...
    assert disc.area() == pytest.approx(disc.outline_area(), rel=1e-9)
    # ... and the inscribed M-gon differs from the circle by ~ (2 pi / M)^2 / 6
    m = len(disc.outline)
    circle = math.pi * 0.04**2
    expected = 1 - m / (2 * math.pi) * math.sin(2 * math.pi / m)
    assert (circle - disc.area()) / circle == pytest.approx(expected, rel=1e-6)
    assert expected < 1e-4


def test_cell_area_field_matches_polygons(rect):
    for c in (0, len(rect.cells) // 2, len(rect.cells) - 1):
        v = rect.cell_vertices(c)
        x, y = v[:, 0], v[:, 1]
        assert rect.cells["area"][c] == pytest.approx(0.5 * (x * np.roll(y, -1) - np.roll(x, -1) * y).sum(), rel=1e-12)


# --- topology ------------------------------------------------------------------


@pytest.mark.parametrize("name", ["rect", "disc"])
def test_interior_edges_shared_by_exactly_two_cells(name, request):
    a = request.getfixturevalue(name)
    seen = {}
    for c, v in enumerate(cell_polys(a)):
        for k in range(len(v)):
            key = tuple(sorted([tuple(v[k]), tuple(v[(k + 1) % len(v)])]))
            seen.setdefault(key, []).append(c)
    counts = np.array([len(cs) for cs in seen.values()])
    assert set(counts) <= {1, 2}
    assert (counts == 2).sum() == len(a.edges)
    assert (counts == 1).sum() == len(a.boundary)
    # the edge table points at the same end points from both sides
    n = a.nodes
    np.testing.assert_array_equal(n[a.edges["nodes_a"][:, 0]], a.edges["p1"])
    np.testing.assert_array_equal(n[a.edges["nodes_a"][:, 1]], a.edges["p2"])
    np.testing.assert_array_equal(n[nodes_b(a)[:, 0]], a.edges["p1"])
    np.testing.assert_array_equal(n[nodes_b(a)[:, 1]], a.edges["p2"])
    assert np.all(a.node_cell[a.edges["nodes_a"]] == a.edges["a"][:, None])
    assert np.all(a.node_cell[nodes_b(a)] == a.edges["b"][:, None])
    assert np.all(a.edges["a"] < a.edges["b"])


@pytest.mark.parametrize("name", ["rect", "disc"])
def test_boundary_edges_lie_on_the_outline(name, request):
    a = request.getfixturevalue(name)
    ol = a.outline
    s = a.boundary["side"]
    p, q = ol[s], ol[(s + 1) % len(ol)]
    d = q - p
    for end in ("p1", "p2"):
        x = a.boundary[end]
        dist = (d[:, 0] * (x[:, 1] - p[:, 1]) - d[:, 1] * (x[:, 0] - p[:, 0])) / np.hypot(d[:, 0], d[:, 1])
        assert np.abs(dist).max() < 1e-12
    assert a.boundary["length"].sum() == pytest.approx(np.linalg.norm(np.roll(ol, -1, 0) - ol, axis=1).sum(), rel=1e-9)


@pytest.mark.parametrize("name", ["rect", "disc"])
def test_cells_convex_ccw_and_triangles_positive(name, request):
    a = request.getfixturevalue(name)
    for v in cell_polys(a):
        e = np.roll(v, -1, 0) - v
        cross = e[:, 0] * np.roll(e[:, 1], -1) - e[:, 1] * np.roll(e[:, 0], -1)
        assert np.all(cross > -1e-14)  # convex (collinear at worst)
        assert cross.sum() > 0  # counter-clockwise
    t = a.triangles
    x = a.nodes
    area = 0.5 * np.cross(x[t[:, 1]] - x[t[:, 0]], x[t[:, 2]] - x[t[:, 0]])
    assert np.all(area > 0)
    # the fan triangles of each cell tile it
    per_cell = np.bincount(a.node_cell[t[:, 0]], weights=area, minlength=len(a.cells))
    np.testing.assert_allclose(per_cell, a.cells["area"], rtol=1e-10)
    assert np.all(a.node_cell[t] == a.node_cell[t[:, :1]])


def test_each_edge_owns_its_triangle(rect):
    a = rect
    for side in ("a", "b"):
        tri = a.triangles[a.edges["tri_" + side]]
        nodes = a.edges["nodes_a"] if side == "a" else nodes_b(a)
        # triangle (v_k, v_k+1, inner) holds both edge end nodes and the cell's inner node
        assert np.all(np.sort(tri[:, :2], axis=1) == np.sort(nodes, axis=1))
        inner = a.cells["first_node"][a.edges[side]] + a.cells["n_vertices"][a.edges[side]]
        assert np.all(tri[:, 2] == inner)


def test_inner_node_rule(rect):
    c = rect.cells
    moved = c["inner_moved"]
    np.testing.assert_array_equal(c["inner"][~moved], c["center"][~moved])
    np.testing.assert_array_equal(c["inner"][moved], c["centroid"][moved])
    assert rect.info["inner_moved"] == int(moved.sum())
    assert moved.sum() < 0.05 * len(c)  # a rare repair, not the rule


# --- the power-distance property ---------------------------------------------------


@pytest.mark.parametrize("name", ["rect", "disc"])
def test_power_distance_property(name, request):
    a = request.getfixturevalue(name)
    rng = np.random.default_rng(3)
    xy, r = a.circles[:, :2], a.circles[:, 2]
    probes, owner = [], []
    for c in range(len(a.cells)):
        v = a.cell_vertices(c)
        w = rng.dirichlet(np.ones(len(v)), size=3)  # random points inside the convex cell
        probes.append(w @ v)
        owner += [a.cells["seed"][c]] * 3
    probes = np.vstack(probes)
    power = ((probes[:, None, :] - xy[None, :, :]) ** 2).sum(-1) - r[None, :] ** 2
    own = power[np.arange(len(probes)), owner]
    scale = a.params["dmax"] ** 2
    assert np.all(own <= power.min(axis=1) + 1e-12 * scale)
    assert np.all(np.argmin(power, axis=1) == np.array(owner))


# --- counts --------------------------------------------------------------------


def test_default_rectangle_has_about_1630_cells(rect):
    assert 0.9 * 1630 <= len(rect.cells) <= 1.1 * 1630
    assert rect.info["n_circles"] == 1630  # N = (1 - n) A / (pi r_mean^2)
    assert len(rect.cells) == rect.info["n_circles"] - len(rect.info["hidden"])


def test_disc_has_about_640_cells(disc):
    assert 0.9 * 640 <= len(disc.cells) <= 1.1 * 640
    assert disc.info["n_circles"] == 640


def test_packing_relaxed_and_inside(rect):
    assert rect.info["relax_unbalanced"] <= rect.params["unbalanced"]
    xy, r = rect.circles[:, :2], rect.circles[:, 2]
    assert np.all((xy > 0) & (xy < [0.08, 0.16]))
    assert r.min() >= 0.001 and r.max() <= 0.002


# --- contact edge geometry (formulation §3) ---------------------------------------


def test_edge_geometry(rect, contact_geometry):
    """The edge table (normal, overlap, length) and the contact geometry on it (reference point x0 and
    d_v, as the C++ side computes them at creation)."""
    e, c = rect.edges, rect.cells
    g = contact_geometry[3]
    x0, dv = g["ref"], g["dv"]
    xa, xb = c["center"][e["a"]], c["center"][e["b"]]
    ra, rb = c["radius"][e["a"]], c["radius"][e["b"]]
    d = np.linalg.norm(xb - xa, axis=1)
    n = e["normal"]
    np.testing.assert_allclose(n, (xb - xa) / d[:, None], atol=1e-15)
    np.testing.assert_allclose(e["overlap"], ra + rb - d, atol=1e-15)  # (F8)
    np.testing.assert_allclose(g["normal"], n, atol=1e-15)  # (F7) the same in C++
    np.testing.assert_allclose(g["overlap"], e["overlap"], atol=1e-15)
    # the Laguerre edge is perpendicular to the centre line and passes through x0
    chord = e["p2"] - e["p1"]
    assert np.abs((chord * n).sum(1)).max() < 1e-9 * e["length"].max()
    assert np.abs(((e["p1"] - x0) * n).sum(1)).max() < 1e-12
    # (F9): x0 = x_a + (R_a - U/2 - d_v) n
    np.testing.assert_allclose(x0, xa + (ra - e["overlap"] / 2 - dv)[:, None] * n, atol=1e-15)
    # power equality on the edge: |x0 - x_a|^2 - R_a^2 = |x0 - x_b|^2 - R_b^2
    pa = ((x0 - xa) ** 2).sum(1) - ra**2
    pb = ((x0 - xb) ** 2).sum(1) - rb**2
    assert np.abs(pa - pb).max() < 1e-12
    np.testing.assert_allclose(e["length"], np.linalg.norm(chord, axis=1), rtol=1e-12)
    np.testing.assert_array_equal(e["thickness"], 0.08)


def test_lobatto_offsets_on_the_edge(rect, contact_geometry):
    """(F10) the offsets W^[J] of the points of each contact (VgcmGeom.offsets) for 1, 2, 3 and 5 points."""
    e = rect.edges
    w1, w2, w3, w5 = (contact_geometry[n]["offsets"] for n in (1, 2, 3, 5))
    x0, n = contact_geometry[3]["ref"], contact_geometry[3]["normal"]
    tangent = np.column_stack([-n[:, 1], n[:, 0]])  # t = n rotated by +90 degrees
    w = w5
    np.testing.assert_allclose(np.abs(w[:, -1] - w[:, 0]), e["length"], rtol=1e-9)
    np.testing.assert_allclose(w3[:, 1], 0.5 * (w3[:, 0] + w3[:, 2]), atol=1e-16)
    np.testing.assert_array_equal(w2, w3[:, [0, 2]])
    np.testing.assert_array_equal(w1, 0.0)
    # the end offsets put the points on the end nodes: x0 + W t = p
    np.testing.assert_allclose(x0 + w3[:, :1] * tangent, e["p1"], atol=1e-15)
    np.testing.assert_allclose(x0 + w3[:, 2:] * tangent, e["p2"], atol=1e-15)


@pytest.mark.parametrize("npts, factor", [(1, 0.0), (2, 1 / 4), (3, 1 / 12), (5, 1 / 12)])
def test_lobatto_rotational_stiffness(npts, factor, contact_geometry):
    """Sum_J a_J w_J^2 = A_c W^2 * factor (the parallel-bond value for >= 3 points), for the weights of
    vgcm.lobatto and the offsets of every contact of the default specimen."""
    g = contact_geometry[npts]
    a = vgcm.lobatto.WEIGHTS[npts]
    assert a.sum() == pytest.approx(1.0, rel=1e-15)
    for off, wbar in zip(g["offsets"], g["width"]):
        centre = (a * off).sum() if npts > 1 else 0.0
        assert (a * (off - centre) ** 2).sum() == pytest.approx(factor * wbar**2, rel=1e-12, abs=1e-30)


# --- hidden points, determinism, files --------------------------------------------


def test_hidden_point_is_reported_and_dropped():
    from yade.wrapper import VgcmLaguerre

    x, y, r = [0.3, 0.7, 0.5], [0.5, 0.5, 0.5], [0.4, 0.4, 0.01]
    out = VgcmLaguerre.tessellate(x, y, r, [0, 1, 1, 0], [0, 0, 1, 1], 0.0)
    assert list(out["hidden"]) == [2]
    assert out["nHiddenPoints"] == 1
    assert len(out["vertices"][2]) == 0
    areas = []
    for v in out["vertices"][:2]:
        v = np.array(v)
        areas.append(0.5 * (v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1]).sum())
    assert areas == pytest.approx([0.5, 0.5], rel=1e-12)  # equal weights: the bisector x = 0.5


def test_unequal_weights_shift_the_edge():
    from yade.wrapper import VgcmLaguerre

    # power line between (0.25, R=0.2) and (0.75, R=0.1): x = 0.5 + (0.2^2 - 0.1^2) / (2 * 0.5) = 0.53
    out = VgcmLaguerre.tessellate([0.25, 0.75], [0.5, 0.5], [0.2, 0.1], [0, 1, 1, 0], [0, 0, 1, 1], 0.0)
    xs = sorted({round(p[0], 12) for p in out["vertices"][0]})
    assert xs == [0.0, 0.53]
    assert list(out["neighbours"][0]).count(1) == 1


def test_same_seed_identical_different_seed_different(small):
    again = vgcm.generate(width=0.02, height=0.03, seed=7)
    for name in ("cells", "nodes", "triangles", "edges", "boundary", "circles"):
        np.testing.assert_array_equal(getattr(small, name), getattr(again, name))
    other = vgcm.generate(width=0.02, height=0.03, seed=8)
    assert other.circles.shape != small.circles.shape or not np.array_equal(other.circles, small.circles)
    assert not np.array_equal(other.nodes[:10], small.nodes[:10])


def test_save_load_roundtrip(small, tmp_path):
    path = tmp_path / "a.npz"
    small.save(path)
    b = vgcm.Assembly.load(path)
    for name in ("cells", "nodes", "node_cell", "triangles", "edges", "boundary", "outline", "circles"):
        np.testing.assert_array_equal(getattr(small, name), getattr(b, name))
    assert b.params == small.params
    assert b.area() == small.area()
    assert len(b.cells) == len(small.cells)


def test_plot_and_vtk(small, tmp_path):
    png = small.plot(tmp_path / "a.png")
    with open(png, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    vtk = small.to_vtk(tmp_path / "a.vtk")
    text = open(vtk).read().split("\n")
    npts = int(next(l for l in text if l.startswith("POINTS")).split()[1])
    ncells = int(next(l for l in text if l.startswith("CELLS")).split()[1])
    assert npts == len(small.nodes)
    assert ncells == len(small.cells) + len(small.triangles)


def test_spatial_order_is_the_morton_curve():
    """vgcm.packing.spatial_order on a 4 x 4 grid: the Z-order (x bit first), ties stable."""
    from vgcm.packing import spatial_order

    g = np.array([(x, y) for y in range(4) for x in range(4)], float)  # row by row
    order = spatial_order(g, bits=2)
    z = [
        (0, 0),
        (1, 0),
        (0, 1),
        (1, 1),
        (2, 0),
        (3, 0),
        (2, 1),
        (3, 1),
        (0, 2),
        (1, 2),
        (0, 3),
        (1, 3),
        (2, 2),
        (3, 2),
        (2, 3),
        (3, 3),
    ]
    assert [tuple(int(v) for v in g[i]) for i in order] == z
    assert list(spatial_order(np.zeros((3, 2)))) == [0, 1, 2]


def test_neighbouring_cells_get_nearby_ids(rect):
    """generate numbers the cells along the Morton curve: Laguerre neighbours have nearby ids
    (measured on the default specimen: median |a - b| 4, mean 26; random numbering gave 480 / 543)."""
    d = np.abs(rect.edges["a"].astype(int) - rect.edges["b"].astype(int))
    assert np.median(d) <= 10 and d.mean() < 60
