// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — VgcmCollider.
#include "VgcmCollider.hpp"
#include "VgcmCell.hpp"
#include "VgcmKeptError.hpp"
#include <core/Scene.hpp>
#include <stdexcept>

namespace yade {
YADE_PLUGIN((VgcmCollider));
CREATE_LOGGER(VgcmCollider);

bool VgcmCollider::isActivated()
{
	if (!(margin > 0)) return true;
	if (long(scene->bodies->size()) != nBodiesSorted || scene->interactions->dirty || scene->doSort) return true;
	for (const auto& b : *scene->bodies) {
		if (!b || !b->bound) continue;
		const Vector3r d = b->state->pos - b->bound->refPos;
		if (std::abs(d[0]) > margin || std::abs(d[1]) > margin) return true;
	}
	return false;
}

void VgcmCollider::action()
{
	vgcm::keepingError(lastError, [this] { sortStep(); }); // YADE's wait() can lose the exception: vgcm.run raises it
}

void VgcmCollider::sortStep()
{
	if (!(margin >= 0)) throw std::invalid_argument("VgcmCollider.margin must be >= 0 [m], got " + std::to_string(margin));
	if (verletDist != 0) throw std::invalid_argument("VgcmCollider.verletDist must stay 0 (the stride is VgcmCollider.margin)");
	for (const auto& f : boundDispatcher->functors)
		if (auto* bo = dynamic_cast<Bo1_VgcmCell_Aabb*>(f.get())) bo->margin = margin;
	InsertionSortCollider::action();
	nBodiesSorted = long(scene->bodies->size());
	sorts++;
}

} // namespace yade
