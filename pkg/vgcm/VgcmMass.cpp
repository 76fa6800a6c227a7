// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — node masses and the critical step of the scene's cells (formulation §7, F25, F26):
// VgcmMass.hpp's formulas on YADE's cells and contacts, and the checks made before the first step.
#include "VgcmMass.hpp"
#include "VgcmIntegrator.hpp"
#include <core/Scene.hpp>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace yade {

void VgcmIntegrator::refreshMasses() { refreshMasses(false); }

void VgcmIntegrator::refreshMasses(bool lowerDt)
{
	validateAttributes();
	const Real dt    = scene->dt;
	Real       dtMin = std::numeric_limits<Real>::infinity();
	const auto cells = cellsOf(scene);
	for (const auto& cr : cells) {
		VgcmCell& c = *cr.cell;
		cr.mat->validate();
		c.check();
		if (!c.flexible) { // rigid cells: translational and rotational Gershgorin sums of the contacts
			State&         st = *cr.body->state;
			const Vector2r centre(st.pos[0], st.pos[1]);
			Real           kt = 0, kr = 0;
			vgcm::forEachContact(*cr.body, [&](const VgcmGeom& g, const VgcmPhys& p, bool) {
				for (size_t j = 0; j < p.nPoints(); j++) {
					const Real kj = vgcm::contactRowSum(p.eta, p.pt.at(j, VgcmPhys::KN));
					kt += kj;
					kr += kj * (g.point(j) - centre).squaredNorm();
				}
			});
			if (kt > 0 && cr.body->isDynamic()) {
				const Real f = vgcm::scaledMassPerStiffness(damping, dt, massSafety);
				if (massScaling) { // momentum kept on the free components (a heavier mass must not add kinetic energy)
					if (st.mass > 0 && f * kt > 0) {
						const Real k = vgcm::momentumFactor(st.mass, f * kt);
						st.vel       = st.vel.cwiseProduct(
                                                        Vector3r((st.blockedDOFs & State::DOF_X) ? 1 : k, (st.blockedDOFs & State::DOF_Y) ? 1 : k, 1));
					}
					if (st.inertia[2] > 0 && f * kr > 0 && !(st.blockedDOFs & State::DOF_RZ))
						st.angVel[2] *= vgcm::momentumFactor(st.inertia[2], f * kr);
					st.mass       = f * kt;
					st.inertia[2] = f * kr;
				}
				dtMin = std::min(dtMin, vgcm::criticalStep(st.mass, vgcm::dampedStiffness(damping, kt)));
				if (kr > 0) dtMin = std::min(dtMin, vgcm::criticalStep(st.inertia[2], vgcm::dampedStiffness(damping, kr)));
			}
			continue;
		}
		if (massScaling) checkEdges(cr);
		const int         nn   = c.nVertices() + 1;
		const auto&       sums = c.nodeSums(cr.mat->feYoung, cr.mat->fePoisson, cr.mat->thickness); // (F26) inner elements, cached
		std::vector<Real> mass(nn), kt(sums.rowSum);                                                // per node: the mass and K_t
		for (int i = 0; i < nn; i++)
			mass[i] = vgcm::lumpedMass(cr.mat->density, cr.mat->thickness, sums.area[i]);
		// (F26) contacts: 2 (sum_J k_n^J + k_s^J) |N_i^J| on the nodes of the triangle holding the points
		vgcm::forEachContact(*cr.body, [&](const VgcmGeom& g, const VgcmPhys& p, bool isA) {
			int n[3];
			c.triangleNodes(isA ? g.triA : g.triB, n[0], n[1], n[2]);
			for (size_t j = 0; j < p.nPoints(); j++)
				for (int a = 0; a < 3; a++)
					kt[n[a]] += vgcm::contactRowSum(p.eta, p.pt.at(j, VgcmPhys::KN)) * std::abs(g.shape(j, isA)[a]);
		});
		Real total = 0;
		for (int i = 0; i < nn; i++) {
			// (F25) m = 0.25 K_t (dt = 1, s = 1, alpha = 0); the local damping can raise |F| to (1 + alpha)|F|
			const Real kEff = vgcm::dampedStiffness(damping, kt[i]);
			if (massScaling) mass[i] = vgcm::scaledMass(kEff, dt, massSafety);
			dtMin = std::min(dtMin, vgcm::criticalStep(mass[i], kEff));
			total += mass[i];
		}
		if (massScaling && c.nodeMass.size() == size_t(nn)) // momentum kept on the free components (F25 masses changed)
			for (int i = 0; i < nn; i++) {
				const int blocked = c.nodeBlocked.empty() ? 0 : c.nodeBlocked[i];
				if (!(c.nodeMass[i] > 0) || c.nodeMass[i] == mass[i]) continue;
				for (int a = 0; a < 2; a++)
					if (!(blocked & (1 << a))) c.nodeVel[i][a] *= vgcm::momentumFactor(c.nodeMass[i], mass[i]);
			}
		c.nodeMass           = mass;
		cr.body->state->mass = total;
		if (c.nodeForce.size() != size_t(nn)) c.nodeForce.assign(nn, Vector2r::Zero());
		if (c.stress.size() != size_t(c.nVertices())) c.stress.assign(c.nVertices(), Vector3r::Zero());
	}
	criticalDt  = dtMin;
	massDt      = dt;
	createdSeen = vgcm::contactsCreated(scene);
	nCells      = long(cells.size());
	if (!massScaling && dt > dtSafety * criticalDt && lowerDt) {
		// contacts made the system stiffer: O.dt follows (the loading velocity [m/s] is kept)
		scene->dt = 0.9 * dtSafety * criticalDt;
		massDt    = scene->dt;
		LOG_INFO("VgcmIntegrator: new contacts lowered the critical step to " << criticalDt << ": O.dt = " << scene->dt);
	}
	if (!massScaling && dt > dtSafety * criticalDt && !lowerDt) {
		std::ostringstream o;
		o << "VgcmIntegrator: O.dt = " << dt << " is above dtSafety x critical step = " << dtSafety << " x " << criticalDt
		  << " (real masses, no mass scaling): the explicit scheme would be unstable. Lower O.dt or set massScaling=True.";
		throw std::runtime_error(o.str());
	}
}

void VgcmIntegrator::checkEdges(const CellRef& cr) const
{
	const VgcmCell& c  = *cr.cell;
	const int       nv = c.nVertices();
	for (int k = 0; k < nv; k++) {
		const Real len = (c.refNodes[(k + 1) % nv] - c.refNodes[k]).norm();
		if (len >= minEdgeRatio * 2 * c.radius) continue;
		std::ostringstream o;
		o << "VgcmIntegrator: body " << cr.body->id << " (flexible) has an edge " << k << " of " << len << " m, " << len / (2 * c.radius)
		  << " x its circle diameter, below minEdgeRatio = " << minEdgeRatio
		  << ": with mass scaling its needle triangle makes the edge's two nodes heavier in proportion and their slow motion does not "
		     "settle. Merge such vertices when generating (snap > "
		  << len << " m in vgcm.from_circles, or the snap fraction of dmin in vgcm.generate), make the cell rigid, or lower minEdgeRatio.";
		throw std::invalid_argument(o.str());
	}
}

} // namespace yade
