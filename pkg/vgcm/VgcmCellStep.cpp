// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — the step of one cell (formulation §5-7): VgcmCellStep.hpp's arithmetic on YADE's cells,
// as VgcmIntegrator's parallel loop calls it (each cell writes only its own nodes and state).
#include "VgcmCellStep.hpp"
#include "VgcmIntegrator.hpp"
#include <core/Scene.hpp>

namespace yade {

Vector3r VgcmIntegrator::stepRigidCell(const CellRef& cr, const std::vector<vgcm::ContactSide>& contacts, vgcm::CellReport& report) const
{
	// (formulation §5) the resultant and moment about the centre of the contact points, plus O.forces (external)
	State&   st     = *cr.body->state;
	Vector2r force  = Vector2r::Zero();
	Real     moment = 0;
	for (const auto& cs : contacts) {
		for (int j = 0; j < cs.nPoints; j++) {
			const Vector2r F  = cs.force(j);
			const Vector2r r0 = cs.x(j) - Vector2r(st.pos[0], st.pos[1]);
			force += F;
			moment += r0[0] * F[1] - r0[1] * F[0];
		}
		cs.addSums(report.contactForce, report.contactSprings);
	}
	if (!vgcm::finiteSum(st.pos[0], st.pos[1], st.vel[0], st.vel[1], st.angVel[2])) report.nonFiniteBefore = -1; // as it came in
	const Real     dt = scene->dt, alpha = damping;
	const Vector3r Fe = scene->forces.getForce(cr.body->id), Te = scene->forces.getTorque(cr.body->id);
	const Vector3r F = Fe + Vector3r(force[0], force[1], 0);
	const Vector3r T = Te + Vector3r(0, 0, moment);
	if (cr.body->isDynamic()) { // (F1) per free translational component, (F2) the rotation
		Vector2r fFree = Vector2r::Zero();
		for (int a = 0; a < 2; a++) {
			if (st.blockedDOFs & (a == 0 ? State::DOF_X : State::DOF_Y)) continue;
			report.dampingWork += vgcm::stepVelocity(st.vel[a], F[a], st.mass, alpha, dt);
			fFree[a] = F[a];
		}
		report.freeForce = fFree.norm();
		if (!(st.blockedDOFs & State::DOF_RZ)) report.dampingWork += vgcm::stepVelocity(st.angVel[2], T[2], st.inertia[2], alpha, dt);
	}
	st.vel[2] = st.angVel[0] = st.angVel[1] = 0; // in the plane: x, y, theta about z
	st.pos += st.vel * dt;
	st.ori = Quaternionr(AngleAxisr(st.angVel[2] * dt, Vector3r::UnitZ())) * st.ori;
	st.ori.normalize();
	report.kinetic = report.halfStepKinetic = 0.5 * st.mass * st.vel.squaredNorm() + 0.5 * st.inertia[2] * st.angVel[2] * st.angVel[2];
	if (!vgcm::finiteSum(st.pos[0], st.pos[1], st.vel[0], st.vel[1], st.angVel[2])) report.nonFiniteAfter = -1;
	return Vector3r(force[0], force[1], moment);
}

void VgcmIntegrator::stepFlexibleCell(const CellRef& cr, const std::vector<vgcm::ContactSide>& contacts, vgcm::CellReport& report) const
{
	// (F6) F = F_ext + F_contact + F_internal on each node
	VgcmCell&   c  = *cr.cell;
	const int   nv = c.nVertices(), nn = nv + 1;
	const auto& refs = c.triangleRefs();
	for (int i = 0; i < nn; i++)
		c.nodeForce[i] = c.nodeExtForce.empty() ? Vector2r::Zero() : c.nodeExtForce[i];
	for (const auto& cs : contacts) { // (F23, F24)
		int n[3];
		c.triangleNodes(cs.triangle, n[0], n[1], n[2]);
		for (int j = 0; j < cs.nPoints; j++)
			vgcm::spreadPointForce(c.nodeForce, n, cs.N(j), cs.force(j));
		cs.addSums(report.contactForce, report.contactSprings);
	}
	const Real E = cr.mat->feYoung, nu = cr.mat->fePoisson, th = cr.mat->thickness;
	for (int t = 0; t < nv; t++) { // (F6, §6) co-rotational CST internal forces
		int a, b, d;
		c.triangleNodes(t, a, b, d);
		const auto r = vgcm::cstForces(c.nodes[a], c.nodes[b], c.nodes[d], refs[t], E, nu, th, c.nodeForce[a], c.nodeForce[b], c.nodeForce[d]);
		c.stress[t]  = r.stress;
		report.elastic += r.energy;
	}
	// (F1, F3, F4) damped centred differences per node and component
	const Real dt = scene->dt, alpha = damping;
	const bool anyBlocked = !c.nodeBlocked.empty();
	for (int i = 0; i < nn; i++)
		vgcm::stepNode(i, c.nodes[i], c.nodeVel[i], c.nodeForce[i], c.nodeMass[i], anyBlocked ? c.nodeBlocked[i] : 0, alpha, dt, report);
	// the body's state follows the generating circle, which moves with the inner node (formulation §1)
	const Vector2r x = c.circleCenter(), v = c.nodeVel[nv];
	cr.body->state->pos = Vector3r(x[0], x[1], 0);
	cr.body->state->vel = Vector3r(v[0], v[1], 0);
	c.elasticEnergy     = report.elastic;
	c.kineticEnergy     = report.kinetic;
}

} // namespace yade
