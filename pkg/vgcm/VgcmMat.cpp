// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — VgcmMat validation.
#include "VgcmMat.hpp"
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace yade {
YADE_PLUGIN((VgcmMat));

namespace {
	[[noreturn]] void bad(const char* name, Real value, const char* range)
	{
		std::ostringstream o;
		o << "VgcmMat." << name << " must be " << range << ", got " << value;
		throw std::invalid_argument(o.str());
	}
}

VgcmMat::Law VgcmMat::lawKind() const
{
	if (law == "brittle") return BRITTLE;
	if (law == "bilinear") return BILINEAR;
	throw std::invalid_argument("VgcmMat.law must be 'brittle' or 'bilinear', got '" + law + "'");
}

VgcmMat::Damage VgcmMat::damageKind() const
{
	if (damage == "plastic") return PLASTIC;
	if (damage == "current") return CURRENT;
	throw std::invalid_argument("VgcmMat.damage must be 'plastic' or 'current', got '" + damage + "'");
}

vgcm::PointParams VgcmMat::pointParams(Real area) const
{
	vgcm::PointParams p = vgcm::brittleParams(kn * area, area, eta, mu, sigmaT, tau, true); // (F27-F30)
	p.bilinear          = lawKind() == BILINEAR;
	if (p.bilinear) { // u_f = 2 G_f / sigma: the bilinear envelope encloses G_f per unit area
		p.unf     = sigmaT > 0 ? 2 * gfn / sigmaT : 0;
		p.usf     = tau > 0 ? 2 * gfs / tau : 0;
		p.current = damageKind() == CURRENT;
	}
	return p;
}

void VgcmMat::validate() const
{
	auto finite = [](Real v) { return std::isfinite(double(v)); };
	if (!(finite(kn) && kn > 0)) bad("kn", kn, "> 0 [Pa/m]");
	if (!(finite(eta) && eta >= 0)) bad("eta", eta, ">= 0");
	if (!(finite(mu) && mu >= 0)) bad("mu", mu, ">= 0");
	if (!(finite(sigmaT) && sigmaT >= 0)) bad("sigmaT", sigmaT, ">= 0 [Pa]");
	if (!(finite(tau) && tau >= 0)) bad("tau", tau, ">= 0 [Pa]");
	if (!(finite(feYoung) && feYoung > 0)) bad("feYoung", feYoung, "> 0 [Pa]");
	if (!(finite(fePoisson) && fePoisson >= 0 && fePoisson < 0.5)) bad("fePoisson", fePoisson, "in [0, 0.5)");
	if (!(finite(thickness) && thickness > 0)) bad("thickness", thickness, "> 0 [m]");
	if (!(finite(density) && density > 0)) bad("density", density, "> 0 [kg/m^3]");
	damageKind();
	if (lawKind() == BILINEAR) {
		// a fracture energy below the elastic energy at peak would need a snap-back
		const Real en = elasticEnergyTension(), es = eta > 0 ? elasticEnergyShear() : 0;
		if (!(finite(gfn) && gfn >= en * (1 - 1e-12))) {
			std::ostringstream r;
			r << ">= sigmaT^2/(2 kn) = " << en << " N/m (the elastic energy at the tensile peak) for law='bilinear'";
			bad("gfn", gfn, r.str().c_str());
		}
		if (!(finite(gfs) && gfs >= es * (1 - 1e-12))) {
			std::ostringstream r;
			r << ">= tau^2/(2 eta kn) = " << es << " N/m (the elastic energy at the shear peak) for law='bilinear'";
			bad("gfs", gfs, r.str().c_str());
		}
		if (eta == 0 && tau > 0) bad("eta", eta, "> 0 for law='bilinear' with tau > 0 (shear softening needs a shear stiffness)");
	}
}

} // namespace yade
