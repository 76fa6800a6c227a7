// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — the stability guard's errors: VgcmGuard.hpp's tests on the scene, turned into a message
// that names the body, node or contact and the step's settings.
#include "VgcmGuard.hpp"
#include "VgcmIntegrator.hpp"
#include <core/Scene.hpp>
#include <sstream>
#include <stdexcept>

namespace yade {

void VgcmIntegrator::throwNonFinite(const CellRef& cr, int node, const char* when) const
{
	std::ostringstream o;
	o << "VgcmIntegrator: body " << cr.body->id;
	if (node >= 0) o << " (node " << node << ")";
	o << " has a non-finite position or velocity " << when << " " << scene->iter << ": the run is unstable (O.dt = " << scene->dt << ", critical step "
	  << criticalDt << ", massScaling " << massScaling << ")";
	throw std::runtime_error(o.str());
}

void VgcmIntegrator::checkContacts() const
{
	vgcm::forEachLaw(scene, [&](Law2_VgcmGeom_VgcmPhys_CohesiveFrictional& law) {
		Body::id_t i1, i2;
		if (!law.firstNonFinite(i1, i2)) return;
		std::ostringstream o;
		o << "VgcmIntegrator: the contact (" << i1 << ", " << i2 << ") has a non-finite force at iteration " << scene->iter
		  << ": the run is unstable (O.dt = " << scene->dt << ", critical step " << criticalDt << ", massScaling " << massScaling << ")";
		throw std::runtime_error(o.str());
	});
}

void VgcmIntegrator::checkEnergy(const std::vector<CellRef>& cells, Real springs)
{
	if (blowupWindow <= 0) return;
	Real   kin   = 0;
	size_t worst = 0; // the most energetic body (the first of the largest, as std::max_element)
	for (size_t ic = 0; ic < reports.size(); ic++) {
		kin += reports[ic].halfStepKinetic;
		if (reports[worst].halfStepKinetic < reports[ic].halfStepKinetic) worst = ic;
	}
	const Real total = kin + elastic + springs;
	Real       old;
	if (!energyGuard.grew(long(scene->iter), total, blowupWindow, blowupFactor, old)) return;
	std::ostringstream o;
	o << "VgcmIntegrator: the mechanical energy grew geometrically from " << old << " J to " << total << " J (kinetic " << kin << ", mesh " << elastic
	  << ", contacts " << springs << ") over the last " << vgcm::EnergyGuard::rounded(blowupWindow) << " steps (blowupFactor = " << blowupFactor
	  << ") at iteration " << scene->iter << ": the run is unstable; the most energetic body is " << cells[worst].body->id << " (O.dt = " << scene->dt
	  << ", critical step " << criticalDt << ", massScaling " << massScaling << ")";
	throw std::runtime_error(o.str());
}

} // namespace yade
