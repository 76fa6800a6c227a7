# SPDX-License-Identifier: GPL-2.0-or-later
"""Gauss-Lobatto contact points on a Laguerre edge (formulation §3-4).

    vgcm.lobatto.XI[n]        the n points xi on [-1, 1] (both ends included for n >= 2)
    vgcm.lobatto.WEIGHTS[n]   their weights: the fractions of the contact area A_c = W t they carry

for n in COUNTS = (1, 2, 3, 5).  One point is the PCM case: at the reference
point, with d_v = 0.  The table lives in C++, where the contact geometry uses it;
XI and WEIGHTS read it through `yade.wrapper.VgcmLaguerre.lobatto(n)` on first
use, so they need YADE (`yade -x`, or `import yadeimport`).  The offsets of the
points on a contact (F10) are `VgcmGeom.offsets`.
"""

import functools

#: the point counts of the table
COUNTS = (1, 2, 3, 5)


@functools.lru_cache(maxsize=None)
def _table():
    import numpy as np
    from yade.wrapper import VgcmLaguerre

    rules = {n: VgcmLaguerre.lobatto(n) for n in COUNTS}
    return {
        "XI": {n: np.array(r[0], float) for n, r in rules.items()},
        "WEIGHTS": {n: np.array(r[1], float) for n, r in rules.items()},
    }


def __getattr__(name):
    if name in ("XI", "WEIGHTS"):
        return _table()[name]
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
