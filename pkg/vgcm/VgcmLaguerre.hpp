// SPDX-License-Identifier: GPL-2.0-or-later
// vgcm — Laguerre (power) tessellation of weighted seeds clipped to a convex
// specimen outline (formulation §2, step 4), computed with CGAL's
// Regular_triangulation_2 and exposed to Python as VgcmLaguerre.tessellate; and the Lobatto table
// of the edges (VgcmLobatto.hpp) for Python, as VgcmLaguerre.lobatto.
#pragma once
#include <lib/serialization/Serializable.hpp>

namespace yade {

class VgcmLaguerre : public Serializable {
public:
	/* Power cells of seeds (x_i, y_i) with weights r_i^2, clipped to the convex
	   CCW polygon (bx, by).  Returns a dict:
	     vertices[i]   : list of (x, y), CCW, of the clipped cell of seed i (empty if none)
	     neighbours[i] : for edge k (vertex k -> k+1) the seed across it, or
	                     -(s+1) when the edge lies on boundary side s (bx[s],by[s] -> bx[s+1],by[s+1])
	     hidden        : seeds whose cell is empty (hidden weighted points, duplicates,
	                     cells entirely outside the outline)
	   Power vertices closer than `snap` are merged before clipping, so that zero-length
	   edges (co-circular seeds) disappear consistently from every cell. */
	static boost::python::dict tessellate(
	        const boost::python::list& x,
	        const boost::python::list& y,
	        const boost::python::list& r,
	        const boost::python::list& bx,
	        const boost::python::list& by,
	        double                     snap);
	//! the Gauss-Lobatto rule of n points of an edge (VgcmLobatto.hpp): (xi in [-1, 1], weights as fractions of the edge)
	static boost::python::tuple lobatto(int n);

	// clang-format off
	YADE_CLASS_BASE_DOC_ATTRS_CTOR_PY(VgcmLaguerre, Serializable,
		"Laguerre (power) tessellation for vgcm assemblies (formulation §2.4): the regular "
		"triangulation of the seeds with weights $R^2$ (CGAL ``Regular_triangulation_2``) and its "
		"dual, each cell clipped to the convex specimen outline. Used by ``vgcm.generate``; call "
		":yref:`VgcmLaguerre.tessellate` directly for custom outlines. Also the Lobatto points of the edges' "
		"contacts (:yref:`VgcmLaguerre.lobatto`, read by ``vgcm.lobatto``).",
		/* attrs */,
		/* ctor */,
		.def("tessellate", &VgcmLaguerre::tessellate,
		     (boost::python::arg("x"), boost::python::arg("y"), boost::python::arg("r"),
		      boost::python::arg("bx"), boost::python::arg("by"), boost::python::arg("snap") = 0.0),
		     "Power cells of seeds ``(x[i], y[i])`` with weights ``r[i]**2`` clipped to the convex CCW "
		     "polygon ``(bx, by)``. Returns a dict with ``vertices`` (per seed, CCW list of (x, y)), "
		     "``neighbours`` (per seed and edge k from vertex k to k+1: the seed across, or ``-(s+1)`` "
		     "on boundary side s) and ``hidden`` (seeds with an empty cell). Power vertices closer "
		     "than ``snap`` are merged first, consistently for all cells.")
		.staticmethod("tessellate")
		.def("lobatto", &VgcmLaguerre::lobatto, (boost::python::arg("n")),
		     "The Gauss-Lobatto points of a Laguerre edge that the contacts use (formulation §4; "
		     ":yref:`Ig2_VgcmCell_VgcmCell_VgcmGeom.points`): ``(xi, weights)``, two lists of ``n`` floats, the "
		     "positions ``xi`` in [-1, 1] along the edge (ends included for ``n`` > 1) and the weights as fractions of "
		     "the edge (they sum to 1). ``n`` must be 1 (PCM: one point, at the reference point), 2, 3 or 5; any other "
		     "value raises ValueError.")
		.staticmethod("lobatto")
	);
	// clang-format on
};
REGISTER_SERIALIZABLE(VgcmLaguerre);

} // namespace yade
