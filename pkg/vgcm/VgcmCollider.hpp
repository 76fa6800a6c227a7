// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — contact detection between generating circles with a displacement
// margin (a Verlet stride): the sort runs only when some cell may have moved
// out of its enlarged box.
#pragma once
#include <pkg/common/InsertionSortCollider.hpp>

namespace yade {

class VgcmCollider : public InsertionSortCollider {
public:
	bool isActivated() override;
	void action() override; // sortStep() recording an error's message in lastError
	void sortStep();
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(VgcmCollider, InsertionSortCollider,
		"Detects new contacts between :yref:`VgcmCell` circles (formulation §1) as :yref:`InsertionSortCollider` does, "
		"but with the boxes of :yref:`Bo1_VgcmCell_Aabb` enlarged by :yref:`margin<VgcmCollider.margin>` and the sort "
		"skipped while no body has moved more than the margin (along x or y) since the last sort: two circles that "
		"overlap now had overlapping enlarged boxes then, so no contact is missed. (InsertionSortCollider's own "
		"stride needs :yref:`NewtonIntegrator`, which :yref:`VgcmIntegrator` replaces.) The sort also runs when "
		"bodies are added or removed.",
		((Real,margin,0,,"Enlargement of each box on every side, and the displacement that triggers a new sort [m], >= 0; 0: sort every step. ``vgcm.build`` sets 2 % of the smallest circle radius."))
		((long,sorts,0,Attr::readonly,"Number of sorts run so far."))
		((long,nBodiesSorted,-1,Attr::readonly,"Number of bodies at the last sort (internal)."))
		((string,lastError,"",,"The message of the last error that stopped the run in this engine, empty if none: ``vgcm.run`` raises it when YADE's ``O.run(n, True)`` lost it (see :yref:`VgcmIntegrator.lastError`)."))
		,
		/* ctor */ verletDist = 0;
		,
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(VgcmCollider);

} // namespace yade
