// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — the contact law of VGCM2D (formulation §3-5), one law for rigid and
// flexible kinematics: relative velocity at each local point (F12 or rigid
// motion), incremental springs and strengths (VgcmPointLaw.hpp); the point
// forces are stored per point and gathered by VgcmIntegrator, per cell and
// race-free: onto the triangle nodes (flexible, F23-F24) or as the resultant
// force and moment (rigid, §5, then also written to O.forces).
//
// Model: N. Monteiro Azevedo, M. L. Braga Farinha, M. Candeias, "VGCM2D-Flexible: a generalized particle
// contact model for rock fracture taking into account particle deformability" (LNEC) [flexible cells];
// N. Monteiro Azevedo, M. Candeias, F. Gouveia, "A rigid particle model for rock fracture following the
// Voronoi tessellation of the grain structure: formulation and validation", Rock Mechanics and Rock
// Engineering 48(2), 535-557 (2015) [rigid cells].
#pragma once
#include "VgcmContact.hpp"
#include "VgcmExactSum.hpp"
#include <lib/base/openmp-accu.hpp>
#include <core/Dispatching.hpp>

namespace yade {

class Law2_VgcmGeom_VgcmPhys_CohesiveFrictional : public LawFunctor {
public:
	struct Crack {
		long       iter;
		Body::id_t id1, id2;
		int        point, type;
		Vector2r   pos;
	};
	bool go(shared_ptr<IGeom>& geom, shared_ptr<IPhys>& phys, Interaction* I) override;
	//! move the per-thread crack buffers into the log, in a thread-count independent order
	void                mergeCracks();
	boost::python::list pyCracks();
	//! (tensile, shear) crack counts so far
	boost::python::tuple crackCounts();
	//! elastic energy stored in the contact springs: sum over points of F_N^2/(2 k_n) + F_S^2/(2 k_s)
	Real elasticEnergy();
	//! (n, n_compressed): the real circle contacts (VgcmGeom.laguerre false) between two cells that are not platens, and
	//! those of them whose normal force (summed over the points) is compressive
	boost::python::tuple circleContacts();
	void                 preSave(Law2_VgcmGeom_VgcmPhys_CohesiveFrictional&)
	{
		mergeCracks();
		savedDamage   = damageWork.get();
		savedFriction = frictionWork.get();
	}
	void postLoad(Law2_VgcmGeom_VgcmPhys_CohesiveFrictional&)
	{
		damageWork.set(savedDamage);
		frictionWork.set(savedFriction);
	}
	OpenMPAccumulator<int> ended; // circle contacts ended (returned false: YADE resets them)
	// the dissipated energies, summed exactly (VgcmExactSum): the same numbers whichever thread computed which
	// contact (VgcmIntegrator sums |F| and the spring energies per cell, for the same reason)
	VgcmExactSum damageWork;
	VgcmExactSum frictionWork;
	//! true (and the ids, smallest pair first) if a contact force was not finite since the last call; resets
	bool firstNonFinite(Body::id_t& id1, Body::id_t& id2);

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Law2_VgcmGeom_VgcmPhys_CohesiveFrictional, LawFunctor,
		"VGCM2D contact law (formulation §3-5) on :yref:`VgcmGeom` + :yref:`VgcmPhys`, for rigid and flexible cells "
		"alike: brittle Mohr-Coulomb with tension cut-off or bilinear softening at each local point; broken points "
		"stay as pure-friction contacts (contacts created bonded, on Laguerre edges or with a material platen, are never "
		"erased; a cohesionless circle contact ends when its circles part). Every point reaching "
		"$D = 1$ is recorded (:yref:`cracks<Law2_VgcmGeom_VgcmPhys_CohesiveFrictional.cracks>`). The name follows "
		"YADE's Law2_<geometry>_<physics>_<law>: cohesive (bonded Laguerre edges) and frictional (broken points and "
		"circle contacts).\n\n"
		"A circle contact found during a run (cells that were not Laguerre neighbours) counts its displacements "
		"(F14-F16) from the step after it was found: the velocities of that step are the motion that brought the "
		"circles together, before the contact existed, and counting them would store $\\tfrac12 k_n \\Delta x^2$ "
		"that no force paid for (evidence: docs/studies/implementation-choices.md).",
		((vector<long>,crackIter,,,"Crack log, one entry per crack (a point reaching $D = 1$): the iteration it formed at."))
		((vector<Vector2i>,crackIds,,,"Crack log: the contact (id1, id2) of the point."))
		((vector<int>,crackPoint,,,"Crack log: the index of the point in its contact, from 0."))
		((vector<int>,crackType,,,"Crack log: 1 tensile (formed in tension/shear), 2 shear (in compression/shear)."))
		((vector<Vector2r>,crackPos,,,"Crack log: the position of the point when it broke [m]."))
		((Real,savedDamage,0,Attr::hidden,"dissipatedDamage when last saved (internal: O.save/O.load keep the energy balance)."))
		((Real,savedFriction,0,Attr::hidden,"dissipatedFriction when last saved (internal)."))
		,
		/* ctor */ threadCracks.resize(omp_get_max_threads());
		,
		.add_property("cracks", &Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::pyCracks, "All cracks so far: list of dicts (iter, id1, id2, point, type, pos), ordered by iteration, contact and point.")
		.def("crackCounts", &Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::crackCounts, "(tensile, shear): number of cracks so far, without building the :yref:`cracks<Law2_VgcmGeom_VgcmPhys_CohesiveFrictional.cracks>` list.")
		.def("circleContacts", &Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::circleContacts, "(n, n_compressed) now: n the real circle "
			"contacts (:yref:`VgcmGeom.laguerre` False: cells that were not Laguerre neighbours, found by :yref:`VgcmCollider`) "
			"between two cells neither of which is a platen (:yref:`VgcmCell.platen`); n_compressed those of them whose normal "
			"force $\\sum_J F^N_J$ is > 0 (compression). Read only: it changes nothing.")
		.def("elasticEnergy", &Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::elasticEnergy, "Elastic energy in the contact springs now, $\\sum_J F_N^2/2k_n + F_S^2/2k_s$ [J].")
		.add_property("dissipatedDamage", &Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::getDamageWork, "Work of softening (bilinear) and spring energy released at brittle breaks, since the start [J].")
		.add_property("dissipatedFriction", &Law2_VgcmGeom_VgcmPhys_CohesiveFrictional::getFrictionWork, "Frictional sliding work since the start [J].")
	);
	// clang-format on
	FUNCTOR2D(VgcmGeom, VgcmPhys);
	Real getDamageWork() const { return damageWork.get(); }
	Real getFrictionWork() const { return frictionWork.get(); }

private:
	std::vector<std::vector<Crack>> threadCracks; // one buffer per OpenMP thread
	std::vector<Crack>              overflow;     // threads beyond the count seen at construction
	bool                            nonFinite  = false;
	Body::id_t                      nonFinite1 = -1, nonFinite2 = -1;
};
REGISTER_SERIALIZABLE(Law2_VgcmGeom_VgcmPhys_CohesiveFrictional);

} // namespace yade
