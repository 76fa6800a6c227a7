# SPDX-License-Identifier: GPL-2.0-or-later
"""Macro-properties from the curves of `vgcm.protocols` (formulation §8).

Methods (all stresses and strains compression-positive):

* E, nu — least-squares lines over the pre-peak samples whose load lies between
  `lo` and `hi` of the peak load: E = d(load)/d(eps_a), nu = -d(eps_l)/d(eps_a).
  The scripts use 5 % to 25 % (`modulus_range`): the elastic part.  Measured on
  the default specimens at 1/64 of the source's rate: cracking starts (70
  cracks, 0.5 % of the points) at 14 % (flexible) and 18 % (rigid) of the
  peak; 5-25 % gives E = 25.5 / 26.5 GPa, nu = 0.24 / 0.24, 5-15 % the same
  within 0.3 GPa and 0.015, while 10-50 % gives nu = 0.48 / 0.73 from the
  dilatancy of the cracks.  The load is sigma_a (uniaxial), sigma_a - p
  (biaxial) or the tensile stress (direct tension).  A regression over a
  range, not a tangent at one point, so the sampling noise averages out.
* peak — the first maximum of the load that is followed by a drop of more than
  `drop` (5 %) of it, skipping the first `skip` samples (the velocity ramp,
  at least 5: `vgcm.protocols.peak_skip`); without such a
  drop, the largest load of the curve.  A Brazilian disc splits, then the
  platens compact the halves and the load can rise again: the strength is the
  first peak.
* Brazilian — sigma_t,ind = 2 P_max / (pi D t).
* Mohr-Coulomb — least-squares line sigma_1 = sigma_c' + k sigma_3 through the
  peaks; sin(phi) = (k - 1)/(k + 1), c = sigma_c' (1 - sin phi) / (2 cos phi).
* Hoek-Brown — sigma_1 = sigma_3 + sigma_c (m sigma_3 / sigma_c + 1)^0.5 with
  sigma_c fixed from the uniaxial test; m by least squares (scipy)."""
import math

import numpy as np


def elastic_moduli(eps_a, load, eps_l=None, lo=0.1, hi=0.5, skip=5, drop=0.05):
    """(E, nu) by regression over the rising branch between lo and hi x the peak load (`peak`).
    nu is None without eps_l.  Raises ValueError if fewer than 3 samples fall in the range."""
    eps_a, load = np.asarray(eps_a, float), np.asarray(load, float)
    if not 0 <= lo < hi <= 1:
        raise ValueError(f"need 0 <= lo < hi <= 1, got lo={lo!r}, hi={hi!r}")
    top, _ = peak(eps_a, load, drop=drop, skip=skip)
    ip = int(np.nonzero(load == top)[0][0])
    sel = np.zeros(len(load), bool)
    sel[:ip + 1] = (load[:ip + 1] >= lo * top) & (load[:ip + 1] <= hi * top)
    if sel.sum() < 3:
        raise ValueError(f"only {int(sel.sum())} samples between {lo:g} and {hi:g} of the peak: sample more often "
                         "(Loading.sample_every) or load more slowly")
    E = float(np.polyfit(eps_a[sel], load[sel], 1)[0])
    nu = None
    if eps_l is not None:
        nu = float(-np.polyfit(eps_a[sel], np.asarray(eps_l, float)[sel], 1)[0])
    return E, nu


class FirstPeak:
    """The peak rule, one sample at a time: the first maximum followed by a drop of `drop` x it,
    ignoring maxima among the first `skip` samples.  Used by `peak` and by the running tests
    (vgcm.protocols), which stop on it."""

    def __init__(self, drop=0.05, skip=5):
        self.drop, self.skip = drop, skip
        self.n, self.max, self.max_index, self.max_strain = 0, -np.inf, -1, None
        self.found = None          # (load, strain) once confirmed

    def add(self, load, strain):
        """Feed one sample; returns the confirmed peak (load, strain) or None."""
        if load > self.max:
            self.max, self.max_index, self.max_strain = load, self.n, strain
        self.n += 1
        if self.found is None and self.max > 0 and self.max_index >= self.skip and load < (1 - self.drop) * self.max:
            self.found = (self.max, self.max_strain)
        return self.found


def peak(strain, load, drop=0.05, skip=5):
    """(peak load, strain at the peak) by `FirstPeak`; without a confirmed peak, the largest load."""
    fp = FirstPeak(drop, skip)
    for v, e in zip(np.asarray(load, float), np.asarray(strain, float)):
        if fp.add(v, e):
            break
    return tuple(float(x) for x in (fp.found or (fp.max, fp.max_strain)))


def brazilian_strength(p_max, diameter, thickness):
    """sigma_t,ind = 2 P / (pi D t) [Pa]."""
    return 2.0 * p_max / (math.pi * diameter * thickness)


def mohr_coulomb(sigma3, sigma1):
    """Least-squares Mohr-Coulomb fit of peak states: dict c [Pa], phi_deg, k, sigma_c_fit [Pa]."""
    s3, s1 = np.asarray(sigma3, float), np.asarray(sigma1, float)
    if len(s3) < 2 or np.ptp(s3) == 0:
        raise ValueError("the Mohr-Coulomb fit needs peaks at two or more different confinements")
    k, sc = np.polyfit(s3, s1, 1)
    if k <= 1:
        raise ValueError(f"the peaks give k = {k:g} <= 1 (no friction angle)")
    sphi = (k - 1) / (k + 1)
    phi = math.asin(sphi)
    return {"c": float(sc * (1 - sphi) / (2 * math.cos(phi))), "phi_deg": math.degrees(phi), "k": float(k),
            "sigma_c_fit": float(sc)}


def mohr_coulomb_sigma1(sigma3, c, phi_deg):
    """sigma_1 at failure for confinement sigma_3 (the inverse of `mohr_coulomb`)."""
    phi = math.radians(phi_deg)
    k = (1 + math.sin(phi)) / (1 - math.sin(phi))
    return 2 * c * math.cos(phi) / (1 - math.sin(phi)) + k * np.asarray(sigma3, float)


def hoek_brown(sigma3, sigma1, sigma_c):
    """Hoek-Brown m with sigma_c fixed (least squares, scipy): dict hb_m, rms [Pa]."""
    from scipy.optimize import least_squares
    s3, s1 = np.asarray(sigma3, float), np.asarray(sigma1, float)
    if not sigma_c > 0:
        raise ValueError(f"sigma_c must be > 0, got {sigma_c!r}")

    def resid(m):
        return hoek_brown_sigma1(s3, sigma_c, m[0]) - s1
    sol = least_squares(resid, x0=[10.0], bounds=([1e-6], [1e4]))
    return {"hb_m": float(sol.x[0]), "rms": float(np.sqrt(np.mean(sol.fun ** 2)))}


def hoek_brown_sigma1(sigma3, sigma_c, m):
    """sigma_1 = sigma_3 + sigma_c (m sigma_3/sigma_c + 1)^0.5."""
    s3 = np.asarray(sigma3, float)
    return s3 + sigma_c * np.sqrt(np.maximum(m * s3 / sigma_c + 1, 0))


def mean_triangle_stress(asm, center=None, radius=None):
    """Area-weighted mean (sxx, syy, sxy) of the flexible cells' triangles [Pa, tension > 0],
    optionally only of the triangles whose reference centroid lies within `radius` of `center`.
    The triangle stresses are rotated back from their co-rotated frames."""
    from yade.wrapper import Omega
    O = Omega()
    nodes, tris = asm.nodes, asm.triangles
    p = nodes[tris]
    cen = p.mean(axis=1)
    area = 0.5 * np.abs((p[:, 1, 0] - p[:, 0, 0]) * (p[:, 2, 1] - p[:, 0, 1])
                        - (p[:, 1, 1] - p[:, 0, 1]) * (p[:, 2, 0] - p[:, 0, 0]))
    total, w = np.zeros(3), 0.0
    for c in range(len(asm.cells)):
        f, k = asm.cells["first_triangle"][c], asm.cells["n_vertices"][c]
        sel = np.arange(f, f + k)
        if radius is not None:
            sel = sel[np.hypot(*(cen[sel] - np.asarray(center)).T) <= radius]
            if not len(sel):
                continue
        sh = O.bodies[c].shape
        if not sh.flexible:
            continue
        st, ang = np.array([tuple(s) for s in sh.stress]), np.array(sh.triangleAngle)
        for i in sel:
            s = _rotate(st[i - f], ang[i - f])
            total += area[i] * s
            w += area[i]
    if w == 0:
        raise ValueError("no flexible triangle in the region")
    return total / w


def _rotate(s, a):
    """Stress (sxx, syy, sxy) given in a frame rotated by a, back to the global frame."""
    c, sn = math.cos(a), math.sin(a)
    sxx, syy, sxy = s
    return np.array([c * c * sxx + sn * sn * syy - 2 * c * sn * sxy,
                     sn * sn * sxx + c * c * syy + 2 * c * sn * sxy,
                     c * sn * (sxx - syy) + (c * c - sn * sn) * sxy])
