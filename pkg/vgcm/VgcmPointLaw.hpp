// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — the constitutive law at one local contact point (formulation §4):
// incremental springs (F17-F21), strengths (F29, F30), brittle Mohr-Coulomb
// with tension cut-off, bilinear softening with one damage D_c = min(1, D_n + D_s).
//
// Sign conventions: F^N > 0 in compression; dxn is the normal relative
// displacement increment of B with respect to A (< 0 when approaching);
// dxs the tangential one along the contact tangent t (a scalar in 2D, so the
// rotation of the stored shear force into the new contact plane (F19) amounts
// to keeping the scalar along the current t).
//
// Softening in plastic form: with u_f = 2 G_f / sigma the total displacement at
// zero strength, the envelope "linear up to sigma, linear down to 0 at u_f"
// (area G_f per unit area) is, in terms of the irreversible displacement u_p,
// strength = sigma (1 - u_p/u_f): D = u_p/u_f.  Elastic unloading/reloading with
// k dissipates nothing, so the work to full separation is G_f A exactly.
//
// Softening read from the current displacements (PointParams::current,
// VgcmMat.damage = 'current'): D_n = (U_n - u_e,n)/(u_f,n - u_e,n) with the
// total opening U_n and u_e,n = F_n,max/k_n; D_s = (|U_s| - u_e,s)/(u_f,s - u_e,s)
// with the total shear displacement U_s and the onset at the current F^N,
// u_e,s = max(0, C_max + mu F^N)/k_s; each clipped to [0, 1] and never
// decreasing.  The strengths are the same, F_n,max (1 - D_c) and
// C_max (1 - D_c) + mu F^N; a trial force beyond them returns to them (elastic
// unloading and reloading with k, as in the plastic form).
#pragma once
#include "VgcmMath.hpp"
#include <algorithm>
#include <cmath>

namespace yade {
namespace vgcm {

	struct PointParams {
		Real kn = 0, ks = 0;   // spring stiffnesses k_n^J = K_n A^J, k_s^J = eta k_n^J  (F27, F28)
		Real fnMax = 0;        // sigma_n,t A^J (F29)
		Real cMax  = 0;        // tau A^J (F30)
		Real mu    = 0;        // mu_c
		Real unf = 0, usf = 0; // failure displacements 2 G_f/sigma (bilinear); 0 = brittle
		bool bilinear = false;
		bool current  = false; // bilinear: damage from the current displacements (else the plastic ones)
	};

	//! the brittle parameters of a contact point of normal stiffness kn = K_n A^J (F27) and area A^J: k_s = eta k_n
	//! (F28), the strengths sigma_n,t A^J (F29) and tau A^J (F30); a contact created cohesionless (not cohesive) has
	//! no strength, only friction
	inline PointParams brittleParams(Real kn, Real area, Real eta, Real mu, Real sigmaT, Real tau, bool cohesive)
	{
		PointParams p;
		p.kn    = kn;
		p.ks    = eta * kn;
		p.fnMax = cohesive ? sigmaT * area : 0;
		p.cMax  = cohesive ? tau * area : 0;
		p.mu    = mu;
		return p;
	}

	//! 1/eta of a contact, 0 without a shear spring (eta = 0: no shear energy)
	inline Real invEta(Real eta) { return eta > 0 ? 1 / eta : Real(0); }
	//! spring energy F_N^2/2k_n + F_S^2/2k_s of one point (k_s = eta k_n; one division)
	inline Real springEnergy(Real fn, Real fs, Real kn, Real invEta) { return 0.5 * (fn * fn + fs * fs * invEta) / kn; }

	struct PointState {
		Real fn     = 0;     // normal force, compression > 0
		Real fs     = 0;     // shear force along the current tangent
		Real dn     = 0;     // D_n (plastic reading: u_p,n / u_f,n)
		Real ds     = 0;     // D_s (plastic reading: u_p,s / u_f,s)
		bool broken = false; // D_c = 1 (or brittle failure): cohesionless, pure friction
		Real gap    = 0;     // broken: opening beyond contact, >= 0 [m]
		Real un     = 0;     // current reading: total normal opening sum(dxn), > 0 opening [m]
		Real us     = 0;     // current reading: total shear displacement -sum(dxs), F^S = k_s U_s while elastic [m]
		Real damage() const { return broken ? Real(1) : std::min(Real(1), dn + ds); }
	};

	enum CrackType { NO_CRACK = 0, TENSILE_CRACK = 1, SHEAR_CRACK = 2 };

	struct PointStepResult {
		CrackType crack              = NO_CRACK; // set on the step the point breaks
		Real      dissipatedDamage   = 0;        // work of softening this step [J]
		Real      dissipatedFriction = 0;        // frictional sliding work this step [J]
	};

	//! G_f at its elastic limit (u_f <= u_e = fMax/k, equality up to rounding): the point breaks at its peak
	inline bool atElasticLimit(Real k, Real fMax, Real uf)
	{
		const Real soft = uf > 0 ? fMax / uf : 0; // strength lost per unit of displacement
		return k - soft <= k * 1e-12;
	}
	//! damage of a linear softening branch from u_e (strength intact) to u_f (strength 0) at displacement u, in [0, 1]
	inline Real branchDamage(Real u, Real ue, Real uf)
	{
		if (!(u > ue)) return 0;
		if (!(uf > ue)) return 1; // the onset lies at or beyond u_f: no branch left
		return std::min(Real(1), (u - ue) / (uf - ue));
	}

	//! the strength checks of the bilinear law with the damage read from the current displacements U_n, U_s (see the
	//! file header); fn, fsTrial: the trial forces in, the returned ones out; returns D_c.  The work of a return is
	//! its slip times the mean strength before and after it (exact on the branch and on a plateau).
	inline Real currentSoftening(PointState& s, const PointParams& p, Real dxn, Real dxs, Real& fn, Real& fsTrial, PointStepResult& r)
	{
		s.un += dxn;
		s.us -= dxs;
		Real dc = s.damage();
		// tension cut-off: -F^N <= F_n,max (1 - D_c), D_n from U_n
		const bool nLimit = atElasticLimit(p.kn, p.fnMax, p.unf);
		Real       dcOld  = dc;
		if (!nLimit) {
			s.dn = std::max(s.dn, branchDamage(s.un, p.fnMax / p.kn, p.unf));
			dc   = std::min(Real(1), s.dn + s.ds);
		}
		if (-fn > p.fnMax * (1 - dc)) {
			if (nLimit) dc = 1;
			else {
				const Real dup = (-fn - p.fnMax * (1 - dc)) / p.kn;
				r.dissipatedDamage += p.fnMax * (1 - 0.5 * (dcOld + dc)) * dup;
				fn = -p.fnMax * (1 - dc);
			}
		}
		if (!(dc < 1) || !(p.ks > 0)) return dc;
		// Mohr-Coulomb: |F^S| <= C_max (1 - D_c) + mu F^N, D_s from |U_s| with the onset at the current F^N
		const bool sLimit = atElasticLimit(p.ks, p.cMax, p.usf);
		dcOld             = dc;
		if (!sLimit) {
			const Real onset = std::max(Real(0), p.cMax + p.mu * fn) / p.ks;
			s.ds             = std::max(s.ds, branchDamage(std::abs(s.us), onset, p.usf));
			dc               = std::min(Real(1), s.dn + s.ds);
		}
		const Real fsMax = std::max(Real(0), p.cMax * (1 - dc) + p.mu * fn);
		if (std::abs(fsTrial) > fsMax) {
			if (sLimit) dc = 1;
			else {
				const Real dup = (std::abs(fsTrial) - fsMax) / p.ks;
				r.dissipatedDamage += p.cMax * (1 - 0.5 * (dcOld + dc)) * dup; // cohesive part
				r.dissipatedFriction += std::max(Real(0), p.mu * fn) * dup;    // frictional part
				fsTrial = std::copysign(fsMax, fsTrial);
			}
		}
		return dc;
	}

	// One step at one point: trial springs, then the strength checks.
	inline PointStepResult pointStep(PointState& s, const PointParams& p, Real dxn, Real dxs)
	{
		PointStepResult r;
		const Real      fnTrial = s.fn - p.kn * dxn; // (F17, F20)
		Real            fsTrial = s.fs - p.ks * dxs; // (F18, F19, F21)
		if (!s.broken) {
			Real fn = fnTrial;
			Real dc = p.current ? currentSoftening(s, p, dxn, dxs, fn, fsTrial, r) : s.damage();
			if (!p.current) { // the plastic reading
				// tension cut-off (F29): -F^N <= F_n,max (1 - D_c)
				if (-fnTrial > p.fnMax * (1 - dc)) {
					const Real soft = p.bilinear && p.unf > 0 ? p.fnMax / p.unf : 0; // strength lost per unit u_p
					if (!p.bilinear || atElasticLimit(p.kn, p.fnMax, p.unf)) {
						dc = 1; // brittle, or G_f at its elastic limit: breaks at once
					} else {
						const Real dup = (-fnTrial - p.fnMax * (1 - dc)) / (p.kn - soft);
						const Real dd  = std::min(dup / p.unf, Real(1) - dc);
						r.dissipatedDamage += p.fnMax * (1 - dc - 0.5 * dd) * dd * p.unf; // integral of F du_p
						s.dn += dd;
						dc = std::min(Real(1), s.dn + s.ds);
						fn = -p.fnMax * (1 - dc);
					}
				}
				// Mohr-Coulomb (F30): |F^S| <= C_max (1 - D_c) + mu F^N
				if (dc < 1) {
					const Real fsMax = std::max(Real(0), p.cMax * (1 - dc) + p.mu * fn);
					if (std::abs(fsTrial) > fsMax) {
						const Real soft = p.bilinear && p.usf > 0 ? p.cMax / p.usf : 0;
						if (!p.bilinear || atElasticLimit(p.ks, p.cMax, p.usf)) {
							dc = 1;
						} else {
							const Real dup = (std::abs(fsTrial) - fsMax) / (p.ks - soft);
							const Real dd  = std::min(dup / p.usf, Real(1) - dc);
							r.dissipatedDamage += p.cMax * (1 - dc - 0.5 * dd) * dd * p.usf; // cohesive part
							r.dissipatedFriction += std::max(Real(0), p.mu * fn) * dup;      // frictional part
							s.ds += dd;
							dc      = std::min(Real(1), s.dn + s.ds);
							fsTrial = std::copysign(std::max(Real(0), p.cMax * (1 - dc) + p.mu * fn), fsTrial);
						}
					}
				}
			}
			if (dc < 1) {
				s.fn = fn;
				s.fs = fsTrial;
				return r;
			}
			// the point breaks now: a crack (formulation §4, crack bookkeeping)
			s.broken = true;
			r.crack  = fnTrial < 0 ? TENSILE_CRACK : SHEAR_CRACK;
			if (!p.bilinear || r.dissipatedDamage == 0) { // brittle: the spring energy at the peak is released
				const Real fnT = std::min(Real(0), fnTrial);
				r.dissipatedDamage += 0.5 * fnT * fnT / p.kn;
			}
		}
		// broken: cohesionless, no tension, pure friction.  (F16) the local overlap U is tracked, so an
		// open crack pushes back only once it has closed again: F^N = k_n max(0, U), gap = max(0, -U).
		// (Clamping F^N at 0 without the gap would let any reversal of an opening push the faces
		// apart again: a ratchet that inflates a cracked specimen.)
		const Real U     = fnTrial / p.kn - s.gap;
		s.fn             = p.kn * std::max(Real(0), U);
		s.gap            = std::max(Real(0), -U);
		const Real fsMax = p.mu * s.fn;
		if (std::abs(fsTrial) > fsMax) {
			if (p.ks > 0) r.dissipatedFriction += fsMax * (std::abs(fsTrial) - fsMax) / p.ks;
			fsTrial = std::copysign(fsMax, fsTrial);
		}
		s.fs = fsTrial;
		return r;
	}

} // namespace vgcm
} // namespace yade
