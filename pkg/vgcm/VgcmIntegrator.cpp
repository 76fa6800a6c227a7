// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — VgcmIntegrator.
#include "VgcmIntegrator.hpp"
#include "VgcmLaw.hpp"
#include "VgcmMat.hpp"
#include <core/Interaction.hpp>
#include <core/InteractionContainer.hpp>
#include <core/InteractionLoop.hpp>
#include <core/Scene.hpp>
#include <atomic>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace yade {
YADE_PLUGIN((VgcmIntegrator));
CREATE_LOGGER(VgcmIntegrator);

namespace {
	struct CellRef {
		Body*    body;
		VgcmCell* cell;
		VgcmMat* mat;
	};

	std::vector<CellRef> cellsOf(Scene* scene)
	{
		std::vector<CellRef> out;
		for (const auto& b : *scene->bodies) {
			if (!b) continue;
			auto* c = dynamic_cast<VgcmCell*>(b->shape.get());
			if (!c) continue;
			auto* m = dynamic_cast<VgcmMat*>(b->material.get());
			if (!m) throw std::invalid_argument("VgcmIntegrator: body " + std::to_string(b->id) + " has a VgcmCell but no VgcmMat material");
			out.push_back({ b.get(), c, m });
		}
		return out;
	}

	// calls f(geom, phys, isA) for every real VGCM contact of body b (isA: b is the contact's body 1)
	template <class F> void forEachContact(const Body& b, F&& f)
	{
		for (const auto& kv : b.intrs) {
			const Interaction* I = kv.second.get();
			const auto*        g = dynamic_cast<const VgcmGeom*>(I->geom.get());
			const auto*        p = dynamic_cast<const VgcmPhys*>(I->phys.get());
			if (I->isReal() && g && p) f(*g, *p, I->getId1() == b.id);
		}
	}

	// (F3) local non-viscous damping of one force component; v: the velocity predicted at the current time
	inline Real dampingForce(Real alpha, Real f, Real v) { return v == 0 ? Real(0) : -alpha * std::abs(f) * (v > 0 ? 1 : -1); }
	// one damped centred-difference update of a velocity component; returns the damping work
	inline Real stepVelocity(Real& v, Real f, Real m, Real alpha, Real dt)
	{
		const Real fd = dampingForce(alpha, f, v + 0.5 * dt * f / m);
		const Real v0 = v;
		v += (f + fd) / m * dt;
		return fd * 0.5 * (v0 + v) * dt;
	}
}

void VgcmIntegrator::refreshMasses()
{
	if (!(damping >= 0 && damping < 1)) throw std::invalid_argument("VgcmIntegrator.damping must lie in [0, 1), got " + std::to_string(damping));
	if (!(massSafety > 0 && massSafety <= 1)) throw std::invalid_argument("VgcmIntegrator.massSafety must lie in (0, 1], got " + std::to_string(massSafety));
	if (!(dtSafety > 0 && dtSafety <= 1)) throw std::invalid_argument("VgcmIntegrator.dtSafety must lie in (0, 1], got " + std::to_string(dtSafety));
	const Real dt    = scene->dt;
	Real       dtMin = std::numeric_limits<Real>::infinity();
	const auto cells = cellsOf(scene);
	for (const auto& cr : cells) {
		VgcmCell& c = *cr.cell;
		cr.mat->validate();
		c.check();
		if (!c.flexible) { // rigid cells: translational and rotational Gershgorin sums of the contacts
			Real kt = 0, kr = 0;
			forEachContact(*cr.body, [&](const VgcmGeom& g, const VgcmPhys& p, bool) {
				for (size_t j = 0; j < p.kn.size(); j++) {
					const Real kj = 2 * (1 + p.eta) * p.kn[j];
					kt += kj;
					kr += kj * (g.points[j] - Vector2r(cr.body->state->pos[0], cr.body->state->pos[1])).squaredNorm();
				}
			});
			if (kt > 0 && cr.body->isDynamic()) {
				const Real f = 0.25 * (1 + damping) * (dt / massSafety) * (dt / massSafety);
				if (massScaling) {
					cr.body->state->mass       = f * kt;
					cr.body->state->inertia[2] = f * kr;
				}
				dtMin = std::min(dtMin, 2 * std::sqrt(cr.body->state->mass / ((1 + damping) * kt)));
				if (kr > 0) dtMin = std::min(dtMin, 2 * std::sqrt(cr.body->state->inertia[2] / ((1 + damping) * kr)));
			}
			continue;
		}
		const int nn = c.nVertices() + 1;
		std::vector<Real> m(nn, 0), k(nn, 0);
		const auto&       refs = c.triangleRefs();
		for (int t = 0; t < c.nVertices(); t++) {
			int n[3];
			c.triangleNodes(t, n[0], n[1], n[2]);
			Real rows[3];
			vgcm::cstRowSums(refs[t], cr.mat->feYoung, cr.mat->fePoisson, cr.mat->thickness, rows);
			for (int i = 0; i < 3; i++) {
				m[n[i]] += cr.mat->density * cr.mat->thickness * refs[t].area / 3; // lumped
				k[n[i]] += rows[i];                                              // (F26) Gershgorin row sum
			}
		}
		// (F26) contacts: 2 (sum_J k_n^J + k_s^J) |N_i^J| on the nodes of the triangle holding the points
		forEachContact(*cr.body, [&](const VgcmGeom& g, const VgcmPhys& p, bool isA) {
			int n[3];
			c.triangleNodes(isA ? g.triA : g.triB, n[0], n[1], n[2]);
			for (size_t j = 0; j < p.kn.size(); j++)
				for (int a = 0; a < 3; a++)
					k[n[a]] += 2 * (1 + p.eta) * p.kn[j] * std::abs((isA ? g.shapeA : g.shapeB)[j][a]);
		});
		Real total = 0;
		for (int i = 0; i < nn; i++) {
			// (F25) m = 0.25 K_t (dt = 1, s = 1, alpha = 0); the local damping can raise |F| to (1 + alpha)|F|
			const Real kEff = (1 + damping) * k[i];
			if (massScaling) m[i] = 0.25 * kEff * (dt / massSafety) * (dt / massSafety);
			dtMin = std::min(dtMin, 2 * std::sqrt(m[i] / kEff));
			total += m[i];
		}
		c.nodeMass          = m;
		cr.body->state->mass = total;
		if (c.nodeForce.size() != size_t(nn)) c.nodeForce.assign(nn, Vector2r::Zero());
		if (c.stress.size() != size_t(c.nVertices())) c.stress.assign(c.nVertices(), Vector3r::Zero());
		if (c.triangleAngle.size() != size_t(c.nVertices())) c.triangleAngle.assign(c.nVertices(), 0);
	}
	criticalDt = dtMin;
	massDt     = dt;
	nCells     = long(cells.size());
	if (!massScaling && dt > dtSafety * criticalDt) {
		std::ostringstream o;
		o << "VgcmIntegrator: O.dt = " << dt << " is above dtSafety x critical step = " << dtSafety << " x " << criticalDt
		  << " (real masses, no mass scaling): the explicit scheme would be unstable. Lower O.dt or set massScaling=True.";
		throw std::runtime_error(o.str());
	}
}

void VgcmIntegrator::action()
{
	// masses follow the stiffness: recompute when contacts are created, erased or broken
	long changes = long(scene->interactions->size());
	for (const auto& e : scene->engines)
		if (auto* loop = dynamic_cast<InteractionLoop*>(e.get()))
			for (const auto& f : loop->lawDispatcher->functors)
				if (auto* law = dynamic_cast<Law2_VgcmGeom_VgcmPhys_Vgcm*>(f.get())) changes += 1000003L * law->stiffnessChanges.get();
	const auto cells = cellsOf(scene);
	if (massDt != scene->dt || nCells != long(cells.size()) || changes != stiffnessSignature) {
		refreshMasses();
		stiffnessSignature = changes;
	}
	scene->forces.sync();
	const Real        dt = scene->dt, alpha = damping;
	std::vector<Real> ek(cells.size(), 0), ee(cells.size(), 0), wd(cells.size(), 0);
	std::atomic<long> bad(-1);
#ifdef YADE_OPENMP
#pragma omp parallel for schedule(static)
#endif
	for (long ic = 0; ic < long(cells.size()); ic++) {
		const CellRef& cr = cells[ic];
		VgcmCell&      c  = *cr.cell;
		State&         st = *cr.body->state;
		if (!c.flexible) { // rigid cell: x, y, theta from O.forces
			const Vector3r F = scene->forces.getForce(cr.body->id), T = scene->forces.getTorque(cr.body->id);
			if (cr.body->isDynamic()) {
				for (int a = 0; a < 2; a++) {
					if (st.blockedDOFs & (a == 0 ? State::DOF_X : State::DOF_Y)) continue;
					wd[ic] += stepVelocity(st.vel[a], F[a], st.mass, alpha, dt);
				}
				if (!(st.blockedDOFs & State::DOF_RZ)) wd[ic] += stepVelocity(st.angVel[2], T[2], st.inertia[2], alpha, dt);
			}
			st.vel[2] = st.angVel[0] = st.angVel[1] = 0;
			st.pos += st.vel * dt;
			st.ori = Quaternionr(AngleAxisr(st.angVel[2] * dt, Vector3r::UnitZ())) * st.ori;
			st.ori.normalize();
			ek[ic] = 0.5 * st.mass * st.vel.squaredNorm() + 0.5 * st.inertia[2] * st.angVel[2] * st.angVel[2];
			if (!st.pos.allFinite()) bad = cr.body->id;
			continue;
		}
		// flexible cell: (F6) F = F_ext + F_contact + F_internal on each node
		const int   nv = c.nVertices(), nn = nv + 1;
		const auto& refs = c.triangleRefs();
		for (int i = 0; i < nn; i++)
			c.nodeForce[i] = c.nodeExtForce.empty() ? Vector2r::Zero() : c.nodeExtForce[i];
		forEachContact(*cr.body, [&](const VgcmGeom& g, const VgcmPhys& p, bool isA) { // (F23, F24)
			int n[3];
			c.triangleNodes(isA ? g.triA : g.triB, n[0], n[1], n[2]);
			const auto& N = isA ? g.shapeA : g.shapeB;
			for (size_t j = 0; j < p.pointForce.size(); j++) {
				const Vector2r F = isA ? Vector2r(-p.pointForce[j]) : p.pointForce[j];
				for (int a = 0; a < 3; a++)
					c.nodeForce[n[a]] += N[j][a] * F;
			}
		});
		for (int t = 0; t < nv; t++) {
			int a, b, d;
			c.triangleNodes(t, a, b, d);
			const auto r = vgcm::cstForces(
			        c.nodes[a], c.nodes[b], c.nodes[d], refs[t], cr.mat->feYoung, cr.mat->fePoisson, cr.mat->thickness, c.nodeForce[a], c.nodeForce[b], c.nodeForce[d]);
			c.stress[t]        = r.stress;
			c.triangleAngle[t] = r.angle;
			ee[ic] += r.energy;
		}
		// (F1, F3) damped centred differences per node and component
		for (int i = 0; i < nn; i++) {
			const int blocked = c.nodeBlocked.empty() ? 0 : c.nodeBlocked[i];
			Vector2r& v       = c.nodeVel[i];
			const Vector2r vOld = v;
			for (int a = 0; a < 2; a++)
				if (!(blocked & (1 << a))) wd[ic] += stepVelocity(v[a], c.nodeForce[i][a], c.nodeMass[i], alpha, dt);
			c.nodes[i] += v * dt;
			ek[ic] += 0.5 * c.nodeMass[i] * vOld.dot(v);
		}
		const Vector2r x = c.circleCenter(), v = c.nodeVel[nv];
		st.pos = Vector3r(x[0], x[1], 0);
		st.vel = Vector3r(v[0], v[1], 0);
		c.elasticEnergy = ee[ic];
		c.kineticEnergy = ek[ic];
		if (!x.allFinite()) bad = cr.body->id;
	}
	kinetic = elastic = 0;
	for (size_t ic = 0; ic < cells.size(); ic++) { // serial sums: same numbers for any thread count
		kinetic += ek[ic];
		elastic += ee[ic];
		dampingWork += wd[ic];
	}
	if (bad >= 0) {
		std::ostringstream o;
		o << "VgcmIntegrator: body " << long(bad) << " has a non-finite position at iteration " << scene->iter
		  << ": the run is unstable (O.dt = " << dt << ", critical step " << criticalDt << ", massScaling " << massScaling << ")";
		throw std::runtime_error(o.str());
	}
}

} // namespace yade
