// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — the contact sides of the cells and the contact counts.
#include "VgcmContactSides.hpp"

namespace yade {
namespace vgcm {

	long contactsCreated(Scene* scene)
	{
		long n = 0;
		for (const auto& e : scene->engines)
			if (auto* loop = dynamic_cast<InteractionLoop*>(e.get()))
				for (const auto& f : loop->physDispatcher->functors)
					if (auto* ip2 = dynamic_cast<Ip2_VgcmMat_VgcmMat_VgcmPhys*>(f.get())) n += ip2->getCreated();
		return n;
	}

	long contactsEnded(Scene* scene)
	{
		long n = 0;
		forEachLaw(scene, [&](Law2_VgcmGeom_VgcmPhys_CohesiveFrictional& law) { n += law.ended.get(); });
		return n;
	}

	const std::vector<ContactSide>& ContactSideCache::of(const Body& b, long created, long ended)
	{
		Entry& e = cells[size_t(b.id)];
		if (e.created == created && e.ended == ended && e.intrs == b.intrs.size()) return e.sides;
		e.sides.clear();
		for (const auto& kv : b.intrs) {
			const VgcmGeom* g;
			const VgcmPhys* p;
			if (!vgcmContact(*kv.second, g, p)) continue;
			const bool isA = kv.second->getId1() == b.id;
			e.sides.push_back(
			        { kv.second->geom, kv.second->phys, g->pt.data.data(), p->pt.data.data(), int(p->nPoints()), isA ? g->triA : g->triB, isA });
		}
		e.created = created;
		e.ended   = ended;
		e.intrs   = b.intrs.size();
		return e.sides;
	}

} // namespace vgcm
} // namespace yade
