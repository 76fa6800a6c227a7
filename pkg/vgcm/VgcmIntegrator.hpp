// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — explicit integration of VGCM2D cells (formulation §6, §7): the inner
// mesh forces of flexible cells, local non-viscous damping (F3-F5), centred
// differences, and Gershgorin mass scaling (F25, F26) or real masses with a
// checked critical step.
#pragma once
#include "VgcmCell.hpp"
#include "VgcmMat.hpp"
#include "VgcmContact.hpp"
#include <core/GlobalEngine.hpp>

namespace yade {

class VgcmIntegrator : public GlobalEngine {
public:
	struct CellRef {
		Body*     body;
		VgcmCell* cell;
		VgcmMat*  mat;
	};
	void action() override; // step() recording an error's message in lastError
	void step();
	//! recompute node masses (scaled or real) and the critical step; throws if O.dt is above it
	void refreshMasses();
	//! the same; lowerDt: without mass scaling, lower O.dt instead of stopping when the critical step fell (new contacts)
	void refreshMasses(bool lowerDt);
	//! mass scaling: refuse a flexible cell with an edge shorter than minEdgeRatio x its circle diameter
	void checkEdges(const CellRef& cr) const;
	//! stop naming the body (and node) whose position or velocity is not finite
	void throwNonFinite(const CellRef& cr, int node, const char* when);
	//! contacts created so far by the scene's Ip2_VgcmMat_VgcmMat_VgcmPhys functors
	long contactsCreated() const;
	//! circle contacts ended so far by the scene's Law2_VgcmGeom_VgcmPhys_Vgcm functors
	long contactsEnded() const;
	//! one side of a real contact, as the node-force gather needs it (F23, F24)
	struct ContactSide {
		shared_ptr<IGeom> geom; // held: the raw pointers below stay valid
		shared_ptr<IPhys> phys;
		const Real*       g;   // the contact's point records (VgcmGeom, VgcmPhys)
		const Real*       p;
		int               np, tri;
		bool              isA;
		//! shape-function values of point j in the side's triangle (flexible side)
		const Real* N(int j) const { return g + j * VgcmGeom::STRIDE + (isA ? VgcmGeom::NA : VgcmGeom::NB); }
		//! the force of point j on this side (the law stores the one on body 2)
		Vector2r force(int j) const
		{
			const Real* F = p + j * VgcmPhys::STRIDE + VgcmPhys::F;
			return isA ? Vector2r(-F[0], -F[1]) : Vector2r(F[0], F[1]);
		}
		//! body 1's side adds |F| and the spring energy F_N^2/2k_n + F_S^2/2k_s of each point, once per contact, in
		//! the cell's fixed order: the same sums whichever thread computed the contact (the law ran on any)
		void addSums(Real& fsum, Real& esum) const
		{
			if (!isA) return;
			const Real ie = vgcm::invEta(*static_cast<const VgcmPhys*>(phys.get())); // read now: Python may change eta
			for (int j = 0; j < np; j++) {
				const Real* q = p + j * VgcmPhys::STRIDE;
				fsum += Vector2r(q[VgcmPhys::F], q[VgcmPhys::F + 1]).norm();
				esum += vgcm::springEnergy(q, ie);
			}
		}
		//! position of point j (rigid side: the moment arm)
		Vector2r x(int j) const
		{
			const Real* X = g + j * VgcmGeom::STRIDE + VgcmGeom::X;
			return Vector2r(X[0], X[1]);
		}
	};
	struct CellContacts {
		std::vector<ContactSide> sides;
		long                     created = -1, ended = -1;
		size_t                   intrs   = 0;
	};
	std::vector<CellContacts> contactCache; // not serialized: per body id, rebuilt when contacts begin or end
	//! the real contacts of a cell (cached)
	const std::vector<ContactSide>& contactsOf(const Body& b, long created, long ended);
	long createdSeen = -1; // not serialized: contactsCreated() when the masses were last checked
	//! stop with the contact's ids if the law met a non-finite force
	void checkContacts();
	//! stop if the mechanical energy blew up (blowupFactor over blowupWindow steps)
	void checkEnergy(const std::vector<CellRef>& cells, const std::vector<Real>& ek, Real springs);
	std::vector<Real> energyHistory; // not serialized: the last blowupWindow mechanical energies
	struct Scratch {                 // not serialized: per-cell results of one step, kept to avoid allocations
		std::vector<Real>     ek, ep, ee, wd, fu, torque, fc, es; // fc, es: |F| and spring energy of the contacts
		std::vector<int>      badNode, badStart;
		std::vector<Vector2r> force;
	} scratch;

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(VgcmIntegrator, GlobalEngine,
		"Moves VGCM2D cells (:yref:`VgcmCell`), in place of :yref:`NewtonIntegrator`: for flexible cells the "
		"co-rotational constant-strain triangles of the inner mesh (plane stress, :yref:`VgcmMat`), for rigid cells "
		"the forces and torques in ``O.forces``; then local non-viscous damping and explicit centred differences.\n\n"
		"Co-rotational rather than small-strain: fragments rotate as rigid pieces after cracking, and a small-strain "
		"triangle turns a rigid rotation $\\theta$ into a spurious strain $\\approx\\theta^2/2$ (50 MPa at 2.5 degrees "
		"for $E$ = 51.6 GPa). Each triangle's rotation is the polar rotation of its deformation gradient; strain and "
		"stress are small-strain in that frame, so without rotation the forces are exactly $-K_e u$ (tested).\n\n"
		"Damping (F3-F5): $F^d = -\\alpha |F| \\operatorname{sign}(v)$ per component, with $v$ the velocity at the "
		"current time, predicted as $v^{n-1/2} + F\\Delta t/2m$ (as YADE's :yref:`NewtonIntegrator`). Using the stored "
		"half-step velocity $v^{n-1/2}$ instead destabilises the modes near the stability limit, whose velocity "
		"changes sign every step: a free flexible cell at $\\Delta t = 1$ with scaled masses diverged after 504 steps "
		"that way (measured with $s = 1$, no $(1+\\alpha)$ factor; see below).\n\n"
		"Mass scaling (F25, F26): node mass $m = 0.25 (1+\\alpha) K_t (\\Delta t/s)^2$, $K_t$ the Gershgorin row sum of "
		"the node's stiffness (inner elements, and contacts once they act on the node), $s$ = "
		":yref:`massSafety<VgcmIntegrator.massSafety>`. With $\\Delta t = 1$, $s = 1$ and $\\alpha = 0$ this is the "
		"source's $m = 0.25 K_t$. Two corrections, both measured on one free flexible cell at $\\Delta t = 1$: "
		"(i) $s < 1$: at $s = 1$ the highest mode sits on the stability limit $\\omega\\Delta t = 2$ when the "
		"Gershgorin bound is attained (undamped energy +2 % in 20 000 steps); (ii) $(1+\\alpha)$: the local damping "
		"force adds up to $\\alpha|F|$ to a decelerating force, an effective stiffness $(1+\\alpha)K$ "
		"(with $\\alpha = 0.7$ and no such factor the cell diverged after 3 814 steps). Without mass scaling the "
		"masses are real (lumped $\\rho t A/3$) and :yref:`criticalDt<VgcmIntegrator.criticalDt>` "
		"$= \\min 2\\sqrt{m/((1+\\alpha)K_t)}$; a step above :yref:`dtSafety<VgcmIntegrator.dtSafety>` times it "
		"stops the run with an error.",
		((Real,damping,0.7,,"$\\alpha$: local non-viscous damping coefficient (F3), in [0, 1)."))
		((bool,massScaling,true,,"Gershgorin mass scaling for quasi-static runs (formulation §7); False: real masses and a checked time step."))
		((Real,massSafety,0.9,,"Mass scaling: $\\Delta t$ as a fraction $s$ of the Gershgorin critical step, in (0, 1]; $m = 0.25 (1+\\alpha) K_t (\\Delta t/s)^2$."))
		((bool,adaptDt,true,,"Without mass scaling: when new contacts lower the critical step below O.dt / :yref:`dtSafety<VgcmIntegrator.dtSafety>`, O.dt is lowered to 0.9 x dtSafety x the new critical step (the velocities in m/s are kept), as codes with an automatic step do; False: the run stops with an error. An O.dt set too large by the user always stops the run."))
		((Real,dtSafety,0.8,,"Without mass scaling: the largest admissible O.dt as a fraction of :yref:`criticalDt<VgcmIntegrator.criticalDt>`, in (0, 1]."))
		((Real,minEdgeRatio,1e-6,,"Mass scaling: the shortest edge a flexible cell may have, as a fraction of its circle diameter $2R$, in [0, 1) (0: no check). The fan triangle of a shorter edge is a needle whose Gershgorin row, and so the scaled mass of the edge's two nodes, grows as 1/edge: on an 8-cell grid (tests/test_extremes.py) the held specimen settled to a kinetic energy of 7e-11 of the work with an edge of 3.7e-6 x 2R (nodes 2.4e4 x the median mass), but kept 1e-4 at 3.7e-7 and 5e-2 at 1.8e-8 after 30 000 steps. A cell with a shorter edge is refused before the first step, naming it; merge such vertices when generating (``snap``)."))
		((Real,blowupFactor,1e4,,"Stability guard: the run stops with an error if the mechanical energy (kinetic $\\sum \\tfrac12 m |v|^2$, inner meshes, contact springs) grows geometrically by this factor over :yref:`blowupWindow<VgcmIntegrator.blowupWindow>` steps, by its fourth root in each quarter of them: loading adds only the boundaries' work and cracks, friction and damping remove energy, so only an unstable mode multiplies it, > 1."))
		((int,blowupWindow,8,,"Stability guard: steps over which :yref:`blowupFactor<VgcmIntegrator.blowupFactor>` is checked (rounded up to a multiple of 4); 0 disables the energy check (non-finite positions, velocities and contact forces always stop the run). A mode just above the stability limit grows too slowly to be seen and ends as a non-finite value, which is caught."))
		((Real,criticalDt,0,Attr::readonly,"Critical time step $\\min_i 2\\sqrt{m_i/((1+\\alpha)K_{t,i})}$ of the current masses [s]."))
		((Real,unbalanced,0,Attr::readonly,"Unbalanced force ratio of the last step, as YADE's ``unbalancedForce``: $\\sum_i |F_i|$ over the free nodes of flexible cells and the dynamic rigid cells (the undamped resultant of the free components) divided by $\\sum_J |F^{[J]}|$ over all contact points; 0 without contact forces. Quasi-static loading keeps it small (``vgcm.protocols.Loading.servo``)."))
		((Real,kinetic,0,Attr::readonly,"Kinetic energy $\\sum \\tfrac12 m\\, v^{n-1/2}\\cdot v^{n+1/2}$ after the last step (with the integrator's masses) [J]; with :yref:`elastic<VgcmIntegrator.elastic>` exactly conserved by the scheme for a linear undamped system."))
		((Real,elastic,0,Attr::readonly,"Elastic energy of the inner meshes at the start of the last step [J]."))
		((Real,dampingWork,0,Attr::readonly,"Work done by the damping forces since the start [J] (<= 0)."))
		((Real,massDt,-1,Attr::readonly,"The O.dt the masses were computed for (internal)."))
		((long,nCells,-1,Attr::readonly,"Number of cells the masses were computed for (internal)."))
		((string,lastError,"",,"The message of the last error that stopped the run in this engine (stability guard, bad input), empty if none; kept because YADE's ``O.run(n, True)`` returns without raising when the engine thread has already stopped on the error before it waits (its ``wait()`` checks the error only if the run is still going): ``vgcm.run`` raises it. Cleared by ``vgcm.run`` before it starts."))
		,
		/* ctor */,
		.def("refreshMasses", static_cast<void (VgcmIntegrator::*)()>(&VgcmIntegrator::refreshMasses), "Recompute the node masses (scaled or real) and :yref:`criticalDt<VgcmIntegrator.criticalDt>` now.")
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(VgcmIntegrator);

} // namespace yade
