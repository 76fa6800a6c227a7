// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — a Laguerre cell as a YADE shape, rigid or flexible (formulation §1, §2, §6).
//
// Rigid: the body's State is the cell (x, y, theta); `vertices` are in the body
// frame.  Flexible: the cell owns its nodes (vertices, then the inner node),
// integrated by VgcmIntegrator; triangle k is the fan triangle
// (node k, node k+1, inner node), owned by edge k.  The body's State follows the
// generating circle, which moves rigidly with the inner node (formulation §1).
// A rigid cell allocates no node data.
//
// Model: N. Monteiro Azevedo, M. L. Braga Farinha, M. Candeias, "VGCM2D-Flexible: a generalized particle
// contact model for rock fracture taking into account particle deformability" (LNEC) [flexible cells];
// N. Monteiro Azevedo, M. Candeias, F. Gouveia, "A rigid particle model for rock fracture following the
// Voronoi tessellation of the grain structure: formulation and validation", Rock Mechanics and Rock
// Engineering 48(2), 535-557 (2015) [rigid cells].
#pragma once
#include "VgcmCst.hpp"
#include <core/Aabb.hpp>
#include <core/Dispatching.hpp>
#include <core/Shape.hpp>

namespace yade {

class VgcmCell : public Shape {
public:
	//! number of cell vertices (= triangles of a flexible cell)
	int nVertices() const { return int(vertices.size()); }
	int innerNode() const { return nVertices(); }
	//! the three nodes of triangle k
	void triangleNodes(int k, int& a, int& b, int& c) const
	{
		a = k;
		b = (k + 1) % nVertices();
		c = nVertices();
	}
	//! reference data of the triangles (derived from refNodes; rebuilt after load)
	const std::vector<vgcm::CstRef>& triangleRefs();
	//! per node of a flexible cell: Gershgorin row sum of the inner elements (F26) and lumped area sum A/3
	struct NodeSums {
		std::vector<Real> rowSum, area;                             // [N/m], [m^2]
		Real              young = -1, poisson = -1, thickness = -1; // the material they were computed for
	};
	//! the node sums for material (E, nu, t), cached (derived from refNodes)
	const NodeSums& nodeSums(Real E, Real nu, Real t);
	//! rotation of each triangle's co-rotated frame at the current nodes [rad]
	std::vector<Real> triangleAngles() const;
	//! circle centre of a flexible cell: inner node + centerOffset
	Vector2r circleCenter() const { return nodes[innerNode()] + centerOffset; }
	//! checks sizes and geometry; throws std::invalid_argument naming the problem
	void check() const;
	void postLoad(VgcmCell&)
	{
		refs.clear();
		sums = NodeSums();
	}

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(VgcmCell, Shape,
		"A Laguerre cell of a VGCM2D assembly (formulation §2): rigid (the body's state is the cell) or flexible "
		"(an inner mesh of constant-strain triangles whose nodes the cell owns). Made by ``vgcm.build`` from a "
		"``vgcm.Assembly``.",
		((Real,radius,0,,"$R$: radius of the generating circle, used for contact detection and the contact geometry (formulation §1, §3) [m]."))
		((bool,flexible,false,,"True: the cell carries an inner mesh (VGCM2D-Flexible); False: rigid cell (VGCM2D-Rigid)."))
		((vector<Vector2r>,vertices,,,"Cell vertices, counter-clockwise. Rigid: in the body frame (relative to the circle centre, at zero rotation). Flexible: reference (initial) positions."))
		((vector<int>,neighbours,,,"For edge k (vertex k to k+1): id of the body across it in the Laguerre tessellation, -1 on the specimen boundary."))
		((vector<Vector2r>,refNodes,,,"Flexible: reference positions of the nodes (the vertices, then the inner node) [m]."))
		((vector<Vector2r>,nodes,,,"Flexible: current node positions [m]."))
		((vector<Vector2r>,nodeVel,,,"Flexible: node velocities at the last half step [m/s]."))
		((vector<Real>,nodeMass,,,"Flexible: node masses used by the integrator (lumped, or scaled) [kg]; set by :yref:`VgcmIntegrator`."))
		((vector<Vector2r>,nodeForce,,,"Flexible: total undamped node forces of the last step (internal + contact + external) [N]."))
		((vector<Vector2r>,nodeExtForce,,,"Flexible: constant external node forces (e.g. an edge pressure) [N]; empty = none."))
		((vector<int>,nodeBlocked,,,"Flexible: per node, bit 0 blocks x and bit 1 blocks y: a blocked velocity component keeps its prescribed value. Empty = all free."))
		((Vector2r,centerOffset,Vector2r::Zero(),,"Flexible: circle centre minus inner node, fixed at creation [m]."))
		((vector<Vector3r>,stress,,,"Flexible: per triangle (sxx, syy, sxy) in the triangle's co-rotated frame, from the last step [Pa]."))
		((Real,elasticEnergy,0,Attr::readonly,"Flexible: elastic energy of the inner mesh at the last step [J]."))
		((Real,kineticEnergy,0,Attr::readonly,"Kinetic energy at the last step, with the half-step velocities [J]."))
		((bool,platen,false,,"True for a loading platen of the Brazilian test (set by ``vgcm.boundary.add_platens``: a non-dynamic rigid cell with a huge radius): its contacts take the width :yref:`platenWidth<Ig2_VgcmCell_VgcmCell_VgcmGeom.platenWidth>`, the law :yref:`platenLaw<Ip2_VgcmMat_VgcmMat_VgcmPhys.platenLaw>` and the friction :yref:`platenFriction<Ip2_VgcmMat_VgcmMat_VgcmPhys.platenFriction>`, and :yref:`circleContacts<Law2_VgcmGeom_VgcmPhys_CohesiveFrictional.circleContacts>` leaves them out."))
		,
		/* ctor */ createIndex();
		,
		.def("check", &VgcmCell::check, "Check sizes and geometry; raises ValueError naming the problem.")
		.add_property("triangleAngle", &VgcmCell::triangleAngles, "Flexible: per triangle, the rotation of its co-rotated frame at the current nodes (polar rotation of the deformation gradient) [rad].")
	);
	// clang-format on
	REGISTER_CLASS_INDEX(VgcmCell, Shape);

private:
	std::vector<vgcm::CstRef> refs; // not serialized: derived from refNodes
	NodeSums                  sums; // not serialized: derived from refNodes and the material
};
REGISTER_SERIALIZABLE(VgcmCell);

//! True if body `id` of `scene` exists and is a loading platen (VgcmCell::platen).
bool vgcmIsPlaten(const Scene& scene, Body::id_t id);

//! Axis-aligned box of the generating circle (contacts are detected as circles, formulation §1).
class Bo1_VgcmCell_Aabb : public BoundFunctor {
public:
	void go(const shared_ptr<Shape>& cm, shared_ptr<Bound>& bv, const Se3r&, const Body*) override;
	FUNCTOR1D(VgcmCell);
	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS(Bo1_VgcmCell_Aabb, BoundFunctor,
		"Functor creating :yref:`Aabb` from :yref:`VgcmCell`: the box of its generating circle (z extent = radius).",
		((Real,aabbEnlargeFactor,((void)"deactivated",-1),,"Relative enlargement of the box; deactivated if negative."))
		((Real,margin,0,,"Absolute enlargement of the box on every side [m] (set by :yref:`VgcmCollider` from its margin)."))
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(Bo1_VgcmCell_Aabb);

} // namespace yade
