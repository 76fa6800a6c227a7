// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — edge contact between two cells: geometry (formulation §3) and the
// per-point springs built from VgcmMat (F27-F30).
//
// Both kinematics share one description: a "side" (cell A or B) is rigid
// (x, theta of the body) or flexible (the triangle that owns the contact edge,
// with linear shape functions, F12-F13).  Laguerre neighbours get a cohesive
// contact with 1 (PCM), 2, 3 or 5 Lobatto points; cells that meet later (as
// circles) get a cohesionless frictional PCM contact; a cell that meets a
// Brazilian platen gets a bonded PCM contact with the material's law (Ip2's
// platenLaw 'material', the default) or a cohesionless one ('frictional').
//
// Model: N. Monteiro Azevedo, M. L. Braga Farinha, M. Candeias, "VGCM2D-Flexible: a generalized particle
// contact model for rock fracture taking into account particle deformability" (LNEC) [flexible cells];
// N. Monteiro Azevedo, M. Candeias, F. Gouveia, "A rigid particle model for rock fracture following the
// Voronoi tessellation of the grain structure: formulation and validation", Rock Mechanics and Rock
// Engineering 48(2), 535-557 (2015) [rigid cells].
#pragma once
#include "VgcmCell.hpp"
#include "VgcmContactFrame.hpp"
#include "VgcmMat.hpp"
#include "VgcmPointLaw.hpp"
#include <lib/base/openmp-accu.hpp>
#include <core/IGeom.hpp>
#include <core/IPhys.hpp>
#include <core/State.hpp>

namespace yade {

//! per-point data of a contact kept in one flat array (stride S, field offsets F): one heap block per contact for what
//! the law reads and writes each step, instead of one small vector per quantity (the contacts are about half of a scene's
//! heap, and the heap of the default specimen is larger than the caches); Python sees one list per quantity
template <int S> struct VgcmPointRecords {
	std::vector<Real> data;
	size_t            size() const { return data.size() / S; }
	void              resize(size_t n) { data.assign(n * S, 0); }
	Real&             at(size_t j, int f) { return data[j * S + f]; }
	Real              at(size_t j, int f) const { return data[j * S + f]; }
	Real*             row(size_t j) { return data.data() + j * S; }
	const Real*       row(size_t j) const { return data.data() + j * S; }
	//! field f of every point, as Python gets it (columns: fields f .. f + size of V - 1)
	std::vector<Real> column(int f) const
	{
		std::vector<Real> out(size());
		for (size_t j = 0; j < out.size(); j++)
			out[j] = at(j, f);
		return out;
	}
	template <class V> std::vector<V> columns(int f) const
	{
		std::vector<V> out(size());
		for (size_t j = 0; j < out.size(); j++)
			for (int a = 0; a < int(V::RowsAtCompileTime); a++)
				out[j][a] = at(j, f + a);
		return out;
	}
	void checkSize(size_t n, const char* what) const
	{
		if (n != size())
			throw std::invalid_argument(
			        std::string(what) + ": got " + std::to_string(n) + " values for " + std::to_string(size()) + " contact points");
	}
	void setColumn(int f, const std::vector<Real>& v, const char* what)
	{
		checkSize(v.size(), what);
		for (size_t j = 0; j < v.size(); j++)
			at(j, f) = v[j];
	}
	template <class Archive> void serialize(Archive& ar, unsigned int) { ar& BOOST_SERIALIZATION_NVP(data); }
};

class VgcmGeom : public IGeom {
public:
	//! the point record: offset W^J, area A_c^J, position x^J, shape functions N^J in A's and in B's triangle
	enum Field { OFFSET = 0, AREA = 1, X = 2, NA = 4, NB = 7, STRIDE = 10 };
	using Records = VgcmPointRecords<STRIDE>;
	size_t   nPoints() const { return pt.size(); }
	Vector2r point(size_t j) const { return Vector2r(pt.at(j, X), pt.at(j, X + 1)); }
	Vector3r shape(size_t j, bool sideA) const
	{
		const Real* r = pt.row(j) + (sideA ? NA : NB);
		return Vector3r(r[0], r[1], r[2]);
	}
	std::vector<Real>     getOffsets() const { return pt.column(OFFSET); }
	std::vector<Real>     getAreas() const { return pt.column(AREA); }
	std::vector<Vector2r> getPoints() const { return pt.columns<Vector2r>(X); }
	std::vector<Vector3r> getShapeA() const { return pt.columns<Vector3r>(NA); }
	std::vector<Vector3r> getShapeB() const { return pt.columns<Vector3r>(NB); }
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(VgcmGeom, IGeom,
		"Geometry of a VGCM2D contact (formulation §3): the circle-based normal and reference point (F7-F9) "
		"and the local points on the contact edge (F10), with the triangles that hold them on flexible cells.",
		((Vector2r,normal,Vector2r::Zero(),,"$n$: unit normal from the circle centre of body 1 (A) to that of body 2 (B) (F7)."))
		((Real,overlap,0,,"$U^n = R^A + R^B - d$: reference overlap of the circles (F8) [m]."))
		((Real,dv,0,,"$d_v$: signed distance along $n$ from the mid-overlap plane to the Laguerre edge, fixed at creation (F9); 0 for PCM [m]."))
		((Vector2r,refPoint,Vector2r::Zero(),,"$x^{[0]}$: current reference point (F9) [m]."))
		((Records,pt,,Attr::hidden,"Per point: offset, area, position, shape functions (the Python properties below)."))
		((int,triA,-1,,"Flexible body 1: the triangle holding the points (the one its contact edge owns); -1 for a rigid body."))
		((int,triB,-1,,"Flexible body 2: as :yref:`triA<VgcmGeom.triA>`."))
		((Real,width,0,,"$\\bar W$: contact edge length; for a circle contact the chord assumed, :yref:`circleWidth<Ig2_VgcmCell_VgcmCell_VgcmGeom.circleWidth>` x the smaller radius (default: the smaller diameter), with a platen :yref:`platenWidth<Ig2_VgcmCell_VgcmCell_VgcmGeom.platenWidth>` x the disc cell's radius [m]."))
		((bool,laguerre,false,,"True for a contact on a shared Laguerre edge (created cohesive), False for a contact found later between circles."))
		,
		/* ctor */ createIndex();
		,
		.add_property("offsets", &VgcmGeom::getOffsets, "$\\bar W^{[J]}$: signed tangential offsets of the local points from the reference point (F10) [m].")
		.add_property("areas", &VgcmGeom::getAreas, "$A_c^J$: contact area of each local point (Lobatto weight x edge length x thickness) [m^2].")
		.add_property("points", &VgcmGeom::getPoints, "Current positions of the local points (F10) [m].")
		.add_property("shapeA", &VgcmGeom::getShapeA, "Shape-function values of each point in body 1's triangle (F13).")
		.add_property("shapeB", &VgcmGeom::getShapeB, "Shape-function values of each point in body 2's triangle (F13).")
	);
	// clang-format on
	REGISTER_CLASS_INDEX(VgcmGeom, IGeom);
};
REGISTER_SERIALIZABLE(VgcmGeom);

class VgcmPhys : public IPhys {
public:
	//! the point record: k_n^J, A_c^J, F^N, F^S, crack opening, broken (0/1), force on body 2
	enum Field { KN = 0, AREA = 1, FN = 2, FS = 3, GAP = 4, BROKEN = 5, F = 6, STRIDE = 8 };
	using Records = VgcmPointRecords<STRIDE>;
	size_t            nPoints() const { return pt.size(); }
	Vector2r          force(size_t j) const { return Vector2r(pt.at(j, F), pt.at(j, F + 1)); }
	std::vector<Real> getKn() const { return pt.column(KN); }
	void              setKn(const std::vector<Real>& v) { pt.setColumn(KN, v, "VgcmPhys.kn"); }
	std::vector<Real> getAreas() const { return pt.column(AREA); }
	void              setAreas(const std::vector<Real>& v) { pt.setColumn(AREA, v, "VgcmPhys.areas"); }
	std::vector<Real> getFn() const { return pt.column(FN); }
	void              setFn(const std::vector<Real>& v) { pt.setColumn(FN, v, "VgcmPhys.fn"); }
	std::vector<Real> getFs() const { return pt.column(FS); }
	void              setFs(const std::vector<Real>& v) { pt.setColumn(FS, v, "VgcmPhys.fs"); }
	std::vector<Real> getGap() const { return pt.column(GAP); }
	void              setGap(const std::vector<Real>& v) { pt.setColumn(GAP, v, "VgcmPhys.gap"); }
	std::vector<int>  getBroken() const
	{
		std::vector<int> out(nPoints());
		for (size_t j = 0; j < out.size(); j++)
			out[j] = pt.at(j, BROKEN) != 0;
		return out;
	}
	void setBroken(const std::vector<int>& v)
	{
		pt.checkSize(v.size(), "VgcmPhys.broken");
		for (size_t j = 0; j < v.size(); j++)
			pt.at(j, BROKEN) = v[j] ? 1 : 0;
	}
	std::vector<Vector2r> getPointForce() const { return pt.columns<Vector2r>(F); }
	//! point parameters J (F27-F30)
	vgcm::PointParams params(size_t j) const
	{
		vgcm::PointParams p = vgcm::brittleParams(pt.at(j, KN), pt.at(j, AREA), eta, mu, sigmaT, tau, cohesive);
		p.bilinear          = bilinear;
		p.unf               = unf;
		p.usf               = usf;
		p.current           = currentDamage;
		return p;
	}
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(VgcmPhys, IPhys,
		"Springs and state of the local points of a VGCM2D contact (formulation §4). Brittle contacts carry no "
		"damage arrays (:yref:`dn<VgcmPhys.dn>`, :yref:`ds<VgcmPhys.ds>` stay empty).",
		((Records,pt,,Attr::hidden,"Per point: k_n, area, forces, crack state (the Python properties below)."))
		((Real,eta,0,,"$\\eta = k_s/k_n$ (F28) [-], >= 0."))
		((Real,mu,0,,"$\\mu_c$: friction coefficient (F30) [-], >= 0."))
		((Real,sigmaT,0,,"$\\sigma_{n,t}$: tensile strength (F29) [Pa], >= 0."))
		((Real,tau,0,,"$\\tau$: cohesion (F30) [Pa], >= 0."))
		((Real,unf,0,,"Bilinear: total normal displacement at zero strength $2G_{f,n}/\\sigma_{n,t}$ [m]."))
		((Real,usf,0,,"Bilinear: total shear displacement at zero strength $2G_{f,s}/\\tau$ [m]."))
		((bool,bilinear,false,,"Bilinear softening law (else brittle)."))
		((bool,currentDamage,false,,"Bilinear: damage from the current displacements :yref:`un<VgcmPhys.un>`, :yref:`us<VgcmPhys.us>` (:yref:`VgcmMat.damage` = ``'current'``), else from the plastic ones."))
		((bool,cohesive,true,,"Created bonded (Laguerre neighbours, and platen contacts with :yref:`platenLaw<Ip2_VgcmMat_VgcmMat_VgcmPhys.platenLaw>` ``'material'``); False: frictional only from the start. A contact created bonded is never erased: once broken it keeps its crack opening (F16)."))
		((vector<Real>,dn,,,"Bilinear: $D_n$ per point [-], in [0, 1]."))
		((vector<Real>,ds,,,"Bilinear: $D_s$ per point [-], in [0, 1]."))
		((vector<Real>,un,,,"Damage from the current displacements: total normal opening $U_n$ per point (> 0 opening) [m]; empty otherwise."))
		((vector<Real>,us,,,"Damage from the current displacements: total shear displacement $U_s$ per point ($F^S = k_s U_s$ while elastic) [m]; empty otherwise."))
		,
		/* ctor */ createIndex();
		,
		.add_property("kn", &VgcmPhys::getKn, &VgcmPhys::setKn, "$k_n^J = K_n A_c^J$ (F27) [N/m].")
		.add_property("areas", &VgcmPhys::getAreas, &VgcmPhys::setAreas, "$A_c^J$ [m^2].")
		.add_property("fn", &VgcmPhys::getFn, &VgcmPhys::setFn, "$F^N$ per point, compression > 0 [N].")
		.add_property("fs", &VgcmPhys::getFs, &VgcmPhys::setFs, "$F^S$ per point, along the current tangent $t = (-n_y, n_x)$ [N].")
		.add_property("broken", &VgcmPhys::getBroken, &VgcmPhys::setBroken, "Per point: 1 once it is a crack (pure friction from then on).")
		.add_property("gap", &VgcmPhys::getGap, &VgcmPhys::setGap, "Per point, once broken: opening of the crack beyond contact (>= 0); it must close before the point carries compression again (F16) [m].")
		.add_property("pointForce", &VgcmPhys::getPointForce, "Per point, the force on body 2 (F22) $F^{[J]} = F^N n + F^S t$ of the last step; body 1 gets the opposite [N].")
	);
	// clang-format on
	REGISTER_CLASS_INDEX(VgcmPhys, IPhys);
};
REGISTER_SERIALIZABLE(VgcmPhys);

class Ig2_VgcmCell_VgcmCell_VgcmGeom : public IGeomFunctor {
public:
	bool go(const shared_ptr<Shape>&       s1,
	        const shared_ptr<Shape>&       s2,
	        const State&                   st1,
	        const State&                   st2,
	        const Vector3r&                shift2,
	        const bool&                    force,
	        const shared_ptr<Interaction>& I) override;
	bool
	goReverse(const shared_ptr<Shape>&, const shared_ptr<Shape>&, const State&, const State&, const Vector3r&, const bool&, const shared_ptr<Interaction>&)
	        override
	{
		throw std::logic_error("Ig2_VgcmCell_VgcmCell_VgcmGeom::goReverse: the functor is symmetric, this should not be called");
	}
	//! throws std::invalid_argument unless circleWidth and platenWidth are > 0 (finite)
	void checkWidths() const;
	void postLoad(Ig2_VgcmCell_VgcmCell_VgcmGeom&) { checkWidths(); }
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(Ig2_VgcmCell_VgcmCell_VgcmGeom, IGeomFunctor,
		"Creates :yref:`VgcmGeom` between two :yref:`VgcmCell` (formulation §3); the law updates it at every step "
		"(``vgcm::updateGeom``, in the same pass as the forces). Laguerre neighbours "
		"(listed in :yref:`VgcmCell.neighbours`) get :yref:`points<Ig2_VgcmCell_VgcmCell_VgcmGeom.points>` Lobatto "
		"points on their shared edge; other cells get one point (PCM) when their circles overlap, with the chord "
		":yref:`circleWidth<Ig2_VgcmCell_VgcmCell_VgcmGeom.circleWidth>` (:yref:`platenWidth<Ig2_VgcmCell_VgcmCell_VgcmGeom.platenWidth>` "
		"with a platen) as its width.",
		((int,points,3,,"Lobatto points per Laguerre edge: 1 (PCM: at the mid-overlap point, $d_v = 0$), 2, 3 or 5 (positions and weights: :yref:`VgcmLaguerre.lobatto`)."))
		((Real,circleWidth,2,Attr::triggerPostLoad,"Width $\\bar W$ of a circle contact (cells that were not Laguerre neighbours), as a multiple of the smaller "
			"of the two radii [-], > 0: $\\bar W$ = circleWidth x min($R^A$, $R^B$); the default 2 is the smaller diameter. The "
			"source leaves this chord open. It sets the contact area $\\bar W t$ hence the stiffness $k_n = K_n \\bar W t$ (F27); "
			"a circle contact is cohesionless (its strength is friction only, $\\mu_c F^N$, whatever the area), so the width "
			"is a stiffness choice. Checked (std::invalid_argument naming it) whenever a contact is created."))
		((Real,platenWidth,2,Attr::triggerPostLoad,"Width $\\bar W$ of a contact with a platen (:yref:`VgcmCell.platen`, the Brazilian test), as a multiple of "
			"the disc cell's radius [-], > 0; used instead of :yref:`circleWidth<Ig2_VgcmCell_VgcmCell_VgcmGeom.circleWidth>` "
			"(default 2: the cell's diameter). A stiffness choice as circleWidth: $k_n = K_n \\bar W t$."))
	);
	// clang-format on
	FUNCTOR2D(VgcmCell, VgcmCell);
	DEFINE_FUNCTOR_ORDER_2D(VgcmCell, VgcmCell);
};
REGISTER_SERIALIZABLE(Ig2_VgcmCell_VgcmCell_VgcmGeom);

class Ip2_VgcmMat_VgcmMat_VgcmPhys : public IPhysFunctor {
public:
	void                   go(const shared_ptr<Material>& m1, const shared_ptr<Material>& m2, const shared_ptr<Interaction>& I) override;
	OpenMPAccumulator<int> created; // contacts created: VgcmIntegrator refreshes the masses when it changes
	long                   getCreated() const { return long(created.get()); }
	//! throws std::invalid_argument unless platenFriction is -1 (the material's) or >= 0 (finite), platenLaw is
	//! 'frictional' or 'material', and platenFriction is -1 with 'material'
	void checkPlaten() const;
	void postLoad(Ip2_VgcmMat_VgcmMat_VgcmPhys&) { checkPlaten(); }
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(Ip2_VgcmMat_VgcmMat_VgcmPhys, IPhysFunctor,
		"Creates :yref:`VgcmPhys` from two :yref:`VgcmMat` (F27-F30). Both cells of a contact must share one material "
		"(a different pair raises an error: the formulation defines no mixing rule).",
		((Real,platenFriction,-1,Attr::triggerPostLoad,"Friction coefficient of the contacts with a platen (:yref:`VgcmCell.platen`, the Brazilian test) [-]: "
			"-1 (default): the material's $\\mu_c$ (:yref:`VgcmMat.mu`); >= 0: this value (0: frictionless platens). Any other "
			"value is refused (std::invalid_argument naming it) whenever a contact is created. The bodies are reached through the "
			"scene (the functor gets the materials only). With :yref:`platenLaw<Ip2_VgcmMat_VgcmMat_VgcmPhys.platenLaw>` "
			"``'material'`` it must be -1 (the material's law has its own friction)."))
		((std::string,platenLaw,"material",Attr::triggerPostLoad,"The law of the contacts with a platen (:yref:`VgcmCell.platen`, the Brazilian "
			"test; formulation §8), one point of area $A = \\bar W t$ with $\\bar W$ = :yref:`platenWidth<Ig2_VgcmCell_VgcmCell_VgcmGeom.platenWidth>` "
			"x the cell's radius in either law. ``'frictional'``: cohesionless from the start, as any circle contact: "
			"$k_n = K_n A$, $k_s = \\eta k_n$, no tensile strength nor cohesion, friction "
			":yref:`platenFriction<Ip2_VgcmMat_VgcmMat_VgcmPhys.platenFriction>`; it ends when the circles part. "
			"``'material'`` (default, the source's reading): the material's own law at that point (:yref:`VgcmMat`: tensile strength $\\sigma_{n,t} A$ (F29), "
			"cohesion $\\tau A$ and friction $\\mu_c$ (F30), with the bilinear law its softening and damage), created bonded "
			"whenever the circles first overlap and never erased afterwards (as a Laguerre contact: a broken one keeps its crack "
			"opening, F16, and carries compression and friction once closed, so it cannot bond again). Any other value is refused "
			"(std::invalid_argument naming it) whenever a contact is created."))
		,
		/* ctor */,
		.add_property("created", &Ip2_VgcmMat_VgcmMat_VgcmPhys::getCreated, "Number of contacts (VgcmPhys) created so far by this functor.")
	);
	// clang-format on
	FUNCTOR2D(VgcmMat, VgcmMat);
};
REGISTER_SERIALIZABLE(Ip2_VgcmMat_VgcmMat_VgcmPhys);

namespace vgcm {
	//! (F7-F10, F13) the current normal, overlap, points and shape functions of an existing contact
	void updateGeom(VgcmGeom& g, const VgcmCell& A, const State& sA, const VgcmCell& B, const State& sB);
	//! circle centre of a cell
	inline Vector2r cellCenter(const VgcmCell& c, const State& st) { return c.flexible ? c.circleCenter() : Vector2r(st.pos[0], st.pos[1]); }
	//! velocity of the material point x of a side: triangle shape functions (F12) or rigid motion
	inline Vector2r sideVelocity(const VgcmCell& c, const State& st, int tri, const Vector3r& N, const Vector2r& x)
	{
		if (c.flexible) {
			int a, b, d;
			c.triangleNodes(tri, a, b, d);
			return interpolate(N, c.nodeVel[a], c.nodeVel[b], c.nodeVel[d]);
		}
		const Vector2r r = x - Vector2r(st.pos[0], st.pos[1]);
		return Vector2r(st.vel[0] - st.angVel[2] * r[1], st.vel[1] + st.angVel[2] * r[0]);
	}
	//! current position of vertex k of a cell
	inline Vector2r vertexPosition(const VgcmCell& c, const State& st, int k)
	{
		if (c.flexible) return c.nodes[k];
		const Vector3r v = st.ori * Vector3r(c.vertices[k][0], c.vertices[k][1], 0);
		return Vector2r(st.pos[0] + v[0], st.pos[1] + v[1]);
	}
} // namespace vgcm

} // namespace yade
