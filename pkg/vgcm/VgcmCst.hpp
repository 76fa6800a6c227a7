// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — constant-strain plane-stress triangle, co-rotational (formulation §6).
//
// Co-rotational, not small-strain: after cracking, fragments of a specimen
// rotate as rigid pieces; the small-strain CST would turn a rigid rotation by
// theta into a spurious strain of order theta^2/2 (and a stress E theta^2/2,
// ~50 MPa for E = 51.6 GPa at 2.5 degrees).  The element's rotation R is the
// polar rotation of its deformation gradient F = R U (closed form in 2D); strain
// and stress are small-strain in the rotated frame, so for R = I the forces are
// exactly -K_e u.
#pragma once
#include "VgcmMath.hpp"
#include <algorithm>
#include <cmath>

namespace yade {
namespace vgcm {

	//! reference data of one triangle: inverse edge matrix and area
	struct CstRef {
		Matrix2r invDm = Matrix2r::Identity();
		Real     area  = 0;
	};

	inline CstRef cstReference(const Vector2r& X0, const Vector2r& X1, const Vector2r& X2)
	{
		Matrix2r dm;
		dm.col(0) = X1 - X0;
		dm.col(1) = X2 - X0;
		CstRef r;
		r.area  = 0.5 * dm.determinant();
		r.invDm = dm.inverse();
		return r;
	}

	//! plane-stress stress (sxx, syy, sxy) from strain (exx, eyy, gamma_xy = 2 exy)
	inline Vector3r planeStress(Real E, Real nu, const Vector3r& eps)
	{
		const Real c = E / (1 - nu * nu);
		return Vector3r(c * (eps[0] + nu * eps[1]), c * (nu * eps[0] + eps[1]), c * 0.5 * (1 - nu) * eps[2]);
	}

	//! gradients of the three linear shape functions in the reference configuration
	inline void cstGradients(const CstRef& ref, Vector2r g[3])
	{
		g[1] = ref.invDm.row(0).transpose();
		g[2] = ref.invDm.row(1).transpose();
		g[0] = -(g[1] + g[2]);
	}

	struct CstResult {
		Vector3r strain; // (exx, eyy, gamma_xy) in the element's rotated frame
		Vector3r stress; // (sxx, syy, sxy) in the element's rotated frame
		Real     energy; // elastic energy [J]
	};

	//! internal nodal forces f[i] (added to) of one triangle with current nodes x[i]
	inline CstResult cstForces(
	        const Vector2r& x0,
	        const Vector2r& x1,
	        const Vector2r& x2,
	        const CstRef&   ref,
	        Real            E,
	        Real            nu,
	        Real            t,
	        Vector2r&       f0,
	        Vector2r&       f1,
	        Vector2r&       f2)
	{
		Matrix2r ds;
		ds.col(0)        = x1 - x0;
		ds.col(1)        = x2 - x0;
		const Matrix2r F = ds * ref.invDm;
		CstResult      res;
		// polar rotation of F in 2D: (cos, sin) along (F00 + F11, F10 - F01), no trigonometry
		Real       c = F(0, 0) + F(1, 1), s = F(1, 0) - F(0, 1);
		const Real length = std::sqrt(c * c + s * s);
		if (length > 0) {
			c /= length;
			s /= length;
		} else {
			c = 1;
			s = 0;
		}
		Matrix2r R;
		R << c, -s, s, c;
		const Matrix2r U = R.transpose() * F; // symmetric stretch (up to round-off)
		res.strain       = Vector3r(U(0, 0) - 1, U(1, 1) - 1, U(0, 1) + U(1, 0));
		res.stress       = planeStress(E, nu, res.strain);
		res.energy       = 0.5 * t * ref.area * res.stress.dot(res.strain);
		Matrix2r sig;
		sig << res.stress[0], res.stress[2], res.stress[2], res.stress[1];
		const Matrix2r P = (-t * ref.area) * (R * sig); // f_i = -t A R sigma grad N_i
		Vector2r       g[3];
		cstGradients(ref, g);
		f0 += P * g[0];
		f1 += P * g[1];
		f2 += P * g[2];
		return res;
	}

	//! Gershgorin row sums of the reference element stiffness t A B^T D B, per node (max of its x and y rows)
	inline void cstRowSums(const CstRef& ref, Real E, Real nu, Real t, Real out[3])
	{
		Vector2r g[3];
		cstGradients(ref, g);
		Eigen::Matrix<Real, 3, 6> B = Eigen::Matrix<Real, 3, 6>::Zero();
		for (int i = 0; i < 3; i++) {
			B(0, 2 * i)     = g[i][0];
			B(1, 2 * i + 1) = g[i][1];
			B(2, 2 * i)     = g[i][1];
			B(2, 2 * i + 1) = g[i][0];
		}
		const Real c = E / (1 - nu * nu);
		Matrix3r   D;
		D << c, c * nu, 0, c * nu, c, 0, 0, 0, c * 0.5 * (1 - nu);
		const Eigen::Matrix<Real, 6, 6> K = t * ref.area * B.transpose() * D * B;
		for (int i = 0; i < 3; i++)
			out[i] = std::max(K.row(2 * i).cwiseAbs().sum(), K.row(2 * i + 1).cwiseAbs().sum());
	}

} // namespace vgcm
} // namespace yade
