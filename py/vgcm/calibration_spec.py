# SPDX-License-Identifier: GPL-2.0-or-later
"""A calibration spec and its checks (docs/calibration.md): what is measured, what is free, what is fixed.

    TARGETS      target -> the lab test that measures it and its key in that test's JSON
    UNITS        the unit each target is shown in
    SPEC_KEYS    the settings of a spec;  BACKENDS: the searches (vgcm.calibration_search)
    Problem      a checked spec: targets, free and fixed parameters, the lab tests to run, the unit cube's
                 transform to material keywords, the jobs of a point, the measured targets and the misfit
    SPECS        named specs (scripts/calibrate.py NAME)

Targets: each a value [SI; phi in degrees] or {value, weight (default 1), scatter (the lab's standard
deviation; default: relative error)}.  Free parameters: vgcm.material keywords (vgcm.config.MATERIAL_KEYS)
with bounds and scale ('linear' | 'log').  Fixed: any script parameter (model, law, specimen, rates, ...;
vgcm.config.defaults), given to each lab test that has it.  Only the lab tests the targets need run (the
envelope gives E, nu and sigma_c too).

The search works in the unit cube, one coordinate per free parameter.  A fracture energy's coordinate spans
[max(lower bound, elastic energy at the peak), upper bound], the elastic energy (VgcmMat.elasticEnergyTension /
elasticEnergyShear) taken at the point's own strengths and stiffness, so every point passes the material
validator (checked before any job runs).

Misfit: sqrt(sum_i w_i r_i^2 / sum_i w_i), r_i = (y_i - t_i) / s_i, s_i the target's scatter or |t_i|."""

import math

from . import jobs as _jobs
from .config import MATERIAL_KEYS

#: target -> (lab test, key in its JSON, positive quantity (emulated in log))
TARGETS = {
    "E": ("uniaxial", "E", True),
    "nu": ("uniaxial", "nu", False),
    "sigma_c": ("uniaxial", "peak_stress", True),
    "sigma_t_dir": ("tension", "tensile_strength_direct", True),
    "sigma_t_ind": ("brazilian", "tensile_strength_indirect", True),
    "c": ("envelope", "c", True),
    "phi": ("envelope", "phi_deg", False),
    "m_HB": ("envelope", "hb_m", True),
}
#: the envelope's JSON holds the uniaxial targets under these keys
ENVELOPE_KEYS = {"E": "E", "nu": "nu", "sigma_c": "sigma_c"}
UNITS = {
    "E": (1e-9, "GPa"),
    "nu": (1, ""),
    "sigma_c": (1e-6, "MPa"),
    "sigma_t_dir": (1e-6, "MPa"),
    "sigma_t_ind": (1e-6, "MPa"),
    "c": (1e-6, "MPa"),
    "phi": (1, "deg"),
    "m_HB": (1, ""),
}
BACKENDS = ("gp", "grainlearning")
SPEC_KEYS = (
    "targets",
    "free",
    "fixed",
    "seed",
    "final_seeds",
    "budget",
    "batch",
    "backend",
    "work",
    "timeout",
    "threads",
    "search_seed",
    "executor",
    "workers",
    "slurm",
    "cores",
    "memory",
    "walltime",
    "queue",
    "account",
    "jobs",
)
#: the energies the parameterisation keeps above the elastic energy: name -> (VgcmMat property, its inputs)
ENERGIES = {"gfn": ("elasticEnergyTension", ("sigma_t", "kn")), "gfs": ("elasticEnergyShear", ("tau", "eta", "kn"))}


def _number(x):
    return not isinstance(x, bool) and isinstance(x, (int, float)) and math.isfinite(x)


class Problem:
    """A checked calibration spec: targets, free/fixed parameters, the tests to run, the transform."""

    def __init__(self, spec):
        from . import config

        spec = dict(spec)
        unknown = set(spec) - set(SPEC_KEYS)
        if unknown:
            raise ValueError(f"unknown calibration setting(s) {sorted(unknown)}; known: {', '.join(SPEC_KEYS)}")
        self.targets = {}
        for name, t in dict(spec.get("targets") or {}).items():
            if name not in TARGETS:
                raise ValueError(f"unknown target {name!r}; targets: {', '.join(TARGETS)}")
            t = {"value": t} if not isinstance(t, dict) else dict(t)
            if set(t) - {"value", "weight", "scatter"}:
                raise ValueError(f"target {name}: keys are value, weight, scatter; got {sorted(t)}")
            v, w, s = t.get("value"), t.get("weight", 1.0), t.get("scatter")
            if not _number(v) or v == 0:
                raise ValueError(
                    f"target {name}: value must be a finite non-zero number (SI units, phi in degrees), got {v!r}"
                )
            if not _number(w) or w <= 0:
                raise ValueError(f"target {name}: weight must be a number > 0, got {w!r}")
            if s is not None and (not _number(s) or s <= 0):
                raise ValueError(
                    f"target {name}: scatter must be a number > 0 (the lab's standard deviation), got {s!r}"
                )
            self.targets[name] = {"value": float(v), "weight": float(w), "scatter": s}
        if not self.targets:
            raise ValueError(f"no targets; targets: {', '.join(TARGETS)}")
        self.fixed = dict(spec.get("fixed") or {})
        self.fixed.setdefault("model", "flexible")
        self.fixed.setdefault("law", "brittle")
        for k in ("seed", "OUT"):
            if k in self.fixed:
                raise ValueError(f"fixed {k}: give the packing seed as the setting seed=, OUT is the work folder's")
        self.table1 = config.table1_set(self.fixed["model"], self.fixed["law"])
        self.free = {}
        for name, f in dict(spec.get("free") or {}).items():
            f = {"bounds": f} if not isinstance(f, dict) else dict(f)
            if name not in MATERIAL_KEYS:
                raise ValueError(
                    f"unknown free parameter {name!r}; free parameters are vgcm.material keywords: "
                    f"{', '.join(MATERIAL_KEYS)}"
                )
            if name in self.fixed:
                raise ValueError(f"{name} is both free and fixed")
            if name in ENERGIES and self.fixed["law"] != "bilinear":
                raise ValueError(
                    f"free parameter {name} applies to law='bilinear' only (fixed law={self.fixed['law']!r})"
                )
            b, scale = f.get("bounds"), f.get("scale", "linear")
            if not (isinstance(b, (list, tuple)) and len(b) == 2 and all(_number(x) for x in b)):
                raise ValueError(f"free parameter {name}: bounds must be [low, high] numbers, got {b!r}")
            if not b[0] < b[1]:
                raise ValueError(f"free parameter {name}: bounds must be [low, high] with low < high, got {list(b)}")
            if scale not in ("linear", "log"):
                raise ValueError(f"free parameter {name}: scale must be 'linear' or 'log', got {scale!r}")
            if scale == "log" and b[0] <= 0:
                raise ValueError(f"free parameter {name}: a log scale needs bounds > 0, got {list(b)}")
            self.free[name] = {"bounds": (float(b[0]), float(b[1])), "scale": scale}
        if not self.free:
            raise ValueError(
                f"no free parameters; free parameters are vgcm.material keywords: {', '.join(MATERIAL_KEYS)}"
            )
        self.names = [n for n in self.free if n not in ENERGIES] + [n for n in ENERGIES if n in self.free]
        for key, kind, low in (("budget", int, 1), ("batch", int, 1), ("seed", int, 0)):
            v = spec.get(key, {"budget": None, "batch": 8, "seed": 1}[key])
            if isinstance(v, bool) or not isinstance(v, kind) or v < low:
                raise ValueError(f"{key} must be an integer >= {low}, got {v!r}")
            setattr(self, key, v)
        self.final_seeds = list(spec.get("final_seeds") or [self.seed, self.seed + 1, self.seed + 2])
        if not all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in self.final_seeds):
            raise ValueError(f"final_seeds must be a list of integers >= 0, got {self.final_seeds!r}")
        self.backend = spec.get("backend", "gp")
        if self.backend not in BACKENDS:
            raise ValueError(f"backend must be one of {', '.join(BACKENDS)}, got {self.backend!r}")
        self.search_seed = spec.get("search_seed", 0)
        self.tests = self._tests()
        self.per_test = {}
        for test in self.tests:
            known = config.defaults(test)
            self.per_test[test] = {k: v for k, v in self.fixed.items() if k in known}
        known = set().union(*(config.defaults(t) for t in self.tests))
        stray = sorted(set(self.fixed) - known)
        if stray:
            raise ValueError(
                f"unknown fixed parameter(s) {stray} for the tests {self.tests}; known: {', '.join(sorted(known))}"
            )
        self._check_bounds()

    def _tests(self):
        need = {TARGETS[t][0] for t in self.targets}
        if "envelope" in need:
            need.discard("uniaxial")
        return [t for t in ("envelope", "uniaxial", "tension", "brazilian") if t in need]

    def base(self):
        """The material keywords before the free ones: the Table-1 set, FE defaults, fixed ones."""
        from .material import FE_DEFAULTS, TABLE1

        kw = dict(TABLE1[self.table1], **FE_DEFAULTS)
        kw.update({k: v for k, v in self.fixed.items() if k in MATERIAL_KEYS and v is not None})
        return kw

    def _check_bounds(self):
        """Each bound inside the validator's range (vgcm.material: ValueError naming the range), and each
        fracture energy's upper bound above the largest elastic energy in the box."""
        from .material import material

        base = self.base()
        for name in self.names:
            for x in self.free[name]["bounds"]:
                if name in ENERGIES:  # raised to the elastic energy point by point; its upper bound: below
                    if x < 0:
                        raise ValueError(
                            f"free parameter {name}: bound {x!r} is outside the allowed range: >= 0 [N/m] "
                            f"(and the point's elastic energy at the peak, which the search keeps)"
                        )
                    continue
                kw = dict(base, **{name: x})
                if self.fixed["law"] == "bilinear":  # the energies' own check is below
                    kw.update({e: 1e30 for e in ENERGIES})
                try:
                    material(**kw)
                except ValueError as err:
                    raise ValueError(
                        f"free parameter {name}: bound {x!r} is outside the allowed range: {err}"
                    ) from None
        for e, (_, inputs) in ENERGIES.items():
            if e in self.free:
                # the largest elastic energy: strengths high, stiffnesses low
                worst = {
                    k: self.free[k]["bounds"][k not in ("kn", "eta")] if k in self.free else base[k] for k in inputs
                }
                floor = self._energy(e, dict(base, **worst))
                hi = self.free[e]["bounds"][1]
                if hi < floor:
                    raise ValueError(
                        f"free parameter {e}: upper bound {hi:g} N/m is below the elastic energy at the peak, "
                        f"{floor:g} N/m at {', '.join(f'{k}={v:g}' for k, v in worst.items())}; "
                        f"allowed: an upper bound >= {floor:g} N/m (or narrower strength/stiffness bounds)"
                    )

    @staticmethod
    def _energy(name, kw):
        """The elastic energy at the peak that bounds fracture energy `name` below (VgcmMat's own formula)."""
        from yade.wrapper import VgcmMat

        m = VgcmMat(kn=kw["kn"], eta=kw["eta"], sigmaT=kw["sigma_t"], tau=kw["tau"])
        return getattr(m, ENERGIES[name][0])

    def point(self, u):
        """The material keywords of a point u of the unit cube (one coordinate per name of self.names)."""
        kw, base = {}, self.base()
        for name, x in zip(self.names, u):
            lo, hi = self.free[name]["bounds"]
            if name in ENERGIES:
                lo = max(lo, self._energy(name, dict(base, **kw)) * (1 + 1e-9))
            x = min(max(float(x), 0.0), 1.0)
            kw[name] = lo * (hi / lo) ** x if self.free[name]["scale"] == "log" else lo + x * (hi - lo)
        return kw

    def check_point(self, kw):
        """ValueError unless the point's material passes the validator (vgcm.config.make_material)."""
        from . import config

        config.make_material(dict(self.fixed, **{k: kw.get(k, self.fixed.get(k)) for k in MATERIAL_KEYS}))

    def jobs(self, kw, seed):
        return [_jobs.Job(t, dict(self.per_test[t], **kw), seed) for t in self.tests]

    def measure(self, records):
        """Target name -> measured value (None if its job failed or the value is missing)."""
        by_test = {r["test"]: r for r in records}
        out = {}
        for name in self.targets:
            test, key, _ = TARGETS[name]
            if test == "uniaxial" and "envelope" in by_test:
                test, key = "envelope", ENVELOPE_KEYS[name]
            r = by_test.get(test)
            v = (r.get("results") or {}).get(key) if r and r["status"] == "ok" else None
            out[name] = float(v) if _number(v) else None
        return out

    def misfit(self, y):
        """sqrt(sum w r^2 / sum w), r = (y - t) / (scatter or |t|); inf when a target is missing."""
        s = wsum = 0.0
        for n, t in self.targets.items():
            if y.get(n) is None:
                return math.inf
            r = (y[n] - t["value"]) / (t["scatter"] or abs(t["value"]))
            s, wsum = s + t["weight"] * r * r, wsum + t["weight"]
        return math.sqrt(s / wsum)


#: named specs (scripts/calibrate.py NAME): the source's experimental row of Augig granite, the flexible
#: model with the bilinear law, free: stiffness, friction, strengths and fracture energies (default specimens)
SPECS = {
    "augig-granite": dict(
        targets={"E": 25.8e9, "nu": 0.23, "sigma_c": 122.1e6, "sigma_t_ind": 8.8e6, "c": 21.0e6, "phi": 53.0},
        free={
            "kn": {"bounds": [1e13, 4e13], "scale": "log"},
            "mu": {"bounds": [0.2, 1.0]},
            "sigma_t": {"bounds": [4e6, 25e6]},
            "tau": {"bounds": [15e6, 60e6]},
            "gfn": {"bounds": [5.0, 500.0], "scale": "log"},
            "gfs": {"bounds": [100.0, 20000.0], "scale": "log"},
        },
        fixed={"model": "flexible", "law": "bilinear", "plots": False, "vtk": False, "progress": 0},
        budget=48,
        batch=8,
        final_seeds=[1, 2, 3],
        work="runs/calibration/augig-granite",
    ),
}
