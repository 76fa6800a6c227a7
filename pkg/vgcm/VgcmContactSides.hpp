// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — the real contacts of each cell as VgcmIntegrator reads them: one "side" per contact
// and cell (the cell's view of the point records), kept per body until a contact begins or ends,
// and the scene walks that count contacts and find the VGCM functors.
#pragma once
#include "VgcmCellStep.hpp"
#include "VgcmContact.hpp"
#include "VgcmLaw.hpp"
#include <core/Body.hpp>
#include <core/Interaction.hpp>
#include <core/InteractionLoop.hpp>
#include <core/Scene.hpp>

namespace yade {
namespace vgcm {

	//! calls f(law) for every VGCM law functor of the scene's InteractionLoops
	template <class F> void forEachLaw(Scene* scene, F&& f)
	{
		for (const auto& e : scene->engines)
			if (auto* loop = dynamic_cast<InteractionLoop*>(e.get()))
				for (const auto& g : loop->lawDispatcher->functors)
					if (auto* law = dynamic_cast<Law2_VgcmGeom_VgcmPhys_CohesiveFrictional*>(g.get())) f(*law);
	}

	//! contacts created so far by the scene's Ip2_VgcmMat_VgcmMat_VgcmPhys functors (the masses follow them)
	long contactsCreated(Scene* scene);
	//! circle contacts ended so far by the scene's VGCM law functors
	long contactsEnded(Scene* scene);

	//! the VGCM geometry and physics of a real interaction, or false
	inline bool vgcmContact(const Interaction& I, const VgcmGeom*& g, const VgcmPhys*& p)
	{
		if (!I.isReal() || I.geom->getClassIndex() != VgcmGeom::getClassIndexStatic() || I.phys->getClassIndex() != VgcmPhys::getClassIndexStatic())
			return false;
		g = static_cast<const VgcmGeom*>(I.geom.get());
		p = static_cast<const VgcmPhys*>(I.phys.get());
		return true;
	}

	//! calls f(geom, phys, isA) for every real VGCM contact of body b (isA: b is the contact's body 1), in the order
	//! of the body's interaction map (by the other body's id); class-index tests, not dynamic_cast (every step)
	template <class F> void forEachContact(const Body& b, F&& f)
	{
		for (const auto& kv : b.intrs) {
			const VgcmGeom* g;
			const VgcmPhys* p;
			if (vgcmContact(*kv.second, g, p)) f(*g, *p, kv.second->getId1() == b.id);
		}
	}

	//! one side of a real contact, as the node-force gather needs it (F23, F24)
	struct ContactSide {
		shared_ptr<IGeom> geom; // held: the raw pointers below stay valid
		shared_ptr<IPhys> phys;
		const Real*       geomPoints; // the contact's point records (VgcmGeom::pt, VgcmPhys::pt)
		const Real*       physPoints;
		int               nPoints;
		int               triangle; // flexible side: the triangle holding the points (VgcmGeom.triA or triB)
		bool              isA;      // the cell is the contact's body 1
		//! shape-function values of point j in the side's triangle (flexible side)
		const Real* N(int j) const { return geomPoints + j * VgcmGeom::STRIDE + (isA ? VgcmGeom::NA : VgcmGeom::NB); }
		//! the force of point j on this side (the law stores the one on body 2)
		Vector2r force(int j) const
		{
			const Real* F = physPoints + j * VgcmPhys::STRIDE + VgcmPhys::F;
			return sideForce(Vector2r(F[0], F[1]), isA);
		}
		//! position of point j (rigid side: the moment arm)
		Vector2r x(int j) const
		{
			const Real* X = geomPoints + j * VgcmGeom::STRIDE + VgcmGeom::X;
			return Vector2r(X[0], X[1]);
		}
		//! body 1's side adds |F| and the spring energy of each point, once per contact, in the cell's fixed order:
		//! the same sums whichever thread computed the contact (the law ran on any)
		void addSums(Real& forceSum, Real& springSum) const
		{
			if (!isA) return;
			const Real ie = invEta(static_cast<const VgcmPhys*>(phys.get())->eta); // read now: Python may change eta
			for (int j = 0; j < nPoints; j++) {
				const Real* q = physPoints + j * VgcmPhys::STRIDE;
				forceSum += Vector2r(q[VgcmPhys::F], q[VgcmPhys::F + 1]).norm();
				springSum += springEnergy(q[VgcmPhys::FN], q[VgcmPhys::FS], q[VgcmPhys::KN], ie);
			}
		}
	};

	//! the sides of every cell, per body id: valid while no contact began (Ip2 count) or ended (law count; YADE
	//! resets such interactions) and the body's interaction map kept its size (Python or the collider erased none)
	class ContactSideCache {
	public:
		//! one entry per body of the scene (entries are rebuilt on their first use)
		void resize(size_t nBodies)
		{
			if (cells.size() != nBodies) cells.assign(nBodies, Entry());
		}
		//! the real contacts of body b, given the scene's created and ended counts now
		const std::vector<ContactSide>& of(const Body& b, long created, long ended);

	private:
		struct Entry {
			std::vector<ContactSide> sides;
			long                     created = -1, ended = -1;
			size_t                   intrs = 0;
		};
		std::vector<Entry> cells;
	};

} // namespace vgcm
} // namespace yade
