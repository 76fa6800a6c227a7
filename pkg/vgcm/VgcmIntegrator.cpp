// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — VgcmIntegrator: the attribute checks and the step, wiring the masses (VgcmMass.cpp),
// the contact sides (VgcmContactSides), the step of each cell (VgcmCellStep.cpp) and the guard
// (VgcmGuard.cpp).
#include "VgcmIntegrator.hpp"
#include "VgcmKeptError.hpp"
#include <core/Scene.hpp>
#include <stdexcept>
#include <string>

namespace yade {
YADE_PLUGIN((VgcmIntegrator));
CREATE_LOGGER(VgcmIntegrator);

std::vector<VgcmIntegrator::CellRef> VgcmIntegrator::cellsOf(Scene* scene)
{
	// class-index tests instead of dynamic_cast (this runs every step)
	std::vector<CellRef> out;
	out.reserve(scene->bodies->size());
	for (const auto& b : *scene->bodies) {
		if (!b || !b->shape || b->shape->getClassIndex() != VgcmCell::getClassIndexStatic()) continue;
		if (!b->material || b->material->getClassIndex() != VgcmMat::getClassIndexStatic())
			throw std::invalid_argument("VgcmIntegrator: body " + std::to_string(b->id) + " has a VgcmCell but no VgcmMat material");
		out.push_back({ b.get(), static_cast<VgcmCell*>(b->shape.get()), static_cast<VgcmMat*>(b->material.get()) });
	}
	return out;
}

void VgcmIntegrator::validateAttributes() const
{
	auto bad = [](const std::string& what, Real value) { throw std::invalid_argument("VgcmIntegrator." + what + ", got " + std::to_string(value)); };
	if (!(damping >= 0 && damping < 1)) bad("damping must lie in [0, 1)", damping);
	if (!(massSafety > 0 && massSafety <= 1)) bad("massSafety must lie in (0, 1]", massSafety);
	if (!(blowupFactor > 1)) bad("blowupFactor must be > 1", blowupFactor);
	if (!(blowupWindow >= 0))
		throw std::invalid_argument("VgcmIntegrator.blowupWindow must be >= 0 (0: no energy check), got " + std::to_string(blowupWindow));
	if (!(dtSafety > 0 && dtSafety <= 1)) bad("dtSafety must lie in (0, 1]", dtSafety);
	if (!(minEdgeRatio >= 0 && minEdgeRatio < 1)) bad("minEdgeRatio must lie in [0, 1) (0: no check)", minEdgeRatio);
}

void VgcmIntegrator::action()
{
	vgcm::keepingError(lastError, [this] { step(); }); // YADE's wait() can lose the exception: vgcm.run raises it
}

void VgcmIntegrator::step()
{
	// masses follow the stiffness: refresh when contacts are created (the Ip2 functor counts them; erased ones
	// leave the masses on the safe side). Broken points keep their stiffness in the Gershgorin sums (F26), so
	// cracks do not change the masses. After O.load the count restarts: the saved masses are kept.
	const auto cells   = cellsOf(scene);
	const long created = vgcm::contactsCreated(scene);
	if (massDt != scene->dt || nCells != long(cells.size())) refreshMasses(false);
	else if (createdSeen >= 0 && created != createdSeen)
		refreshMasses(adaptDt);
	createdSeen      = created;
	const long ended = vgcm::contactsEnded(scene);
	contactSides.resize(scene->bodies->size());
	scene->forces.sync();
	// per-cell results of the parallel loop (kept between steps: no allocation per step)
	const size_t nc = cells.size();
	reports.assign(nc, vgcm::CellReport());
	contactResultants.assign(nc, Vector3r::Zero());
#ifdef YADE_OPENMP
#pragma omp parallel for schedule(static)
#endif
	for (long ic = 0; ic < long(nc); ic++) {
		const CellRef& cr       = cells[ic];
		const auto&    contacts = contactSides.of(*cr.body, created, ended);
		if (cr.cell->flexible) stepFlexibleCell(cr, contacts, reports[ic]);
		else
			contactResultants[ic] = stepRigidCell(cr, contacts, reports[ic]);
	}
	// the rigid cells' contact resultants into O.forces (serial: YADE's parallel ForceContainer shares a cache line
	// between threads on every add), so that O.forces shows the whole force after the step
	// (flexible cells leave it zero: their VgcmCell, out of the cache by now, is not read here)
	for (size_t ic = 0; ic < nc; ic++) {
		const Vector3r& r = contactResultants[ic];
		if (r[0] != 0 || r[1] != 0 || r[2] != 0) {
			scene->forces.addForce(cells[ic].body->id, Vector3r(r[0], r[1], 0));
			scene->forces.addTorque(cells[ic].body->id, Vector3r(0, 0, r[2]));
		}
	}
	scene->forces.sync(); // moves them out of the per-thread buffers, which ForceResetter leaves to sync() to clear
	Real kin = 0, el = 0, damp = 0, free = 0, contact = 0, springs = 0; // locals: the compiler keeps them in registers
	for (size_t ic = 0; ic < nc; ic++) {                                // serial sums: same numbers for any thread count
		const vgcm::CellReport& r = reports[ic];
		kin += r.kinetic;
		el += r.elastic;
		damp += r.dampingWork;
		free += r.freeForce;
		contact += r.contactForce;
		springs += r.contactSprings;
	}
	kinetic = kin;
	elastic = el;
	dampingWork += damp;
	unbalanced = contact > 0 ? free / contact : 0;
	// a non-finite state is named where it was before the step, before the contacts and nodes it spread to
	for (size_t ic = 0; ic < nc; ic++)
		if (reports[ic].nonFiniteBefore != -2) throwNonFinite(cells[ic], reports[ic].nonFiniteBefore, "at the start of iteration");
	checkContacts();
	for (size_t ic = 0; ic < nc; ic++)
		if (reports[ic].nonFiniteAfter != -2) throwNonFinite(cells[ic], reports[ic].nonFiniteAfter, "at iteration");
	checkEnergy(cells, springs);
}

} // namespace yade
