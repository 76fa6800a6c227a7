// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — the micro-parameters of a VGCM2D material (formulation §4, §6, §9).
#pragma once
#include "VgcmPointLaw.hpp"
#include <core/Material.hpp>

namespace yade {

class VgcmMat : public Material {
public:
	enum Law { BRITTLE = 0, BILINEAR = 1 };
	//! throws std::invalid_argument naming the first bad attribute and its allowed range
	void validate() const;
	//! BRITTLE or BILINEAR from the `law` string (validated)
	Law lawKind() const;
	enum Damage { PLASTIC = 0, CURRENT = 1 };
	//! PLASTIC or CURRENT from the `damage` string (validated)
	Damage damageKind() const;
	//! elastic energy per unit area at the tensile / shear peak [N/m]
	Real elasticEnergyTension() const { return 0.5 * sigmaT * sigmaT / kn; }
	Real elasticEnergyShear() const { return 0.5 * tau * tau / (eta * kn); }
	//! parameters of one local contact point carrying the contact area `area` (F27-F30)
	vgcm::PointParams pointParams(Real area) const;

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(VgcmMat, Material,
		"Material of VGCM2D cells (rigid or flexible) and of their edge contacts (formulation §4, §6, §9). "
		"Defaults: the flexible-brittle set of Table 1 (granite). Call :yref:`VgcmMat.validate` (done by "
		"``vgcm.material`` and when a scene is built) to check every value. ``vgcm.material`` and the lab scripts take "
		"these attributes as keywords in snake_case (sigmaT: ``sigma_t``, feYoung: ``fe_young``, fePoisson: ``fe_poisson``; "
		"the others by the same name).",
		((Real,kn,211.56e8*1e3,,"$K_n$: normal contact stiffness per unit contact area [Pa/m]; $k_n^J = K_n A_c^J$ (F27). Must be > 0."))
		((Real,eta,0.285,,"$\\eta = k_s/k_n$: shear to normal stiffness ratio (F28) [-]. Must be >= 0."))
		((Real,mu,0.40,,"$\\mu_c$: contact friction coefficient (F30) [-]. Must be >= 0."))
		((Real,sigmaT,13.7e6,,"$\\sigma_{n,t}$: contact tensile strength; $F_{n,max} = \\sigma_{n,t} A_c^J$ (F29) [Pa]. Must be >= 0."))
		((Real,tau,48.8e6,,"$\\tau$: contact cohesion; $C_{max} = \\tau A_c^J$ (F30) [Pa]. Must be >= 0."))
		((Real,gfn,0,,"$G_{f,n}$: mode-I fracture energy per unit area, bilinear law only [N/m]; must be >= the elastic energy at the tensile peak $\\sigma_{n,t}^2/(2K_n)$ (equality = brittle)."))
		((Real,gfs,0,,"$G_{f,s}$: mode-II fracture energy per unit area, bilinear law only [N/m]; must be >= $\\tau^2/(2\\eta K_n)$."))
		((std::string,law,"brittle",,"Contact law: ``'brittle'`` (Mohr-Coulomb with tension cut-off) or ``'bilinear'`` (linear softening with damage, fracture energies :yref:`gfn<VgcmMat.gfn>`, :yref:`gfs<VgcmMat.gfs>`)."))
		((std::string,damage,"current",,"How the bilinear law grows its damage D_c = min(1, D_n + D_s), which lowers both strengths to "
			"$F_{n,max}(1-D_c)$ and $C_{max}(1-D_c) + \\mu_c F^N$ (formulation §4); no effect on ``law='brittle'``, the limit "
			"$G_f$ = elastic energy of both. ``'plastic'``: from the irreversible displacement u_p of the returns to "
			"the strength, $D_n = u_{p,n}/u_{f,n}$, $D_s = u_{p,s}/u_{f,s}$. ``'current'`` (default, the source's wording): from the current "
			"total displacements, $D_n = (U_n - u_{e,n})/(u_{f,n} - u_{e,n})$ with the opening $U_n$ and $u_{e,n} = \\sigma_{n,t}/K_n$; "
			"$D_s = (|U_s| - u_{e,s})/(u_{f,s} - u_{e,s})$ with the shear displacement $U_s$ and the onset at the current $F^N$, "
			"$u_{e,s} = \\max(0, C_{max} + \\mu_c F^N)/k_s$; each clipped to [0, 1] and never decreasing. In both "
			"$u_{f,n} = 2G_{f,n}/\\sigma_{n,t}$, $u_{f,s} = 2G_{f,s}/\\tau$ (the total displacement at zero strength), a trial force "
			"beyond the strength returns to it, the springs keep $k_n$, $k_s$ (elastic unloading and reloading), friction "
			"$\\mu_c F^N$ stays while the cohesion softens, and D_c = 1 makes a crack. The two agree on a monotonic path in "
			"tension and in shear at $F^N = 0$. Allowed: ``'plastic'``, ``'current'``."))
		((Real,feYoung,51.6e9,,"$E_{fe}$: Young's modulus of the inner constant-strain triangles (plane stress) [Pa]. Must be > 0."))
		((Real,fePoisson,0.23,,"$\\nu_{fe}$: Poisson's ratio of the inner triangles [-]. Must lie in [0, 0.5)."))
		((Real,thickness,0.08,,"$t$: out-of-plane thickness of cells and contacts [m]; $A_c = \\bar W t$. Must be > 0."))
		,
		/* ctor */ createIndex(); density = 2650;
		,
		.def("validate", &VgcmMat::validate, "Check every attribute; raises ValueError naming the first bad one and its allowed range.")
		.add_property("elasticEnergyTension", &VgcmMat::elasticEnergyTension, "$\\sigma_{n,t}^2/(2K_n)$: elastic energy per unit area at the tensile peak [N/m] (the least admissible :yref:`gfn<VgcmMat.gfn>`).")
		.add_property("elasticEnergyShear", &VgcmMat::elasticEnergyShear, "$\\tau^2/(2\\eta K_n)$: elastic energy per unit area at the shear peak [N/m] (the least admissible :yref:`gfs<VgcmMat.gfs>`).")
	);
	// clang-format on
	REGISTER_CLASS_INDEX(VgcmMat, Material);
};
REGISTER_SERIALIZABLE(VgcmMat);

} // namespace yade
