# SPDX-License-Identifier: GPL-2.0-or-later
"""vgcm — flexible Laguerre particles for rock fracture (VGCM2D family), a YADE plugin.

    import vgcm
    a = vgcm.generate()                  # 80 x 160 mm, D 2-4 mm, seed 1
    a.plot("specimen.png"); a.to_vtk("specimen.vtk"); a.save("specimen.npz")
    h = vgcm.build(a, vgcm.material()); vgcm.run(1000)   # O.run(1000, True) that never loses an error

The C++ classes (Vgcm...) live in yade.wrapper.
"""
from .params import GenerationParams
from .assembly import Assembly, from_circles, generate
from .material import material, TABLE1
from .scene import build, run, MODELS
from . import lobatto, protocols, macro

__all__ = ["Assembly", "from_circles", "GenerationParams", "MODELS", "build", "generate", "lobatto", "macro", "material", "protocols", "run", "TABLE1"]
