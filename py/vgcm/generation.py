# SPDX-License-Identifier: GPL-2.0-or-later
"""What a specimen is made of: `GenerationParams` (formulation §2), their
validation, and the specimen outline they describe.

Every check runs before any work and raises ``ValueError`` naming the
parameter and the allowed range.  `vgcm.generate` takes the same fields as
keywords.
"""

import math
from dataclasses import asdict, dataclass

from .parameters import LAB, check

SHAPES = ("rectangle", "disc")


@dataclass(frozen=True)
class GenerationParams:
    """What `vgcm.generate` builds. Lengths in metres.

    shape        'rectangle' (width x height, corner at the origin) or
                 'disc' (diameter, centred at the origin)
    dmin, dmax   grain diameters: radii uniform on [dmin/2, dmax/2]
    porosity     generation porosity n in (0, 1): the particle count is
                 N = round((1 - n) A / (pi r_mean^2)), r_mean = (dmin + dmax)/4
    seed         integer >= 0; same seed -> identical assembly
    thickness    out-of-plane thickness t (contact area A_c = W t); None: VgcmMat.thickness's default
    segments     disc only: polygon sides of the outline (default: sides no
                 longer than dmin/4); the relative area error of the outline
                 against the circle is ~ (2 pi/segments)^2 / 6
    unbalanced   relaxation stops when YADE's unbalanced force falls below it
    max_steps    relaxation step budget; exceeding it is an error
    inner_margin inner node = circle centre if its distance to every cell
                 edge is >= inner_margin * sqrt(cell area), else the cell's
                 area centroid
    snap         power vertices closer than snap * dmin are merged
    """

    shape: str = "rectangle"
    width: float = LAB["width"].default
    height: float = LAB["height"].default
    diameter: float = LAB["diameter"].default
    dmin: float = LAB["dmin"].default
    dmax: float = LAB["dmax"].default
    porosity: float = LAB["porosity"].default
    seed: int = LAB["seed"].default
    thickness: float = None
    segments: int = 0
    unbalanced: float = 0.01
    max_steps: int = 200000
    inner_margin: float = 0.05
    snap: float = 1e-9

    def __post_init__(self):
        if self.thickness is None:  # the material's (vgcm.material.FE_DEFAULTS)
            from .material import FE_DEFAULTS

            object.__setattr__(self, "thickness", FE_DEFAULTS["thickness"])
        _check(self)

    def as_dict(self):
        return asdict(self)

    # derived quantities ---------------------------------------------------
    def specimen_area(self):
        """Area of the exact specimen (rectangle, or circle for the disc)."""
        if self.shape == "rectangle":
            return self.width * self.height
        return math.pi * self.diameter**2 / 4

    def particle_count(self):
        rmean = 0.25 * (self.dmin + self.dmax)
        return max(1, int(round((1 - self.porosity) * self.specimen_area() / (math.pi * rmean**2))))

    def disc_segments(self):
        if self.segments:
            return self.segments
        return max(64, int(math.ceil(math.pi * self.diameter / (0.25 * self.dmin))))


def _positive(name, value):
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")


def _check(gp):
    if gp.shape not in SHAPES:
        raise ValueError(f"shape must be one of {SHAPES}, got {gp.shape!r}")
    names = ("width", "height") if gp.shape == "rectangle" else ("diameter",)
    for name in names + ("dmin", "dmax", "porosity", "seed", "thickness"):  # the script parameters' own ranges
        object.__setattr__(gp, name, check(name, getattr(gp, name)))
    for name in ("unbalanced", "inner_margin"):
        _positive(name, getattr(gp, name))
    if gp.dmin > gp.dmax:
        raise ValueError(f"dmin must be <= dmax, got dmin={gp.dmin!r} > dmax={gp.dmax!r}")
    for name in names:
        if getattr(gp, name) < gp.dmax:
            raise ValueError(
                f"{name} must be >= dmax (the specimen must hold a grain), "
                f"got {name}={getattr(gp, name)!r} < dmax={gp.dmax!r}"
            )
    if gp.shape == "disc" and gp.segments and (not isinstance(gp.segments, int) or gp.segments < 16):
        raise ValueError(f"segments must be an integer >= 16 (or 0 for automatic), got {gp.segments!r}")
    if not isinstance(gp.max_steps, int) or gp.max_steps < 1:
        raise ValueError(f"max_steps must be an integer >= 1, got {gp.max_steps!r}")
    if not 0 <= gp.snap < 0.01:
        raise ValueError(f"snap must lie in [0, 0.01) (a fraction of dmin), got {gp.snap!r}")
    if gp.inner_margin >= 0.5:
        raise ValueError(f"inner_margin must lie in (0, 0.5), got {gp.inner_margin!r}")


def outline(gp):
    """The outline of the specimen of GenerationParams `gp` as a convex CCW polygon, a list of (x, y)."""
    if gp.shape == "rectangle":
        width, height = gp.width, gp.height
        return [(0.0, 0.0), (width, 0.0), (width, height), (0.0, height)]
    m, r = gp.disc_segments(), 0.5 * gp.diameter
    return [(r * math.cos(2 * math.pi * k / m), r * math.sin(2 * math.pi * k / m)) for k in range(m)]
