// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — VgcmCell checks, triangle reference data, and its bounding box.
#include "VgcmCell.hpp"
#include <core/Scene.hpp>
#include <sstream>
#include <stdexcept>

namespace yade {
YADE_PLUGIN((VgcmCell)(Bo1_VgcmCell_Aabb));

void VgcmCell::check() const
{
	const int nv   = nVertices();
	auto      fail = [](const std::string& m) { throw std::invalid_argument("VgcmCell: " + m); };
	if (nv < 3) fail("needs >= 3 vertices, got " + std::to_string(nv));
	if (!(radius > 0)) fail("radius must be > 0");
	if (!neighbours.empty() && int(neighbours.size()) != nv) fail("neighbours must have one entry per edge");
	if (!flexible) {
		if (!nodes.empty() || !refNodes.empty()) fail("a rigid cell carries no nodes");
		return;
	}
	const size_t nn = size_t(nv + 1);
	if (refNodes.size() != nn || nodes.size() != nn || nodeVel.size() != nn)
		fail("refNodes, nodes and nodeVel must have n_vertices + 1 = " + std::to_string(nn) + " entries");
	if (!nodeExtForce.empty() && nodeExtForce.size() != nn) fail("nodeExtForce must be empty or have one entry per node");
	if (!nodeBlocked.empty() && nodeBlocked.size() != nn) fail("nodeBlocked must be empty or have one entry per node");
	for (int k = 0; k < nv; k++) {
		const Vector2r a = refNodes[k], b = refNodes[(k + 1) % nv], c = refNodes[nv];
		const Real     area = 0.5 * ((b - a)[0] * (c - a)[1] - (b - a)[1] * (c - a)[0]);
		if (!(area > 0)) {
			std::ostringstream o;
			o << "triangle " << k << " has area " << area << " <= 0 (vertices must be CCW around the inner node)";
			fail(o.str());
		}
	}
}

const std::vector<vgcm::CstRef>& VgcmCell::triangleRefs()
{
	if (refs.size() != size_t(nVertices())) {
		std::vector<vgcm::CstRef> r(nVertices());
		for (int k = 0; k < nVertices(); k++) {
			int a, b, c;
			triangleNodes(k, a, b, c);
			r[k] = vgcm::cstReference(refNodes[a], refNodes[b], refNodes[c]);
		}
		refs.swap(r);
	}
	return refs;
}

const VgcmCell::NodeSums& VgcmCell::nodeSums(Real E, Real nu, Real t)
{
	if (sums.young != E || sums.poisson != nu || sums.thickness != t || sums.rowSum.size() != size_t(nVertices() + 1)) {
		const auto& r = triangleRefs();
		NodeSums    s;
		s.rowSum.assign(nVertices() + 1, 0);
		s.area.assign(nVertices() + 1, 0);
		for (int k = 0; k < nVertices(); k++) {
			int n[3];
			triangleNodes(k, n[0], n[1], n[2]);
			Real rows[3];
			vgcm::cstRowSums(r[k], E, nu, t, rows);
			for (int i = 0; i < 3; i++) {
				s.rowSum[n[i]] += rows[i];
				s.area[n[i]] += r[k].area / 3;
			}
		}
		s.young     = E;
		s.poisson   = nu;
		s.thickness = t;
		sums        = std::move(s);
	}
	return sums;
}

std::vector<Real> VgcmCell::triangleAngles() const
{
	std::vector<Real> out;
	if (!flexible) return out;
	for (int k = 0; k < nVertices(); k++) {
		int a, b, c;
		triangleNodes(k, a, b, c);
		const auto ref = vgcm::cstReference(refNodes[a], refNodes[b], refNodes[c]);
		Matrix2r   ds;
		ds.col(0)        = nodes[b] - nodes[a];
		ds.col(1)        = nodes[c] - nodes[a];
		const Matrix2r F = ds * ref.invDm;
		out.push_back(std::atan2(F(1, 0) - F(0, 1), F(0, 0) + F(1, 1)));
	}
	return out;
}

void Bo1_VgcmCell_Aabb::go(const shared_ptr<Shape>& cm, shared_ptr<Bound>& bv, const Se3r& se3, const Body*)
{
	const Real r = static_cast<VgcmCell*>(cm.get())->radius * (aabbEnlargeFactor > 0 ? aabbEnlargeFactor : 1.) + margin;
	if (!bv) bv = shared_ptr<Bound>(new Aabb);
	Aabb* aabb = static_cast<Aabb*>(bv.get());
	aabb->min  = se3.position - Vector3r(r, r, r);
	aabb->max  = se3.position + Vector3r(r, r, r);
}

bool vgcmIsPlaten(const Scene& scene, Body::id_t id)
{
	const auto& b = (*scene.bodies)[id];
	const auto* c = b ? dynamic_cast<const VgcmCell*>(b->shape.get()) : nullptr;
	return c && c->platen;
}

} // namespace yade
