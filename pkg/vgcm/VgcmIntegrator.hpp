// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — explicit integration of VGCM2D cells (formulation §6, §7), in place of NewtonIntegrator.
//
// The engine wires five units together, each in its own pair of files:
//   attribute checks      VgcmIntegrator.cpp (validateAttributes)
//   masses, critical step VgcmMass.hpp (the formulas) + VgcmMass.cpp (refreshMasses, checkEdges)
//   contact sides         VgcmContactSides.hpp/.cpp (each cell's contacts, cached)
//   the step of a cell    VgcmCellStep.hpp (damping, centred differences) + VgcmCellStep.cpp (rigid, flexible)
//   stability guard       VgcmGuard.hpp (the tests) + VgcmGuard.cpp (the errors)
#pragma once
#include "VgcmCell.hpp"
#include "VgcmCellStep.hpp"
#include "VgcmContactSides.hpp"
#include "VgcmGuard.hpp"
#include "VgcmMat.hpp"
#include <core/GlobalEngine.hpp>

namespace yade {

class VgcmIntegrator : public GlobalEngine {
public:
	//! a VGCM cell of the scene: its body, shape and material
	struct CellRef {
		Body*     body;
		VgcmCell* cell;
		VgcmMat*  mat;
	};
	//! the VGCM cells of the scene, in body order
	static std::vector<CellRef> cellsOf(Scene* scene);

	void action() override; // step() recording an error's message in lastError
	void step();
	//! throws std::invalid_argument naming the first attribute out of its range
	void validateAttributes() const;

	// masses and the critical step (VgcmMass.cpp)
	//! recompute node masses (scaled or real) and the critical step; throws if O.dt is above it
	void refreshMasses();
	//! the same; lowerDt: without mass scaling, lower O.dt instead of stopping when the critical step fell (new contacts)
	void refreshMasses(bool lowerDt);
	//! mass scaling: refuse a flexible cell with an edge shorter than minEdgeRatio x its circle diameter
	void checkEdges(const CellRef& cr) const;

	// the step of one cell (VgcmCellStep.cpp); `report` gets its diagnostics
	//! rigid cell: x, y, theta from its contact points and O.forces; returns the contact resultant (F_x, F_y, M_z)
	Vector3r stepRigidCell(const CellRef& cr, const std::vector<vgcm::ContactSide>& contacts, vgcm::CellReport& report) const;
	//! flexible cell: node forces (external, contacts, inner mesh), then every node
	void stepFlexibleCell(const CellRef& cr, const std::vector<vgcm::ContactSide>& contacts, vgcm::CellReport& report) const;

	// the stability guard (VgcmGuard.cpp)
	//! stop naming the body (and node) whose position or velocity is not finite
	void throwNonFinite(const CellRef& cr, int node, const char* when) const;
	//! stop with the contact's ids if the law met a non-finite force
	void checkContacts() const;
	//! stop if the mechanical energy blew up (blowupFactor over blowupWindow steps); springs: contact spring energy
	void checkEnergy(const std::vector<CellRef>& cells, Real springs);

	// not serialized: derived from the scene, rebuilt when needed
	vgcm::ContactSideCache contactSides;     // per body: its real contacts, rebuilt when contacts begin or end
	long                   createdSeen = -1; // contacts created (vgcm::contactsCreated) when the masses were last checked
	vgcm::EnergyGuard      energyGuard;      // the last blowupWindow mechanical energies
	//! per-cell results of the last step (kept to avoid allocations)
	std::vector<vgcm::CellReport> reports;
	std::vector<Vector3r>         contactResultants; // rigid cells: (F_x, F_y, M_z) of their contact points

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(VgcmIntegrator, GlobalEngine,
		"Moves VGCM2D cells (:yref:`VgcmCell`) in place of :yref:`NewtonIntegrator` (formulation §6, §7). Each step, for "
		"flexible cells: the contact forces gathered from the law's point records onto the triangle nodes (F23, F24) and the "
		"forces of the co-rotational constant-strain triangles of the inner mesh (plane stress, :yref:`VgcmMat`); for rigid "
		"cells: the contact resultant and the forces and torques in ``O.forces``; then local non-viscous damping (F3-F5) and "
		"explicit centred differences (F1, F2). The node masses are Gershgorin-scaled (F25, F26) or real "
		"(:yref:`massScaling<VgcmIntegrator.massScaling>`), and every step is checked by the stability guard (non-finite "
		"states and contact forces, energy blow-up). The equations: docs/formulation.md; why it is built so: docs/design.md.",
		((Real,damping,0.7,,"$\\alpha$: local non-viscous damping coefficient (F3-F5) [-], in [0, 1)."))
		((bool,massScaling,true,,"True: Gershgorin mass scaling for quasi-static runs (F25, F26; O.dt = 1 by convention); False: real (lumped) masses and a checked time step."))
		((Real,massSafety,0.9,,"Mass scaling: $s$, O.dt as a fraction of the Gershgorin critical step [-], in (0, 1]; node mass $m = 0.25 (1+\\alpha) K_t (\\Delta t/s)^2$, $K_t$ the Gershgorin row sum of the node's stiffness."))
		((bool,adaptDt,true,,"Without mass scaling: when new contacts lower the critical step below O.dt / :yref:`dtSafety<VgcmIntegrator.dtSafety>`, O.dt is lowered to 0.9 x dtSafety x the new critical step (the velocities in m/s are kept); False: the run stops with an error. An O.dt set too large by the user always stops the run."))
		((Real,dtSafety,0.8,,"Without mass scaling: the largest admissible O.dt as a fraction of :yref:`criticalDt<VgcmIntegrator.criticalDt>` [-], in (0, 1]."))
		((Real,minEdgeRatio,1e-6,,"Mass scaling: the shortest edge a flexible cell may have, as a fraction of its circle diameter $2R$ [-], in [0, 1) (0: no check). A cell with a shorter edge is refused before the first step, naming it; merge such vertices when generating (``snap``)."))
		((Real,blowupFactor,1e4,,"Stability guard: the run stops with an error if the mechanical energy (kinetic $\\sum \\tfrac12 m |v|^2$, inner meshes, contact springs) grows geometrically by this factor over :yref:`blowupWindow<VgcmIntegrator.blowupWindow>` steps, by its fourth root in each quarter of them [-], > 1."))
		((int,blowupWindow,8,,"Stability guard: steps over which :yref:`blowupFactor<VgcmIntegrator.blowupFactor>` is checked, >= 0 (rounded up to a multiple of 4); 0 disables the energy check (non-finite positions, velocities and contact forces always stop the run)."))
		((Real,criticalDt,0,Attr::readonly,"Critical time step $\\min_i 2\\sqrt{m_i/((1+\\alpha)K_{t,i})}$ of the current masses [s]."))
		((Real,unbalanced,0,Attr::readonly,"Unbalanced force ratio of the last step [-], >= 0, as YADE's ``unbalancedForce``: $\\sum_i |F_i|$ over the free nodes of flexible cells and the dynamic rigid cells (the undamped resultant of the free components) divided by $\\sum_J |F^{[J]}|$ over all contact points; 0 without contact forces. Quasi-static loading keeps it small (``vgcm.loading.Loading.servo``)."))
		((Real,kinetic,0,Attr::readonly,"Kinetic energy $\\sum \\tfrac12 m\\, v^{n-1/2}\\cdot v^{n+1/2}$ after the last step (with the integrator's masses) [J]; with :yref:`elastic<VgcmIntegrator.elastic>` exactly conserved by the scheme for a linear undamped system."))
		((Real,elastic,0,Attr::readonly,"Elastic energy of the inner meshes at the start of the last step [J]."))
		((Real,dampingWork,0,Attr::readonly,"Work done by the damping forces since the start [J], <= 0."))
		((Real,massDt,-1,Attr::readonly,"The O.dt the masses were computed for [s] (internal; -1: not yet)."))
		((long,nCells,-1,Attr::readonly,"Number of cells the masses were computed for (internal; -1: not yet)."))
		((string,lastError,"",,"The message of the last error that stopped the run in this engine (stability guard, bad input), empty if none. ``vgcm.run`` raises it (docs/design.md, YADE's lost errors) and clears it before it starts."))
		,
		/* ctor */,
		.def("refreshMasses", static_cast<void (VgcmIntegrator::*)()>(&VgcmIntegrator::refreshMasses), "Recompute the node masses (scaled or real) and :yref:`criticalDt<VgcmIntegrator.criticalDt>` now.")
	);
	// clang-format on
	DECLARE_LOGGER;
};
REGISTER_SERIALIZABLE(VgcmIntegrator);

} // namespace yade
