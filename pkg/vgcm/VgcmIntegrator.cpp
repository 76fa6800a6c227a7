// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — VgcmIntegrator.
#include "VgcmIntegrator.hpp"
#include "VgcmKeptError.hpp"
#include "VgcmLaw.hpp"
#include "VgcmMat.hpp"
#include <core/Interaction.hpp>
#include <core/InteractionContainer.hpp>
#include <core/InteractionLoop.hpp>
#include <core/Scene.hpp>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace yade {
YADE_PLUGIN((VgcmIntegrator));
CREATE_LOGGER(VgcmIntegrator);

namespace {
	using CellRef = VgcmIntegrator::CellRef;
	// the VGCM cells of the scene; class-index tests instead of dynamic_cast (this runs every step)
	std::vector<CellRef> cellsOf(Scene* scene)
	{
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

	// calls f(law) for every VGCM law functor of the scene's InteractionLoops
	template <class F> void forEachLaw(Scene* scene, F&& f)
	{
		for (const auto& e : scene->engines)
			if (auto* loop = dynamic_cast<InteractionLoop*>(e.get()))
				for (const auto& g : loop->lawDispatcher->functors)
					if (auto* law = dynamic_cast<Law2_VgcmGeom_VgcmPhys_Vgcm*>(g.get())) f(*law);
	}
	// calls f(ip2) for every VGCM Ip2 functor of the scene's InteractionLoops
	template <class F> void forEachIp2(Scene* scene, F&& f)
	{
		for (const auto& e : scene->engines)
			if (auto* loop = dynamic_cast<InteractionLoop*>(e.get()))
				for (const auto& g : loop->physDispatcher->functors)
					if (auto* ip2 = dynamic_cast<Ip2_VgcmMat_VgcmMat_VgcmPhys*>(g.get())) f(*ip2);
	}

	// calls f(geom, phys, isA) for every real VGCM contact of body b (isA: b is the contact's body 1)
	template <class F> void forEachContact(const Body& b, F&& f)
	{
		for (const auto& kv : b.intrs) {
			const Interaction* I = kv.second.get();
			if (!I->isReal() || I->geom->getClassIndex() != VgcmGeom::getClassIndexStatic()
			    || I->phys->getClassIndex() != VgcmPhys::getClassIndexStatic())
				continue;
			f(*static_cast<const VgcmGeom*>(I->geom.get()), *static_cast<const VgcmPhys*>(I->phys.get()), I->getId1() == b.id);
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

namespace {
	// factor on a rigid body's velocity keeping its momentum when the mass goes from m0 to m1 (blocked
	// components keep their prescribed velocity: the factor is applied to the free ones only)
	Vector3r keepMomentum(unsigned blocked, Real m0, Real m1)
	{
		const Real f = m0 / m1;
		return Vector3r((blocked & State::DOF_X) ? 1 : f, (blocked & State::DOF_Y) ? 1 : f, 1);
	}
}

void VgcmIntegrator::refreshMasses() { refreshMasses(false); }

void VgcmIntegrator::refreshMasses(bool lowerDt)
{
	if (!(damping >= 0 && damping < 1)) throw std::invalid_argument("VgcmIntegrator.damping must lie in [0, 1), got " + std::to_string(damping));
	if (!(massSafety > 0 && massSafety <= 1)) throw std::invalid_argument("VgcmIntegrator.massSafety must lie in (0, 1], got " + std::to_string(massSafety));
	if (!(blowupFactor > 1)) throw std::invalid_argument("VgcmIntegrator.blowupFactor must be > 1, got " + std::to_string(blowupFactor));
	if (!(blowupWindow >= 0)) throw std::invalid_argument("VgcmIntegrator.blowupWindow must be >= 0 (0: no energy check), got " + std::to_string(blowupWindow));
	if (!(dtSafety > 0 && dtSafety <= 1)) throw std::invalid_argument("VgcmIntegrator.dtSafety must lie in (0, 1], got " + std::to_string(dtSafety));
	if (!(minEdgeRatio >= 0 && minEdgeRatio < 1))
		throw std::invalid_argument("VgcmIntegrator.minEdgeRatio must lie in [0, 1) (0: no check), got " + std::to_string(minEdgeRatio));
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
				for (size_t j = 0; j < p.nPoints(); j++) {
					const Real kj = 2 * (1 + p.eta) * p.pt.at(j, VgcmPhys::KN);
					kt += kj;
					kr += kj * (g.point(j) - Vector2r(cr.body->state->pos[0], cr.body->state->pos[1])).squaredNorm();
				}
			});
			if (kt > 0 && cr.body->isDynamic()) {
				const Real f = 0.25 * (1 + damping) * (dt / massSafety) * (dt / massSafety);
				if (massScaling) { // momentum kept: v m_old / m_new (a heavier mass must not add kinetic energy)
					State& st = *cr.body->state;
					if (st.mass > 0 && f * kt > 0) st.vel = st.vel.cwiseProduct(keepMomentum(st.blockedDOFs, st.mass, f * kt));
					if (st.inertia[2] > 0 && f * kr > 0 && !(st.blockedDOFs & State::DOF_RZ)) st.angVel[2] *= st.inertia[2] / (f * kr);
					st.mass       = f * kt;
					st.inertia[2] = f * kr;
				}
				dtMin = std::min(dtMin, 2 * std::sqrt(cr.body->state->mass / ((1 + damping) * kt)));
				if (kr > 0) dtMin = std::min(dtMin, 2 * std::sqrt(cr.body->state->inertia[2] / ((1 + damping) * kr)));
			}
			continue;
		}
		if (massScaling) checkEdges(cr);
		const int   nn   = c.nVertices() + 1;
		const auto& sums = c.nodeSums(cr.mat->feYoung, cr.mat->fePoisson, cr.mat->thickness); // (F26) inner elements, cached
		std::vector<Real> m(nn), k(sums.k);
		for (int i = 0; i < nn; i++)
			m[i] = cr.mat->density * cr.mat->thickness * sums.area[i]; // lumped
		// (F26) contacts: 2 (sum_J k_n^J + k_s^J) |N_i^J| on the nodes of the triangle holding the points
		forEachContact(*cr.body, [&](const VgcmGeom& g, const VgcmPhys& p, bool isA) {
			int n[3];
			c.triangleNodes(isA ? g.triA : g.triB, n[0], n[1], n[2]);
			for (size_t j = 0; j < p.nPoints(); j++)
				for (int a = 0; a < 3; a++)
					k[n[a]] += 2 * (1 + p.eta) * p.pt.at(j, VgcmPhys::KN) * std::abs(g.shape(j, isA)[a]);
		});
		Real total = 0;
		for (int i = 0; i < nn; i++) {
			// (F25) m = 0.25 K_t (dt = 1, s = 1, alpha = 0); the local damping can raise |F| to (1 + alpha)|F|
			const Real kEff = (1 + damping) * k[i];
			if (massScaling) m[i] = 0.25 * kEff * (dt / massSafety) * (dt / massSafety);
			dtMin = std::min(dtMin, 2 * std::sqrt(m[i] / kEff));
			total += m[i];
		}
		if (massScaling && c.nodeMass.size() == size_t(nn)) // momentum kept on the free components (F25 masses changed)
			for (int i = 0; i < nn; i++) {
				const int blocked = c.nodeBlocked.empty() ? 0 : c.nodeBlocked[i];
				if (!(c.nodeMass[i] > 0) || c.nodeMass[i] == m[i]) continue;
				for (int a = 0; a < 2; a++)
					if (!(blocked & (1 << a))) c.nodeVel[i][a] *= c.nodeMass[i] / m[i];
			}
		c.nodeMass          = m;
		cr.body->state->mass = total;
		if (c.nodeForce.size() != size_t(nn)) c.nodeForce.assign(nn, Vector2r::Zero());
		if (c.stress.size() != size_t(c.nVertices())) c.stress.assign(c.nVertices(), Vector3r::Zero());
	}
	criticalDt  = dtMin;
	massDt      = dt;
	createdSeen = contactsCreated();
	nCells     = long(cells.size());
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

long VgcmIntegrator::contactsCreated() const
{
	long n = 0;
	forEachIp2(scene, [&](const Ip2_VgcmMat_VgcmMat_VgcmPhys& ip2) { n += ip2.getCreated(); });
	return n;
}

long VgcmIntegrator::contactsEnded() const
{
	long n = 0;
	forEachLaw(scene, [&](Law2_VgcmGeom_VgcmPhys_Vgcm& law) { n += law.ended.get(); });
	return n;
}

const std::vector<VgcmIntegrator::ContactSide>& VgcmIntegrator::contactsOf(const Body& b, long created, long ended)
{
	// valid while no contact began (Ip2 count) or ended (law count; YADE resets such interactions) and the body's
	// interaction map kept its size (Python or the collider erased none)
	CellContacts& cc = contactCache[size_t(b.id)];
	if (cc.created == created && cc.ended == ended && cc.intrs == b.intrs.size()) return cc.sides;
	cc.sides.clear();
	for (const auto& kv : b.intrs) {
		const Interaction* I = kv.second.get();
		if (!I->isReal() || I->geom->getClassIndex() != VgcmGeom::getClassIndexStatic()
		    || I->phys->getClassIndex() != VgcmPhys::getClassIndexStatic())
			continue;
		const auto& g   = *static_cast<const VgcmGeom*>(I->geom.get());
		const auto& p   = *static_cast<const VgcmPhys*>(I->phys.get());
		const bool  isA = I->getId1() == b.id;
		cc.sides.push_back({ I->geom, I->phys, g.pt.data.data(), p.pt.data.data(), int(p.nPoints()), isA ? g.triA : g.triB, isA });
	}
	cc.created = created;
	cc.ended   = ended;
	cc.intrs   = b.intrs.size();
	return cc.sides;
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
	const long created = contactsCreated();
	if (massDt != scene->dt || nCells != long(cells.size())) refreshMasses(false);
	else if (createdSeen >= 0 && created != createdSeen) refreshMasses(adaptDt);
	createdSeen      = created;
	const long ended = contactsEnded();
	if (contactCache.size() != scene->bodies->size()) contactCache.assign(scene->bodies->size(), CellContacts());
	scene->forces.sync();
	const Real        dt = scene->dt, alpha = damping;
	// per-cell results of the parallel loop (scratch kept between steps: no allocation per step)
	const size_t nc = cells.size();
	auto&        S  = scratch;
	for (auto* v : { &S.ek, &S.ep, &S.ee, &S.wd, &S.fu, &S.torque, &S.fc, &S.es })
		v->assign(nc, 0);
	S.badNode.assign(nc, -2);  // after the step: -2 finite; -1 the rigid body; >= 0 that node
	S.badStart.assign(nc, -2); // the same before the step (e.g. a state set from Python), checked in the update loops
	                           // below as each node is read (no extra pass)
	S.force.assign(nc, Vector2r::Zero()); // rigid cells: resultant and moment of the contact points
	auto &ek = S.ek, &ep = S.ep, &ee = S.ee, &wd = S.wd, &fu = S.fu, &contactTorque = S.torque;
	auto &forceSum = S.fc, &springSum = S.es; // per cell: |F| and spring energy of its contacts as body 1
	auto &badNode = S.badNode, &badStart = S.badStart;
	auto& contactForce = S.force;
#ifdef YADE_OPENMP
#pragma omp parallel for schedule(static)
#endif
	for (long ic = 0; ic < long(cells.size()); ic++) {
		const CellRef& cr = cells[ic];
		VgcmCell&      c  = *cr.cell;
		State&         st = *cr.body->state;
		if (!c.flexible) { // rigid cell: x, y, theta from the contact points (formulation §5) and O.forces (external)
			Vector2r fc = Vector2r::Zero();
			Real     tc = 0;
			for (const auto& cs : contactsOf(*cr.body, created, ended)) {
				for (int j = 0; j < cs.np; j++) {
					const Vector2r F  = cs.force(j);
					const Vector2r r0 = cs.x(j) - Vector2r(st.pos[0], st.pos[1]);
					fc += F;
					tc += r0[0] * F[1] - r0[1] * F[0];
				}
				cs.addSums(forceSum[ic], springSum[ic]);
			}
			if (!std::isfinite(st.pos[0] + st.pos[1] + st.vel[0] + st.vel[1] + st.angVel[2])) badStart[ic] = -1; // as it came in
			contactForce[ic]     = fc;
			contactTorque[ic]    = tc;
			const Vector3r Fe    = scene->forces.getForce(cr.body->id), Te = scene->forces.getTorque(cr.body->id);
			const Vector3r F     = Fe + Vector3r(fc[0], fc[1], 0);
			const Vector3r T     = Te + Vector3r(0, 0, tc);
			if (cr.body->isDynamic()) {
				Vector2r fFree = Vector2r::Zero();
				for (int a = 0; a < 2; a++) {
					if (st.blockedDOFs & (a == 0 ? State::DOF_X : State::DOF_Y)) continue;
					wd[ic] += stepVelocity(st.vel[a], F[a], st.mass, alpha, dt);
					fFree[a] = F[a];
				}
				fu[ic] = fFree.norm();
				if (!(st.blockedDOFs & State::DOF_RZ)) wd[ic] += stepVelocity(st.angVel[2], T[2], st.inertia[2], alpha, dt);
			}
			st.vel[2] = st.angVel[0] = st.angVel[1] = 0;
			st.pos += st.vel * dt;
			st.ori = Quaternionr(AngleAxisr(st.angVel[2] * dt, Vector3r::UnitZ())) * st.ori;
			st.ori.normalize();
			ek[ic] = ep[ic] = 0.5 * st.mass * st.vel.squaredNorm() + 0.5 * st.inertia[2] * st.angVel[2] * st.angVel[2];
			if (!(std::isfinite(st.pos[0] + st.pos[1] + st.vel[0] + st.vel[1] + st.angVel[2]))) badNode[ic] = -1;
			continue;
		}
		// flexible cell: (F6) F = F_ext + F_contact + F_internal on each node
		const int   nv = c.nVertices(), nn = nv + 1;
		const auto& refs = c.triangleRefs();
		for (int i = 0; i < nn; i++)
			c.nodeForce[i] = c.nodeExtForce.empty() ? Vector2r::Zero() : c.nodeExtForce[i];
		for (const auto& cs : contactsOf(*cr.body, created, ended)) { // (F23, F24)
			int n[3];
			c.triangleNodes(cs.tri, n[0], n[1], n[2]);
			for (int j = 0; j < cs.np; j++) {
				const Vector2r F = cs.force(j);
				const Real*    N = cs.N(j);
				for (int a = 0; a < 3; a++)
					c.nodeForce[n[a]] += N[a] * F;
			}
			cs.addSums(forceSum[ic], springSum[ic]);
		}
		const Real E = cr.mat->feYoung, nu = cr.mat->fePoisson, th = cr.mat->thickness;
		for (int t = 0; t < nv; t++) { // (F2) co-rotational CST internal forces
			int a, b, d;
			c.triangleNodes(t, a, b, d);
			const auto r = vgcm::cstForces(c.nodes[a], c.nodes[b], c.nodes[d], refs[t], E, nu, th, c.nodeForce[a], c.nodeForce[b], c.nodeForce[d]);
			c.stress[t]  = r.stress;
			ee[ic] += r.energy;
		}
		// (F1, F3) damped centred differences per node and component
		const bool anyBlocked = !c.nodeBlocked.empty();
		for (int i = 0; i < nn; i++) {
			const int      blocked = anyBlocked ? c.nodeBlocked[i] : 0;
			Vector2r&      v       = c.nodeVel[i];
			const Vector2r vOld    = v;
			if (!std::isfinite(c.nodes[i][0] + c.nodes[i][1] + v[0] + v[1]) && badStart[ic] == -2) badStart[ic] = i; // as it came in
			Vector2r       fFree   = Vector2r::Zero();
			for (int a = 0; a < 2; a++)
				if (!(blocked & (1 << a))) {
					wd[ic] += stepVelocity(v[a], c.nodeForce[i][a], c.nodeMass[i], alpha, dt);
					fFree[a] = c.nodeForce[i][a];
				}
			fu[ic] += fFree.norm();
			c.nodes[i] += v * dt;
			ek[ic] += 0.5 * c.nodeMass[i] * vOld.dot(v);
			ep[ic] += 0.5 * c.nodeMass[i] * v.squaredNorm();
			if (!std::isfinite(c.nodes[i][0] + c.nodes[i][1] + v[0] + v[1]) && badNode[ic] == -2) badNode[ic] = i;
		}
		const Vector2r x = c.circleCenter(), v = c.nodeVel[nv];
		st.pos          = Vector3r(x[0], x[1], 0);
		st.vel          = Vector3r(v[0], v[1], 0);
		c.elasticEnergy = ee[ic];
		c.kineticEnergy = ek[ic];
	}
	// the rigid cells' contact resultants into O.forces (serial: YADE's parallel ForceContainer shares a cache line
	// between threads on every add), so that O.forces shows the whole force after the step
	// (flexible cells leave both zero: their VgcmCell, out of the cache by now, is not read here)
	for (size_t ic = 0; ic < cells.size(); ic++)
		if (contactForce[ic] != Vector2r::Zero() || contactTorque[ic] != 0) {
			scene->forces.addForce(cells[ic].body->id, Vector3r(contactForce[ic][0], contactForce[ic][1], 0));
			scene->forces.addTorque(cells[ic].body->id, Vector3r(0, 0, contactTorque[ic]));
		}
	scene->forces.sync(); // moves them out of the per-thread buffers, which ForceResetter leaves to sync() to clear
	Real kin = 0, el = 0, damp = 0, free = 0, contact = 0, springs = 0; // locals: the compiler keeps them in registers
	for (size_t ic = 0; ic < nc; ic++) { // serial sums: same numbers for any thread count
		kin += ek[ic];
		el += ee[ic];
		damp += wd[ic];
		free += fu[ic];
		contact += forceSum[ic];
		springs += springSum[ic];
	}
	kinetic = kin;
	elastic = el;
	dampingWork += damp;
	unbalanced  = contact > 0 ? free / contact : 0;
	// a non-finite state is named where it was before the step, before the contacts and nodes it spread to
	for (size_t ic = 0; ic < cells.size(); ic++)
		if (badStart[ic] != -2) throwNonFinite(cells[ic], badStart[ic], "at the start of iteration");
	checkContacts();
	for (size_t ic = 0; ic < cells.size(); ic++)
		if (badNode[ic] != -2) throwNonFinite(cells[ic], badNode[ic], "at iteration");
	checkEnergy(cells, ep, springs);
}

void VgcmIntegrator::throwNonFinite(const CellRef& cr, int node, const char* when)
{
	std::ostringstream o;
	o << "VgcmIntegrator: body " << cr.body->id;
	if (node >= 0) o << " (node " << node << ")";
	o << " has a non-finite position or velocity " << when << " " << scene->iter << ": the run is unstable (O.dt = " << scene->dt
	  << ", critical step " << criticalDt << ", massScaling " << massScaling << ")";
	throw std::runtime_error(o.str());
}

void VgcmIntegrator::checkContacts()
{
	forEachLaw(scene, [&](Law2_VgcmGeom_VgcmPhys_Vgcm& law) {
		Body::id_t i1, i2;
		if (!law.firstNonFinite(i1, i2)) return;
		std::ostringstream o;
		o << "VgcmIntegrator: the contact (" << i1 << ", " << i2 << ") has a non-finite force at iteration " << scene->iter
		  << ": the run is unstable (O.dt = " << scene->dt << ", critical step " << criticalDt << ", massScaling " << massScaling << ")";
		throw std::runtime_error(o.str());
	});
}

void VgcmIntegrator::checkEnergy(const std::vector<CellRef>& cells, const std::vector<Real>& ek, Real springs)
{
	// energy blow-up: the mechanical energy (kinetic sum 1/2 m |v|^2, mesh and contact springs) grew geometrically,
	// by blowupFactor^(1/4) in each quarter of the last blowupWindow steps. Loading only adds the work of the
	// boundaries, cracks, friction and damping take energy out: an unstable mode is the only thing that multiplies it
	// (a motion started from rest, a loading ramp or a crack burst does not keep doing so).
	if (blowupWindow <= 0) return;
	Real kin = 0;
	for (Real e : ek)
		kin += e;
	const Real total = kin + elastic + springs;
	const long w     = 4 * ((blowupWindow + 3) / 4);
	if (energyHistory.size() != size_t(w)) energyHistory.assign(w, -1);
	const long n     = long(scene->iter);
	Real&      slot  = energyHistory[size_t(n % w)]; // holds the value of step n - w
	const Real quart = std::pow(blowupFactor, 0.25);
	bool       grows = true;
	Real       next  = total;
	for (long q = 1; q <= 4 && grows; q++) {
		const Real prev = q == 4 ? slot : energyHistory[size_t((n - q * w / 4) % w)];
		grows           = prev > 0 && next > quart * prev;
		next            = prev;
	}
	const Real old = slot;
	slot           = total;
	if (!grows) return;
	const size_t       worst = size_t(std::max_element(ek.begin(), ek.end()) - ek.begin());
	std::ostringstream o;
	o << "VgcmIntegrator: the mechanical energy grew geometrically from " << old << " J to " << total << " J (kinetic " << kin
	  << ", mesh " << elastic << ", contacts " << springs << ") over the last " << w << " steps (blowupFactor = " << blowupFactor
	  << ") at iteration " << scene->iter << ": the run is unstable; the most energetic body is " << cells[worst].body->id
	  << " (O.dt = " << scene->dt << ", critical step " << criticalDt << ", massScaling " << massScaling << ")";
	throw std::runtime_error(o.str());
}

} // namespace yade
