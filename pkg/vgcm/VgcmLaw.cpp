// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — Law2_VgcmGeom_VgcmPhys_CohesiveFrictional: the VGCM2D contact law.
#include "VgcmLaw.hpp"
#include <core/Interaction.hpp>
#include <core/Omega.hpp>
#include <core/Scene.hpp>
#include <algorithm>
#include <cmath>
#include <tuple>

namespace yade {
YADE_PLUGIN((Law2_VgcmGeom_VgcmPhys_CohesiveFrictional));

bool Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::go(shared_ptr<IGeom>& ig, shared_ptr<IPhys>& ip, Interaction* I)
{
	VgcmGeom&    g  = *static_cast<VgcmGeom*>(ig.get());
	VgcmPhys&    p  = *static_cast<VgcmPhys*>(ip.get());
	const Body*  bA = Body::byId(I->getId1(), scene).get();
	const Body*  bB = Body::byId(I->getId2(), scene).get();
	const auto&  A  = *static_cast<const VgcmCell*>(bA->shape.get());
	const auto&  B  = *static_cast<const VgcmCell*>(bB->shape.get());
	const State &sA = *bA->state, &sB = *bB->state;
	vgcm::updateGeom(g, A, sA, B, sB); // (F7-F13) current positions; for a contact created this step the same again
	// a cohesionless circle contact ends when the circles part (YADE resets it); one created bonded (a material
	// platen contact) stays, as a Laguerre contact does, and carries its bond's tension or its crack opening
	if (!g.laguerre && !p.cohesive && g.overlap < 0) {
		ended += 1;
		return false;
	}
	const Vector2r n = g.normal, t(-n[1], n[0]);
	// (F14-F16) a circle contact found during the run counts its displacements from the step after it was found: the
	// velocities of its first step are the motion that brought the circles together, before the contact existed, and
	// counting them would store 1/2 k_n dx^2 that no force paid for (docs/studies/implementation-choices.md). The
	// Laguerre contacts exist from the start: their first step counts.
	const Real dt = !g.laguerre && I->isFresh(scene) ? Real(0) : scene->dt;
	for (size_t j = 0; j < g.nPoints(); j++) {
		const Vector2r   x  = g.point(j);
		const Vector2r   vr = vgcm::sideVelocity(B, sB, g.triB, g.shape(j, false), x) - vgcm::sideVelocity(A, sA, g.triA, g.shape(j, true), x); // (F12)
		const Vector2r   dx = vr * dt;
		Real*            q  = p.pt.row(j);
		vgcm::PointState s;
		s.fn     = q[VgcmPhys::FN];
		s.fs     = q[VgcmPhys::FS];
		s.broken = q[VgcmPhys::BROKEN] != 0;
		s.gap    = q[VgcmPhys::GAP];
		if (p.bilinear) {
			s.dn = p.dn[j];
			s.ds = p.ds[j];
		}
		if (p.currentDamage) {
			s.un = p.un[j];
			s.us = p.us[j];
		}
		const auto r        = vgcm::pointStep(s, p.params(j), dx.dot(n), dx.dot(t)); // (F14-F21, F29, F30)
		q[VgcmPhys::FN]     = s.fn;
		q[VgcmPhys::FS]     = s.fs;
		q[VgcmPhys::BROKEN] = s.broken ? 1 : 0;
		q[VgcmPhys::GAP]    = s.gap;
		if (p.bilinear) {
			p.dn[j] = s.dn;
			p.ds[j] = s.ds;
		}
		if (p.currentDamage) {
			p.un[j] = s.un;
			p.us[j] = s.us;
		}
		if (r.dissipatedDamage != 0) damageWork += r.dissipatedDamage;
		if (r.dissipatedFriction != 0) frictionWork += r.dissipatedFriction;
		if (r.crack != vgcm::NO_CRACK) {
			const Crack  c { scene->iter, I->getId1(), I->getId2(), int(j), int(r.crack), x };
			const size_t th = size_t(omp_get_thread_num());
			if (th < threadCracks.size()) threadCracks[th].push_back(c);
			else {
#pragma omp critical(vgcmCrackOverflow)
				overflow.push_back(c);
			}
		}
		const Vector2r F   = vgcm::pointForce(n, t, s.fn, s.fs); // (F22) force on B
		q[VgcmPhys::F]     = F[0];
		q[VgcmPhys::F + 1] = F[1];
		if (!std::isfinite(F[0] + F[1])) {
#pragma omp critical(vgcmNonFinite)
			if (!nonFinite || std::make_pair(I->getId1(), I->getId2()) < std::make_pair(nonFinite1, nonFinite2)) {
				nonFinite  = true;
				nonFinite1 = I->getId1();
				nonFinite2 = I->getId2();
			}
		}
	}
	return true;
}

bool Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::firstNonFinite(Body::id_t& id1, Body::id_t& id2)
{
	if (!nonFinite) return false;
	id1       = nonFinite1;
	id2       = nonFinite2;
	nonFinite = false;
	return true;
}

Real Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::elasticEnergy()
{
	// O's scene: `scene` is set by the loop before it runs the functor, and is no pointer to rely on before (uninitialised)
	const Scene* sc = Omega::instance().getScene().get();
	Real         e  = 0;
	for (const auto& I : *sc->interactions) {
		const auto* p = dynamic_cast<const VgcmPhys*>(I->phys.get());
		if (!I->isReal() || !p) continue;
		const Real ie = vgcm::invEta(p->eta);
		for (size_t j = 0; j < p->nPoints(); j++)
			e += vgcm::springEnergy(p->pt.at(j, VgcmPhys::FN), p->pt.at(j, VgcmPhys::FS), p->pt.at(j, VgcmPhys::KN), ie);
	}
	return e;
}

boost::python::tuple Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::circleContacts()
{
	const Scene* sc = Omega::instance().getScene().get(); // as elasticEnergy
	long         n = 0, compressed = 0;
	for (const auto& I : *sc->interactions) {
		const auto* g = dynamic_cast<const VgcmGeom*>(I->geom.get());
		const auto* p = dynamic_cast<const VgcmPhys*>(I->phys.get());
		if (!I->isReal() || !g || !p || g->laguerre || vgcmIsPlaten(*sc, I->getId1()) || vgcmIsPlaten(*sc, I->getId2())) continue;
		Real fn = 0;
		for (size_t j = 0; j < p->nPoints(); j++)
			fn += p->pt.at(j, VgcmPhys::FN);
		n++;
		compressed += fn > 0;
	}
	return boost::python::make_tuple(n, compressed);
}

void Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::mergeCracks()
{
	std::vector<Crack> all;
	all.swap(overflow);
	for (auto& v : threadCracks) {
		all.insert(all.end(), v.begin(), v.end());
		v.clear();
	}
	std::sort(all.begin(), all.end(), [](const Crack& a, const Crack& b) {
		return std::tie(a.iter, a.id1, a.id2, a.point) < std::tie(b.iter, b.id1, b.id2, b.point);
	});
	for (const auto& c : all) {
		crackIter.push_back(c.iter);
		crackIds.push_back(Vector2i(c.id1, c.id2));
		crackPoint.push_back(c.point);
		crackType.push_back(c.type);
		crackPos.push_back(c.pos);
	}
}

boost::python::tuple Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::crackCounts()
{
	mergeCracks();
	long tensile = 0;
	for (int t : crackType)
		tensile += t == vgcm::TENSILE_CRACK;
	return boost::python::make_tuple(tensile, long(crackType.size()) - tensile);
}

boost::python::list Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::pyCracks()
{
	mergeCracks();
	boost::python::list out;
	for (size_t i = 0; i < crackIter.size(); i++) {
		boost::python::dict d;
		d["iter"]  = crackIter[i];
		d["id1"]   = crackIds[i][0];
		d["id2"]   = crackIds[i][1];
		d["point"] = crackPoint[i];
		d["type"]  = crackType[i] == vgcm::TENSILE_CRACK ? "tensile" : "shear";
		d["pos"]   = crackPos[i];
		out.append(d);
	}
	return out;
}

} // namespace yade
