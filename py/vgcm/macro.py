# SPDX-License-Identifier: GPL-2.0-or-later
"""Macro-properties from the curves of `vgcm.protocols` (formulation §8).

Methods (all stresses and strains compression-positive):

* E, nu — least-squares lines over the pre-peak samples whose load lies between
  `lo` and `hi` of the peak load: E = d(load)/d(eps_a), nu = -d(eps_l)/d(eps_a).
  The default range, 2 % to 10 % (`vgcm.parameters.ELASTIC_RANGE`, the lab tests'
  `modulus_range`), is the elastic part, below the load where cracking starts
  (docs/lab-tests.md); 5-25 % is every result's second figure.  The load is sigma_a
  (uniaxial), sigma_a - p (biaxial) or the tensile stress (direct tension).  A
  regression over a range, not a tangent at one point, so the sampling noise
  averages out.
* peak — the first maximum of the load that is followed by a drop of more than
  `drop` (5 %) of it, skipping the first `skip` samples (the velocity ramp,
  at least 5: `vgcm.loading.peak_skip`); without such a
  drop, the largest load of the curve.  A Brazilian disc splits, then the
  platens compact the halves and the load can rise again: the strength is the
  first peak.
* post-peak ratio — how far the strain goes past the peak before the load has fallen to
  `fraction` (0.7) of it, over the strain at the peak: (eps_f - eps_p) / eps_p, the peak by the
  rule above.  Small: a sudden drop (brittle); large: a gradual one.  The lab tests stop once
  the load is below `Loading.stop_fraction` (0.7) of the peak or past
  `Loading.post_peak_strain` (1.5) x the strain at the peak, so 0.7 is the deepest drop a
  default run records and a run that stops on the strain rule has a ratio > 0.5 (None here).
* Brazilian — sigma_t,ind = 2 P_max / (pi D t).
* Mohr-Coulomb — a line sigma_1 = intercept + k sigma_3 through the peaks;
  sin(phi) = (k - 1)/(k + 1), c = intercept (1 - sin phi) / (2 cos phi).  Two
  fits: free intercept (`mohr_coulomb`: intercept sigma_c' and k by least
  squares) and anchored at the measured uniaxial sigma_c (`mohr_coulomb_anchored`:
  intercept sigma_c, k by least squares); `mohr_coulomb_fits` gives both over
  every confinement and over a range of sigma_3 (the envelope's `fit_range`).
* Hoek-Brown — sigma_1 = sigma_3 + sigma_c (m sigma_3 / sigma_c + 1)^0.5 with
  sigma_c fixed from the uniaxial test; m by least squares (scipy)."""

import math

import numpy as np

from .parameters import ELASTIC_RANGE


def elastic_moduli(eps_a, load, eps_l=None, lo=ELASTIC_RANGE[0], hi=ELASTIC_RANGE[1], skip=5, drop=0.05, cracks=None):
    """(E, nu) by regression over the rising branch between lo and hi x the peak load (`peak`; cracks: the
    broken points at each sample, or None).  nu is None without eps_l.  Raises ValueError if fewer than 3
    samples fall in the range."""
    eps_a, load = np.asarray(eps_a, float), np.asarray(load, float)
    if not 0 <= lo < hi <= 1:
        raise ValueError(f"need 0 <= lo < hi <= 1, got lo={lo!r}, hi={hi!r}")
    top, _ = peak(eps_a, load, drop=drop, skip=skip, cracks=cracks)
    ip = int(np.nonzero(load == top)[0][0])
    sel = np.zeros(len(load), bool)
    sel[: ip + 1] = (load[: ip + 1] >= lo * top) & (load[: ip + 1] <= hi * top)
    if sel.sum() < 3:
        raise ValueError(
            f"only {int(sel.sum())} samples between {lo:g} and {hi:g} of the peak: sample more often "
            "(Loading.sample_every) or load more slowly"
        )
    E = float(np.polyfit(eps_a[sel], load[sel], 1)[0])
    nu = None
    if eps_l is not None:
        nu = float(-np.polyfit(eps_a[sel], np.asarray(eps_l, float)[sel], 1)[0])
    return E, nu


def secant_moduli(origin, state, sign=1.0):
    """(E, nu) as secants from `origin` to `state` (rows of a compression curve: eps_a, eps_l, load;
    sign -1 for tension, whose strains are negative): E = d load / d eps_a, nu = -d eps_l / d eps_a.
    The adaptive control's probe (vgcm.adaptive): `state` at rest in the elastic range."""
    de = sign * (state["eps_a"] - origin["eps_a"])
    if not de > 0:
        raise ValueError(f"the probe's axial strain {state['eps_a']!r} is not beyond the origin's {origin['eps_a']!r}")
    return (state["load"] - origin["load"]) / de, -sign * (state["eps_l"] - origin["eps_l"]) / de


class FirstPeak:
    """The peak rule, one sample at a time: the first maximum followed by a drop of `drop` x it,
    ignoring maxima among the first `skip` samples; given the crack counts (the confined tests), confirmed
    only once a contact point has broken (after the isotropic phase the faces wobble: a dip with no crack
    is no fracture, the maximum stays a candidate and the load may rise past it).  Used by `peak` and by the running tests (vgcm.loading.Sampler), which stop on it."""

    def __init__(self, drop=0.05, skip=5):
        self.drop, self.skip = drop, skip
        self.n, self.max, self.max_index, self.max_strain = 0, -np.inf, -1, None
        self.found = None  # (load, strain) once confirmed

    def add(self, load, strain, cracks=None):
        """Feed one sample (cracks: broken contact points so far, None: not counted); returns the confirmed
        peak (load, strain) or None."""
        if load > self.max:
            self.max, self.max_index, self.max_strain = load, self.n, strain
        self.n += 1
        if (
            self.found is None
            and self.max > 0
            and self.max_index >= self.skip
            and load < (1 - self.drop) * self.max
            and (cracks is None or cracks > 0)
        ):
            self.found = (self.max, self.max_strain)
        return self.found


def peak(strain, load, drop=0.05, skip=5, cracks=None):
    """(peak load, strain at the peak) by `FirstPeak` (cracks: the broken points at each sample, or None);
    without a confirmed peak, the largest load."""
    load, strain = np.asarray(load, float), np.asarray(strain, float)
    counts = [None] * len(load) if cracks is None else np.asarray(cracks)
    fp = FirstPeak(drop, skip)
    for v, e, n in zip(load, strain, counts):
        if fp.add(v, e, n):
            break
    return tuple(float(x) for x in (fp.found or (fp.max, fp.max_strain)))


def post_peak_ratio(strain, load, fraction=0.7, peak_drop=0.05, skip=5):
    """(eps_f - eps_p) / eps_p: eps_p the strain at the first peak (`FirstPeak` with `peak_drop`, `skip`),
    eps_f where the load first falls below fraction x the peak after it (linear interpolation between the
    samples either side).  None without a confirmed peak or when the load never falls that far.
    The lab tests stop at Loading.stop_fraction (0.7) x the peak: a lower fraction finds no crossing in their
    curves.  The strain's sign does not matter (tension: pass eps_a or -eps_a).  ValueError unless
    0 < fraction < 1 or if the strain at the peak is 0."""
    strain, load = np.asarray(strain, float), np.asarray(load, float)
    if not 0 < fraction < 1:
        raise ValueError(f"fraction must be in (0, 1), got {fraction!r}")
    fp = FirstPeak(peak_drop, skip)
    for v, e in zip(load, strain):
        if fp.add(v, e):
            break
    if fp.found is None:
        return None
    ip, top = fp.max_index, fp.max
    e_p = strain[ip]
    if e_p == 0:
        raise ValueError("the strain at the peak is 0: no ratio")
    below = np.flatnonzero(load[ip:] < fraction * top)
    if not len(below):
        return None
    j = ip + int(below[0])  # load[j - 1] >= fraction * top > load[j]
    t = (fraction * top - load[j - 1]) / (load[j] - load[j - 1])
    e_f = strain[j - 1] + t * (strain[j] - strain[j - 1])
    return float((e_f - e_p) / e_p)


def brazilian_strength(p_max, diameter, thickness):
    """sigma_t,ind = 2 P / (pi D t) [Pa]."""
    return 2.0 * p_max / (math.pi * diameter * thickness)


def mohr_coulomb(sigma3, sigma1):
    """The free-intercept Mohr-Coulomb fit: sigma_1 = sigma_c' + k sigma_3 with sigma_c' and k by least squares.

    The envelope's top-level `c`, `phi_deg`, `mc_k` are this fit over every confinement.  Returns a dict:
    c [Pa], phi_deg, k, intercept [Pa] (sigma_c', the line's sigma_1 at sigma_3 = 0), rms [Pa] (of the
    sigma_1 residuals).  ValueError without two different confinements or if k <= 1."""
    s3, s1 = np.asarray(sigma3, float), np.asarray(sigma1, float)
    if len(s3) < 2 or np.ptp(s3) == 0:
        raise ValueError("the Mohr-Coulomb fit needs peaks at two or more different confinements")
    k, sc = np.polyfit(s3, s1, 1)
    return _mohr_coulomb_line(k, sc, s3, s1)


def mohr_coulomb_anchored(sigma3, sigma1, sigma_c):
    """The Mohr-Coulomb fit anchored at the measured uniaxial strength: sigma_1 = sigma_c + k sigma_3,
    k by least squares alone, k = sum(s3 (s1 - sigma_c)) / sum(s3^2); the line goes through
    (0, sigma_c), so c = sigma_c (1 - sin phi) / (2 cos phi), i.e. sigma_c = 2 c cos phi / (1 - sin phi).

    Peaks at sigma_3 = 0 do not change k (they count in rms).  Same dict as `mohr_coulomb` (intercept =
    sigma_c).  ValueError unless sigma_c > 0, one or more peaks have sigma_3 > 0 and k > 1."""
    s3, s1 = np.asarray(sigma3, float), np.asarray(sigma1, float)
    if not sigma_c > 0:
        raise ValueError(f"sigma_c must be > 0, got {sigma_c!r}")
    if not np.any(s3 > 0):
        raise ValueError("the anchored Mohr-Coulomb fit needs a peak at a confinement sigma_3 > 0")
    k = np.sum(s3 * (s1 - sigma_c)) / np.sum(s3 * s3)
    return _mohr_coulomb_line(k, float(sigma_c), s3, s1)


def _mohr_coulomb_line(k, intercept, s3, s1):
    """c, phi of the line sigma_1 = intercept + k sigma_3, and its rms residual over the peaks (s3, s1)."""
    if k <= 1:
        raise ValueError(f"the peaks give k = {k:g} <= 1 (no friction angle)")
    sphi = (k - 1) / (k + 1)
    phi = math.asin(sphi)
    rms = np.sqrt(np.mean((s1 - (intercept + k * s3)) ** 2))
    return {
        "c": float(intercept * (1 - sphi) / (2 * math.cos(phi))),
        "phi_deg": math.degrees(phi),
        "k": float(k),
        "intercept": float(intercept),
        "rms": float(rms),
    }


def in_fit_range(sigma3, fit_range=None):
    """Boolean mask of the confinements that a fit over `fit_range` uses: lo <= sigma_3 <= hi
    (None: every one)."""
    s3 = np.asarray(sigma3, float)
    if fit_range is None:
        return np.ones(len(s3), bool)
    lo, hi = fit_range
    return (s3 >= lo) & (s3 <= hi)


def mohr_coulomb_fits(sigma3, sigma1, sigma_c, fit_range=None):
    """The envelope's Mohr-Coulomb fits, as written to envelope.json.

    mc_free, mc_anchored              `mohr_coulomb` / `mohr_coulomb_anchored` over every confinement
    mc_free_range, mc_anchored_range  the same over the peaks with lo <= sigma_3 <= hi (`fit_range`);
                                      None when fit_range is None
    Each a dict of the fit (c, phi_deg, k, intercept, rms) plus range ([lo, hi] [Pa]; every
    confinement: [min, max]) and confinements (the sigma_3 used).  mc_free over every confinement
    raises as `mohr_coulomb` does (the envelope's c and phi_deg are that fit); a failing other fit
    is a dict with `error` (the message) instead of the fit's values."""
    s3, s1 = np.asarray(sigma3, float), np.asarray(sigma1, float)
    fits = {}
    for suffix, rng in (("", None), ("_range", fit_range)):
        if suffix and rng is None:
            fits.update(mc_free_range=None, mc_anchored_range=None)
            continue
        sel = in_fit_range(s3, rng)
        info = {
            "range": [float(x) for x in rng] if rng is not None else [float(s3.min()), float(s3.max())],
            "confinements": [float(x) for x in s3[sel]],
        }
        for name, fit, args in (
            ("mc_free", mohr_coulomb, (s3[sel], s1[sel])),
            ("mc_anchored", mohr_coulomb_anchored, (s3[sel], s1[sel], sigma_c)),
        ):
            try:
                fits[name + suffix] = dict(fit(*args), **info)
            except ValueError as err:
                if name + suffix == "mc_free":
                    raise
                fits[name + suffix] = dict(error=str(err), **info)
    return fits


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
    return {"hb_m": float(sol.x[0]), "rms": float(np.sqrt(np.mean(sol.fun**2)))}


def hoek_brown_sigma1(sigma3, sigma_c, m):
    """sigma_1 = sigma_3 + sigma_c (m sigma_3/sigma_c + 1)^0.5."""
    s3 = np.asarray(sigma3, float)
    return s3 + sigma_c * np.sqrt(np.maximum(m * s3 / sigma_c + 1, 0))


def mean_triangle_stress(asm, center=None, radius=None):
    """Area-weighted mean (sxx, syy, sxy) of the flexible cells' triangles [Pa, tension > 0],
    optionally only of the triangles whose reference centroid lies within `radius` of `center`.
    The triangle stresses are rotated back from their co-rotated frames."""
    from yade.wrapper import Omega

    from .geometry import triangle_areas

    O = Omega()
    nodes, tris = asm.nodes, asm.triangles
    cen = nodes[tris].mean(axis=1)
    area = np.abs(triangle_areas(nodes, tris))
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
            s = rotate_stress(st[i - f], ang[i - f])
            total += area[i] * s
            w += area[i]
    if w == 0:
        raise ValueError("no flexible triangle in the region")
    return total / w


def rotate_stress(s, a):
    """Stress (sxx, syy, sxy) given in a frame rotated by a, back to the global frame."""
    c, sn = math.cos(a), math.sin(a)
    sxx, syy, sxy = s
    return np.array(
        [
            c * c * sxx + sn * sn * syy - 2 * c * sn * sxy,
            sn * sn * sxx + c * c * syy + 2 * c * sn * sxy,
            c * sn * (sxx - syy) + (c * c - sn * sn) * sxy,
        ]
    )
