// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — Laguerre tessellation (formulation §2, step 4), and the Lobatto table for Python.
#include "VgcmLaguerre.hpp"
#include "VgcmLobatto.hpp"
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Regular_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <algorithm>
#include <map>
#include <stdexcept>
#include <vector>

namespace yade {
YADE_PLUGIN((VgcmLaguerre));

namespace {
	using K    = CGAL::Exact_predicates_inexact_constructions_kernel;
	using Vbb  = CGAL::Regular_triangulation_vertex_base_2<K>;
	using Vb   = CGAL::Triangulation_vertex_base_with_info_2<int, K, Vbb>;
	using Fb   = CGAL::Regular_triangulation_face_base_2<K>;
	using Tds  = CGAL::Triangulation_data_structure_2<Vb, Fb>;
	using RT   = CGAL::Regular_triangulation_2<K, Tds>;
	using WP   = RT::Weighted_point;
	using P2   = K::Point_2;
	using Face = RT::Face_handle;

	struct Pt {
		double x, y;
		bool   operator==(const Pt& o) const { return x == o.x && y == o.y; }
		bool   operator<(const Pt& o) const { return x < o.x || (x == o.x && y < o.y); }
	};
	// A cell polygon: vertex k, and the label of edge k -> k+1.
	struct Poly {
		std::vector<Pt>  v;
		std::vector<int> lab;
	};

	std::vector<double> toVec(const boost::python::list& l, const char* name)
	{
		std::vector<double> out(boost::python::len(l));
		for (size_t i = 0; i < out.size(); i++) {
			boost::python::extract<double> e(l[i]);
			if (!e.check()) throw std::invalid_argument(std::string("VgcmLaguerre.tessellate: ") + name + " must hold numbers");
			out[i] = e();
		}
		return out;
	}

	// Intersection of segment pq with the line through a, b.  The endpoints are
	// ordered first, so two cells sharing pq get bit-identical points.
	Pt clipPoint(Pt p, Pt q, const Pt& a, const Pt& b)
	{
		if (q < p) std::swap(p, q);
		const double dx = b.x - a.x, dy = b.y - a.y;
		const double sp = dx * (p.y - a.y) - dy * (p.x - a.x);
		const double sq = dx * (q.y - a.y) - dy * (q.x - a.x);
		const double t  = sp / (sp - sq);
		return Pt { p.x + t * (q.x - p.x), p.y + t * (q.y - p.y) };
	}

	// Sutherland-Hodgman step against the half-plane left of a->b, carrying edge labels.
	Poly clipHalfPlane(const Poly& in, const Pt& a, const Pt& b, int label)
	{
		Poly         out;
		const size_t n      = in.v.size();
		auto         inside = [&](const Pt& p) { return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) >= 0; };
		for (size_t i = 0; i < n; i++) {
			const Pt&  p  = in.v[i];
			const Pt&  q  = in.v[(i + 1) % n];
			const bool ip = inside(p), iq = inside(q);
			if (ip) {
				out.v.push_back(p);
				out.lab.push_back(in.lab[i]);
				if (!iq) {
					out.v.push_back(clipPoint(p, q, a, b));
					out.lab.push_back(label);
				}
			} else if (iq) {
				out.v.push_back(clipPoint(p, q, a, b));
				out.lab.push_back(in.lab[i]);
			}
		}
		return out;
	}

	// drop repeated consecutive vertices (exact equality: the snapping made them equal)
	void dedupe(Poly& c)
	{
		Poly out;
		for (size_t i = 0; i < c.v.size(); i++) {
			const Pt& q = c.v[(i + 1) % c.v.size()];
			if (c.v[i] == q) continue; // zero-length edge i
			out.v.push_back(c.v[i]);
			out.lab.push_back(c.lab[i]);
		}
		c = out;
	}

	double signedArea(const Poly& c)
	{
		double a = 0;
		for (size_t i = 0; i < c.v.size(); i++) {
			const Pt& p = c.v[i];
			const Pt& q = c.v[(i + 1) % c.v.size()];
			a += p.x * q.y - q.x * p.y;
		}
		return 0.5 * a;
	}

	// union-find over faces, for merging power vertices closer than `snap`
	struct Dsu {
		std::vector<int> p;
		int              find(int i) { return p[i] == i ? i : (p[i] = find(p[i])); }
		void             unite(int a, int b)
		{
			a = find(a);
			b = find(b);
			if (a != b) p[std::max(a, b)] = std::min(a, b);
		}
	};
} // namespace

boost::python::dict VgcmLaguerre::tessellate(
        const boost::python::list& xl,
        const boost::python::list& yl,
        const boost::python::list& rl,
        const boost::python::list& bxl,
        const boost::python::list& byl,
        double                     snap)
{
	namespace py                = boost::python;
	const std::vector<double> x = toVec(xl, "x"), y = toVec(yl, "y"), r = toVec(rl, "r");
	const std::vector<double> bx = toVec(bxl, "bx"), by = toVec(byl, "by");
	const size_t              n = x.size(), nb = bx.size();
	if (y.size() != n || r.size() != n) throw std::invalid_argument("VgcmLaguerre.tessellate: x, y, r must have the same length");
	if (by.size() != nb || nb < 3) throw std::invalid_argument("VgcmLaguerre.tessellate: the outline (bx, by) needs >= 3 points of matching length");
	std::vector<Pt> outline(nb);
	for (size_t s = 0; s < nb; s++)
		outline[s] = Pt { bx[s], by[s] };
	{ // the clipping needs a convex, counter-clockwise outline
		Poly o { outline, std::vector<int>(nb, 0) };
		if (signedArea(o) <= 0) throw std::invalid_argument("VgcmLaguerre.tessellate: the outline must be counter-clockwise");
		for (size_t s = 0; s < nb; s++) {
			const Pt &a = outline[s], &b = outline[(s + 1) % nb], &c = outline[(s + 2) % nb];
			if ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x) < 0)
				throw std::invalid_argument("VgcmLaguerre.tessellate: the outline must be convex");
		}
	}
	if (!(snap >= 0)) throw std::invalid_argument("VgcmLaguerre.tessellate: snap must be >= 0");

	// Weighted points (weights R^2), plus four far corners (weight 0, info -1) so
	// that every real cell is bounded before clipping.
	double xmin = bx[0], xmax = bx[0], ymin = by[0], ymax = by[0];
	for (size_t s = 0; s < nb; s++) {
		xmin = std::min(xmin, bx[s]);
		xmax = std::max(xmax, bx[s]);
		ymin = std::min(ymin, by[s]);
		ymax = std::max(ymax, by[s]);
	}
	const double                    L = 10 * std::max(xmax - xmin, ymax - ymin), cx = 0.5 * (xmin + xmax), cy = 0.5 * (ymin + ymax);
	std::vector<std::pair<WP, int>> pts;
	pts.reserve(n + 4);
	for (size_t i = 0; i < n; i++)
		pts.emplace_back(WP(P2(x[i], y[i]), r[i] * r[i]), int(i));
	for (int k = 0; k < 4; k++)
		pts.emplace_back(WP(P2(cx + (k % 2 ? L : -L), cy + (k / 2 ? L : -L)), 0.), -1);
	RT rt;
	rt.insert(pts.begin(), pts.end());

	// power vertices, one per finite face, merged when closer than `snap`
	std::map<Face, int> fid;
	std::vector<Pt>     center;
	for (auto f = rt.finite_faces_begin(); f != rt.finite_faces_end(); ++f) {
		const P2 c = rt.dual(f);
		fid[f]     = int(center.size());
		center.push_back(Pt { CGAL::to_double(c.x()), CGAL::to_double(c.y()) });
	}
	Dsu dsu;
	dsu.p.resize(center.size());
	for (size_t i = 0; i < center.size(); i++)
		dsu.p[i] = int(i);
	if (snap > 0) {
		for (auto e = rt.finite_edges_begin(); e != rt.finite_edges_end(); ++e) {
			const Face f = e->first, g = f->neighbor(e->second);
			if (rt.is_infinite(g)) continue;
			const Pt &a = center[fid[f]], &b = center[fid[g]];
			if ((a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y) < snap * snap) dsu.unite(fid[f], fid[g]);
		}
	}

	py::list          verts, neigh, hidden;
	std::vector<Poly> cells(n);
	std::vector<char> present(n, 0);
	for (auto vit = rt.finite_vertices_begin(); vit != rt.finite_vertices_end(); ++vit) {
		const RT::Vertex_handle v = vit;
		const int               i = v->info();
		if (i < 0) continue;
		present[i] = 1;
		Poly                c;
		RT::Face_circulator fc = rt.incident_faces(v), done(fc);
		std::vector<Face>   ring;
		do {
			ring.push_back(fc);
		} while (++fc != done);
		for (size_t k = 0; k < ring.size(); k++) {
			const Face f = ring[k], g = ring[(k + 1) % ring.size()];
			if (rt.is_infinite(f)) throw std::runtime_error("VgcmLaguerre.tessellate: unbounded cell (seed outside the frame)");
			c.v.push_back(center[dsu.find(fid[f])]);
			int w = -1; // the vertex shared by f and g other than v: the neighbour across this edge
			for (int a = 0; a < 3; a++)
				if (f->vertex(a) != v && g->has_vertex(f->vertex(a))) w = f->vertex(a)->info();
			c.lab.push_back(w);
		}
		if (signedArea(c) < 0) { // make it CCW, labels follow their edges
			std::reverse(c.v.begin(), c.v.end());
			std::vector<int> lab(c.lab.size());
			for (size_t k = 0; k < lab.size(); k++)
				lab[k] = c.lab[(2 * lab.size() - k - 2) % lab.size()];
			c.lab = lab;
		}
		dedupe(c);
		for (size_t s = 0; s < nb && c.v.size() >= 3; s++)
			c = clipHalfPlane(c, outline[s], outline[(s + 1) % nb], -int(s + 1));
		dedupe(c);
		if (c.v.size() < 3 || signedArea(c) <= 0) c = Poly();
		cells[i] = c;
	}
	for (size_t i = 0; i < n; i++) {
		py::list vi, li;
		for (size_t k = 0; k < cells[i].v.size(); k++) {
			vi.append(py::make_tuple(cells[i].v[k].x, cells[i].v[k].y));
			li.append(cells[i].lab[k]);
		}
		verts.append(vi);
		neigh.append(li);
		if (!present[i] || cells[i].v.empty()) hidden.append(int(i));
	}
	py::dict out;
	out["vertices"]      = verts;
	out["neighbours"]    = neigh;
	out["hidden"]        = hidden;
	out["nHiddenPoints"] = int(rt.number_of_hidden_vertices());
	return out;
}

boost::python::tuple VgcmLaguerre::lobatto(int n)
{
	const vgcm::LobattoRule r = vgcm::lobatto(n, "VgcmLaguerre.lobatto: n");
	boost::python::list     xi, w;
	for (size_t j = 0; j < r.xi.size(); j++) {
		xi.append(r.xi[j]);
		w.append(r.weight[j]);
	}
	return boost::python::make_tuple(xi, w);
}

} // namespace yade
