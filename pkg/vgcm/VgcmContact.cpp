// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — contact geometry (formulation §3) and springs (F27-F30).
#include "VgcmContact.hpp"
#include "VgcmLobatto.hpp"
#include <core/Interaction.hpp>
#include <core/Scene.hpp>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace yade {
YADE_PLUGIN((VgcmGeom)(VgcmPhys)(Ig2_VgcmCell_VgcmCell_VgcmGeom)(Ip2_VgcmMat_VgcmMat_VgcmPhys));

namespace {
	int edgeTo(const VgcmCell& c, Body::id_t other)
	{
		for (size_t k = 0; k < c.neighbours.size(); k++)
			if (c.neighbours[k] == other) return int(k);
		return -1;
	}
	// the triangle of a flexible cell holding x (or, outside the cell, the one it is least outside of)
	int holdingTriangle(const VgcmCell& c, const Vector2r& x)
	{
		int  best  = 0;
		Real worst = -1e300;
		for (int k = 0; k < c.nVertices(); k++) {
			int a, b, d;
			c.triangleNodes(k, a, b, d);
			const Real m = vgcm::shapeFunctions(c.nodes[a], c.nodes[b], c.nodes[d], x).minCoeff();
			if (m > worst) {
				worst = m;
				best  = k;
			}
		}
		return best;
	}
	Real thicknessOf(Scene* scene, Body::id_t id)
	{
		const auto* m = dynamic_cast<const VgcmMat*>(Body::byId(id, scene)->material.get());
		if (!m) throw std::invalid_argument("Ig2_VgcmCell_VgcmCell_VgcmGeom: body " + std::to_string(id) + " has no VgcmMat material");
		return m->thickness;
	}
	std::string number(Real x)
	{
		std::ostringstream o;
		o.precision(17);
		o << x;
		return o.str();
	}
}

void Ig2_VgcmCell_VgcmCell_VgcmGeom::checkWidths() const
{
	if (!(circleWidth > 0 && std::isfinite(circleWidth)))
		throw std::invalid_argument(
		        "Ig2_VgcmCell_VgcmCell_VgcmGeom.circleWidth must be > 0 (the width of a circle contact as a multiple of "
		        "the smaller radius; 2: the smaller diameter), got "
		        + number(circleWidth));
	if (!(platenWidth > 0 && std::isfinite(platenWidth)))
		throw std::invalid_argument(
		        "Ig2_VgcmCell_VgcmCell_VgcmGeom.platenWidth must be > 0 (the width of a platen contact as a multiple of "
		        "the disc cell's radius; 2: its diameter), got "
		        + number(platenWidth));
}

void Ip2_VgcmMat_VgcmMat_VgcmPhys::checkPlaten() const
{
	if (!(platenFriction == -1 || (platenFriction >= 0 && std::isfinite(platenFriction))))
		throw std::invalid_argument(
		        "Ip2_VgcmMat_VgcmMat_VgcmPhys.platenFriction must be -1 (the material's mu) or >= 0 (the friction "
		        "coefficient of the platen contacts), got "
		        + number(platenFriction));
	if (platenLaw != "frictional" && platenLaw != "material")
		throw std::invalid_argument(
		        "Ip2_VgcmMat_VgcmMat_VgcmPhys.platenLaw must be 'frictional' (cohesionless platen contacts) or 'material' "
		        "(bonded, the material's law), got '"
		        + platenLaw + "'");
	if (platenLaw == "material" && platenFriction != -1)
		throw std::invalid_argument(
		        "Ip2_VgcmMat_VgcmMat_VgcmPhys.platenFriction must be -1 with platenLaw='material' (the material's law "
		        "has its own friction), got "
		        + number(platenFriction));
}

namespace vgcm {
	void updateGeom(VgcmGeom& g, const VgcmCell& A, const State& st1, const VgcmCell& B, const State& st2)
	{
		const ContactFrame f = contactFrame(cellCenter(A, st1), A.radius, cellCenter(B, st2), B.radius); // (F7, F8)
		g.normal             = f.normal;
		g.overlap            = f.overlap;
		g.refPoint           = f.refPoint(g.dv); // (F9)
		const size_t np      = g.nPoints();
		for (size_t j = 0; j < np; j++) {
			Real*          r   = g.pt.row(j);
			const Vector2r x   = f.point(g.refPoint, r[VgcmGeom::OFFSET]); // (F10)
			r[VgcmGeom::X]     = x[0];
			r[VgcmGeom::X + 1] = x[1];
		}
		// (F13) shape functions in the triangle holding the points
		auto shapes = [&](const VgcmCell& C, int tri, int field) {
			int a, b, c;
			C.triangleNodes(tri, a, b, c);
			const TriangleShape T(C.nodes[a], C.nodes[b], C.nodes[c]);
			for (size_t j = 0; j < np; j++) {
				Real*          r = g.pt.row(j);
				const Vector3r N = T.at(Vector2r(r[VgcmGeom::X], r[VgcmGeom::X + 1]));
				r[field] = N[0], r[field + 1] = N[1], r[field + 2] = N[2];
			}
		};
		if (A.flexible) shapes(A, g.triA, VgcmGeom::NA);
		if (B.flexible) shapes(B, g.triB, VgcmGeom::NB);
	}
} // namespace vgcm

bool Ig2_VgcmCell_VgcmCell_VgcmGeom::go(
        const shared_ptr<Shape>& s1,
        const shared_ptr<Shape>& s2,
        const State&             st1,
        const State&             st2,
        const Vector3r&,
        const bool&                    force,
        const shared_ptr<Interaction>& I)
{
	// an existing contact: the law updates the geometry (vgcm::updateGeom) in the same pass as the forces, so the
	// cells are read once per contact and step; a circle contact ends when the circles part (the law asks YADE)
	if (I->geom) return true;
	const VgcmCell&          A  = *static_cast<const VgcmCell*>(s1.get());
	const VgcmCell&          B  = *static_cast<const VgcmCell*>(s2.get());
	const vgcm::ContactFrame f  = vgcm::contactFrame(vgcm::cellCenter(A, st1), A.radius, vgcm::cellCenter(B, st2), B.radius); // (F7, F8)
	const Real               un = f.overlap;
	const int                kA = edgeTo(A, I->getId2()), kB = edgeTo(B, I->getId1());
	if (!(kA >= 0 && kB >= 0) && !(un > 0 || force)) return false; // circles apart: nothing to create yet
	checkWidths();
	auto              geom = shared_ptr<VgcmGeom>(new VgcmGeom);
	const Real        th   = thicknessOf(scene, I->getId1());
	std::vector<Real> offsets, areas;
	if (kA >= 0 && kB >= 0) { // a shared Laguerre edge: cohesive contact
		const vgcm::LobattoRule rule = vgcm::lobatto(points, "Ig2_VgcmCell_VgcmCell_VgcmGeom.points");
		const Vector2r          p1 = vgcm::vertexPosition(A, st1, kA), p2 = vgcm::vertexPosition(A, st1, (kA + 1) % A.nVertices());
		const Real              s = (0.5 * (p1 + p2) - f.xa).dot(f.normal); // Laguerre edge: distance from x^A along n
		geom->laguerre            = true;
		geom->width               = (p2 - p1).norm();
		geom->dv                  = points == 1 ? Real(0) : A.radius - 0.5 * un - s; // (F9) fixed at creation
		const Vector2r x0         = f.refPoint(geom->dv);
		const Real     w1 = (p1 - x0).dot(f.tangent), w2 = (p2 - x0).dot(f.tangent);
		for (size_t j = 0; j < rule.xi.size(); j++) {
			offsets.push_back(points == 1 ? Real(0) : 0.5 * (w1 + w2) + 0.5 * (w2 - w1) * rule.xi[j]); // (F10)
			areas.push_back(rule.weight[j] * geom->width * th);
		}
		geom->triA = A.flexible ? kA : -1;
		geom->triB = B.flexible ? kB : -1;
	} else { // circles meeting later: cohesionless PCM, of the chord circleWidth x the smaller radius (a platen: platenWidth x the cell's)
		geom->laguerre    = false;
		geom->width       = A.platen != B.platen ? platenWidth * (A.platen ? B.radius : A.radius) : circleWidth * std::min(A.radius, B.radius);
		geom->dv          = 0;
		const Vector2r x0 = f.refPoint(0);
		offsets           = { 0 };
		areas             = { geom->width * th };
		geom->triA        = A.flexible ? holdingTriangle(A, x0) : -1;
		geom->triB        = B.flexible ? holdingTriangle(B, x0) : -1;
	}
	geom->pt.resize(offsets.size());
	for (size_t j = 0; j < offsets.size(); j++) {
		geom->pt.at(j, VgcmGeom::OFFSET) = offsets[j];
		geom->pt.at(j, VgcmGeom::AREA)   = areas[j];
	}
	I->geom = geom;
	vgcm::updateGeom(*geom, A, st1, B, st2);
	return true;
}

void Ip2_VgcmMat_VgcmMat_VgcmPhys::go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& I)
{
	if (I->phys) return;
	checkPlaten();
	const auto* a = static_cast<const VgcmMat*>(m1.get());
	const auto* b = static_cast<const VgcmMat*>(m2.get());
	if (a != b
	    && (a->kn != b->kn || a->eta != b->eta || a->mu != b->mu || a->sigmaT != b->sigmaT || a->tau != b->tau || a->gfn != b->gfn || a->gfs != b->gfs
	        || a->law != b->law || a->damage != b->damage || a->thickness != b->thickness))
		throw std::invalid_argument("Ip2_VgcmMat_VgcmMat_VgcmPhys: the two cells of a contact must have the same VgcmMat parameters");
	const auto* g = dynamic_cast<const VgcmGeom*>(I->geom.get());
	if (!g) throw std::logic_error("Ip2_VgcmMat_VgcmMat_VgcmPhys: needs a VgcmGeom");
	auto       p      = shared_ptr<VgcmPhys>(new VgcmPhys);
	const auto pp     = a->pointParams(1.0); // per unit area
	p->eta            = a->eta;
	p->mu             = a->mu;
	const bool platen = !g->laguerre && (vgcmIsPlaten(*scene, I->getId1()) || vgcmIsPlaten(*scene, I->getId2()));
	if (platenFriction >= 0 && platen) p->mu = platenFriction; // a frictional platen contact: its own friction
	p->sigmaT = a->sigmaT;
	p->tau    = a->tau;
	// (F29, F30) bonded: Laguerre neighbours, and a platen contact with the material's law (formulation §8)
	p->cohesive      = g->laguerre || (platen && platenLaw == "material");
	p->bilinear      = pp.bilinear && p->cohesive;
	p->unf           = p->bilinear ? pp.unf : 0;
	p->usf           = p->bilinear ? pp.usf : 0;
	p->currentDamage = p->bilinear && pp.current;
	const size_t n   = g->nPoints();
	p->pt.resize(n); // forces, gaps 0
	for (size_t j = 0; j < n; j++) {
		const Real area               = g->pt.at(j, VgcmGeom::AREA);
		p->pt.at(j, VgcmPhys::AREA)   = area;
		p->pt.at(j, VgcmPhys::KN)     = a->kn * area; // (F27)
		p->pt.at(j, VgcmPhys::BROKEN) = p->cohesive ? 0 : 1;
	}
	if (p->bilinear) { // only softening contacts carry damage
		p->dn.assign(n, 0);
		p->ds.assign(n, 0);
	}
	if (p->currentDamage) {
		p->un.assign(n, 0);
		p->us.assign(n, 0);
	}
	I->phys = p;
	created += 1;
}

} // namespace yade
