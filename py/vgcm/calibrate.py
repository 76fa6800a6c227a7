# SPDX-License-Identifier: GPL-2.0-or-later
"""Calibration of micro-parameters to lab targets (docs/calibration.md).

    spec = dict(targets={"E": 25.8e9, "sigma_c": {"value": 122.1e6, "weight": 2, "scatter": 6e6}},
                free={"sigma_t": {"bounds": [5e6, 20e6]}, "gfn": {"bounds": [10, 1000], "scale": "log"}},
                fixed={"model": "flexible", "law": "bilinear", "width": 0.04, "height": 0.08},
                budget=64, batch=8, executor="local", workers=2, work="runs/calibration/x")
    result = calibrate(spec, root)             # or: yade -n -x scripts/calibrate.py spec.json [key=value ...]

Targets (`TARGETS`: name -> the lab test that measures it and its key in that test's JSON),
each a value [SI; phi in degrees] or {value, weight (default 1), scatter (the lab's standard
deviation; default: relative error)}.  Free parameters: vgcm.material keywords
(vgcm.config.MATERIAL_KEYS) with bounds and scale ('linear' | 'log').  Fixed: any script
parameter (model, law, specimen, rates, ...; vgcm.config.defaults), given to each lab test that
has it.  Only the lab tests the targets need run (the envelope gives E, nu and sigma_c too).

The search works in the unit cube, one coordinate per free parameter.  A fracture energy's
coordinate spans [max(lower bound, elastic energy at the peak), upper bound], the elastic
energy (VgcmMat.elasticEnergyTension / elasticEnergyShear) taken at the point's own strengths
and stiffness, so every point passes the material validator (checked before any job runs).

Misfit: sqrt(sum_i w_i r_i^2 / sum_i w_i), r_i = (y_i - t_i) / s_i, s_i the target's scatter
or |t_i|.  The packing seed is fixed during the search (common random numbers); the best set
is re-run over `final_seeds` and their spread reported.  Backends (`BACKENDS`): 'gp' (default:
a scikit-learn Gaussian process per target, batch Thompson sampling) and 'grainlearning'
(GrainLearning's iterative Bayesian filter).

Work folder: journal.jsonl (every job; a rerun resumes from it), calibration.json,
calibration.md, convergence.png, scatter.png."""

import json
import math
import os
import time
import warnings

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


def calibrate(spec, root=".", settings=None, write=print):
    """Run the calibration of `spec` (module doc); returns the calibration.json dict.
    Every setting is checked before any job runs (ValueError naming it)."""
    from . import executors

    t0 = time.time()
    prob = Problem({k: v for k, v in spec.items() if k not in ("command",)})
    exec_kv = {k: spec[k] for k in executors.FLAGS if k in spec}
    work = os.path.join(root, spec.get("work") or "runs/calibration")
    settings = settings or _jobs.Settings(root, threads=spec.get("threads", 1), timeout=spec.get("timeout"))
    executor = executors.from_settings(exec_kv)
    search = (GrainLearning if prob.backend == "grainlearning" else GaussianProcess)(prob)
    history = []  # (u, kw, y, misfit) per evaluated point
    with executor:
        while len(history) < prob.budget:
            n = min(prob.batch, prob.budget - len(history))
            batch = [(u, prob.point(u)) for u in search.ask(n)]
            for _, kw in batch:
                prob.check_point(kw)
            todo = [j for _, kw in batch for j in prob.jobs(kw, prob.seed)]
            recs = {r["key"]: r for r in _jobs.run_jobs(todo, work, executor, settings, write=write, label="  ")}
            ys = []
            for u, kw in batch:
                y = prob.measure([recs[j.key] for j in prob.jobs(kw, prob.seed)])
                history.append(
                    {
                        "u": [float(x) for x in u],
                        "params": kw,
                        "measured": y,
                        "misfit": prob.misfit(y),
                        "failed": [
                            r["message"] for j in prob.jobs(kw, prob.seed) for r in [recs[j.key]] if r["status"] != "ok"
                        ],
                    }
                )
                ys.append(y)
            search.tell([u for u, _ in batch], ys)
            write(_progress_line(prob, history, t0))
        best = min(history, key=lambda h: h["misfit"])
        if not math.isfinite(best["misfit"]):
            raise RuntimeError(f"every one of the {len(history)} evaluations failed: {history[-1]['failed']}")
        write(f"re-running the best set over seeds {prob.final_seeds}")
        final = _jobs.run_jobs(
            [j for s in prob.final_seeds for j in prob.jobs(best["params"], s)],
            work,
            executor,
            settings,
            write=write,
            label="final ",
        )
    per_seed = [prob.measure([r for r in final if r["seed"] == s]) for s in prob.final_seeds]
    result = _result(prob, spec, history, best, per_seed, search, time.time() - t0)
    _write(work, prob, result, history)
    write(f"wrote {os.path.join(work, 'calibration.json')} and calibration.md")
    return result


def _progress_line(prob, history, t0):
    best = min(history, key=lambda h: h["misfit"])
    n, failed = len(history), sum(bool(h["failed"]) for h in history)
    errs = ", ".join(
        f"{k} {100 * (y / prob.targets[k]['value'] - 1):+.1f} %" for k, y in best["measured"].items() if y is not None
    )
    rate = (time.time() - t0) / n
    return (
        f"calibration: {n}/{prob.budget} evaluations ({failed} failed), best misfit {best['misfit']:.4g} ({errs}); "
        f"ETA {_jobs._duration(rate * (prob.budget - n))}"
    )


class GaussianProcess:
    """A Gaussian process per target (scikit-learn) on the unit cube; a scrambled Sobol design,
    then batches by Thompson sampling: each batch member minimises the misfit of one joint
    posterior draw of every target over a candidate set (Sobol points and points near the best)."""

    def __init__(self, prob, candidates=512):
        import numpy as np

        from .executors import pydeps

        pydeps()
        self.prob, self.np, self.d = prob, np, len(prob.names)
        self.rng = np.random.default_rng(prob.search_seed)
        self.n_init = min(prob.budget, max(prob.batch, 2 * self.d + 2))
        self.U, self.Y, self.gps, self.candidates = [], [], {}, candidates
        from scipy.stats import qmc

        self.sobol = qmc.Sobol(self.d, scramble=True, seed=prob.search_seed)

    def _transform(self, name, v):
        return math.log(abs(v)) if TARGETS[name][2] and v > 0 else v

    def fit(self):
        import numpy as np
        from sklearn.gaussian_process import GaussianProcessRegressor
        from sklearn.gaussian_process.kernels import ConstantKernel, Matern, WhiteKernel

        U = np.array(self.U)
        for name in self.prob.targets:
            rows = [i for i, y in enumerate(self.Y) if y[name] is not None and (y[name] > 0 or not TARGETS[name][2])]
            if len(rows) < 2:
                self.gps[name] = None
                continue
            k = ConstantKernel(1.0, (1e-3, 1e3)) * Matern([0.5] * self.d, (1e-2, 1e2), nu=2.5) + WhiteKernel(
                1e-4, (1e-8, 1e-1)
            )
            gp = GaussianProcessRegressor(
                k, normalize_y=True, n_restarts_optimizer=2, random_state=self.prob.search_seed
            )
            with warnings.catch_warnings():  # hyper-parameters at their bounds: expected with few points
                warnings.simplefilter("ignore")
                gp.fit(U[rows], np.array([self._transform(name, self.Y[i][name]) for i in rows]))
            self.gps[name] = gp

    def ask(self, n):
        np = self.np
        if len(self.U) < self.n_init:
            return [list(u) for u in self.sobol.random(n)]
        self.fit()
        cand = self.sobol.random(self.candidates - self.candidates // 4)
        order = sorted(range(len(self.U)), key=lambda i: self.misfits[i])[:3]
        near = np.array(self.U)[self.rng.choice(order, self.candidates // 4)] + self.rng.normal(
            0, 0.05, (self.candidates // 4, self.d)
        )
        cand = np.clip(np.vstack([cand, near]), 0, 1)
        draws = {
            name: (gp.sample_y(cand, n, random_state=int(self.rng.integers(2**31))) if gp else None)
            for name, gp in self.gps.items()
        }
        chosen = []
        best = self._mean_minimum([self.U[i] for i in order])
        if best is not None:  # the emulator's own best guess first (exploitation), then the draws
            cand = np.vstack([best[None, :], cand])
            draws = {name: (None if v is None else np.vstack([v[:1], v])) for name, v in draws.items()}
            chosen.append(0)
        for k in range(len(chosen), n):
            y = [
                {
                    name: (self._inverse(name, draws[name][i, k]) if draws[name] is not None else None)
                    for name in self.prob.targets
                }
                for i in range(len(cand))
            ]
            m = np.array(
                [
                    self.prob.misfit(
                        {a: (b if b is not None else self.prob.targets[a]["value"]) for a, b in yi.items()}
                    )
                    for yi in y
                ]
            )
            m[chosen] = np.inf
            chosen.append(int(np.argmin(m)))
        return [list(cand[i]) for i in chosen]

    def _mean_misfit(self, U):
        """The misfit of the emulators' mean predictions at points U (n, d)."""
        preds = {name: (gp.predict(U) if gp else None) for name, gp in self.gps.items()}
        return self.np.array(
            [
                self.prob.misfit(
                    {
                        name: (
                            self._inverse(name, preds[name][i])
                            if preds[name] is not None
                            else self.prob.targets[name]["value"]
                        )
                        for name in self.prob.targets
                    }
                )
                for i in range(len(U))
            ]
        )

    def _mean_minimum(self, starts):
        """The point of the cube that minimises the mean-prediction misfit (L-BFGS-B from `starts`)."""
        from scipy.optimize import minimize

        np, found = self.np, []
        for u0 in starts:
            r = minimize(
                lambda u: self._mean_misfit(u[None, :])[0],
                np.array(u0),
                method="L-BFGS-B",
                bounds=[(0, 1)] * self.d,
                options={"maxiter": 200},
            )
            found.append((r.fun, r.x))
        if not found:
            return None
        f, x = min(found, key=lambda t: t[0])
        if min(np.abs(np.array(self.U) - x).max(axis=1)) < 1e-6:  # already evaluated: nothing new to learn there
            return None
        return np.clip(x, 0, 1)

    def _inverse(self, name, v):
        return math.exp(v) if TARGETS[name][2] else float(v)

    def tell(self, U, Y):
        self.U += [list(u) for u in U]
        self.Y += list(Y)
        self.misfits = [self.prob.misfit(y) for y in self.Y]

    def posterior(self, n=4096):
        """Per free parameter: mean and std over the emulator's posterior (uniform prior on the cube;
        Gaussian likelihood with the targets' scatter (default 5 %) plus the emulator's variance),
        by importance sampling: Sobol points of the cube, then a Gaussian proposal fitted to them."""
        np = self.np
        from scipy.stats import multivariate_normal, qmc

        self.fit()
        U = qmc.Sobol(self.d, scramble=True, seed=self.prob.search_seed + 1).random(n)
        w = self._likelihood(U)
        for _ in range(2):
            mean = w @ U
            cov = (
                np.cov(U.T, aweights=w) * 4 + 1e-6 * np.eye(self.d)
                if np.count_nonzero(w) > self.d
                else 0.01 * np.eye(self.d)
            )
            prop = multivariate_normal(mean, cov, seed=self.prob.search_seed)
            U = prop.rvs(n).reshape(n, self.d)
            inside = np.all((U >= 0) & (U <= 1), axis=1)
            U = U[inside]
            w = self._likelihood(U) / prop.pdf(U)
            w /= w.sum()
        X = np.array([[self.prob.point(u)[k] for k in self.prob.names] for u in U])
        mean = w @ X
        std = np.sqrt(w @ (X - mean) ** 2)
        return {k: {"mean": float(mean[i]), "std": float(std[i])} for i, k in enumerate(self.prob.names)}, float(
            1 / (w @ w)
        )

    def _likelihood(self, U):
        """The normalised likelihood of the targets at points U (emulator mean and variance)."""
        np = self.np
        logl = np.zeros(len(U))
        for name, t in self.prob.targets.items():
            gp = self.gps.get(name)
            if gp is None:
                continue
            mu, sd = gp.predict(U, return_std=True)
            s = (t["scatter"] or 0.05 * abs(t["value"])) / (abs(t["value"]) if TARGETS[name][2] else 1)
            var = s * s + sd * sd
            logl += -0.5 * t["weight"] * (mu - self._transform(name, t["value"])) ** 2 / var - 0.5 * np.log(var)
        w = np.exp(logl - logl.max())
        return w / w.sum()


class GrainLearning:
    """GrainLearning's iterative Bayesian filter (sequential Monte Carlo and a Gaussian mixture
    proposal, one iteration per batch) on the unit cube, the targets as one-step observations.
    It sees the targets as observations of 1 and each point's values relative to them (one scale
    for all); a failed point observes zeros (its weight vanishes) before it sees it."""

    def __init__(self, prob):
        from .executors import pydeps

        pydeps()
        import numpy as np
        from grainlearning import BayesianCalibration
        from grainlearning.dynamic_systems import DynamicSystem

        self.prob, self.np = prob, np
        names = list(prob.targets)
        inv_w = [1.0 / prob.targets[n]["weight"] for n in names]
        self.calib = BayesianCalibration.from_dict(
            {
                "num_iter": max(1, math.ceil(prob.budget / prob.batch)),
                "callback": None,
                "threads": 1,
                "system": {
                    "system_type": DynamicSystem,
                    "param_names": prob.names,
                    "param_min": [0.0] * len(prob.names),
                    "param_max": [1.0] * len(prob.names),
                    "num_samples": prob.batch,
                    "obs_names": names,
                    "obs_data": [[1.0] for n in names],
                    "ctrl_data": [0.0],
                    "inv_obs_weight": inv_w,
                    "sim_name": "vgcm",
                    "sigma_tol": 1e-3,
                },
                "inference": {
                    "Bayes_filter": {"ess_target": 0.3},
                    "sampling": {"max_num_components": 2, "random_state": prob.search_seed},
                },
                "save_fig": -1,
            }
        )
        self.calib.inference.initialize(self.calib.system)
        self.U, self.Y = [], []

    def ask(self, n):
        P = self.calib.inference.param_data_list[-1]
        return [list(self.np.clip(p, 0, 1)) for p in P[:n]]

    def tell(self, U, Y):
        np, names = self.np, list(self.prob.targets)
        self.U += list(U)
        self.Y += list(Y)
        s = self.calib.system
        s.param_data = np.array(U)
        s.num_samples = len(U)
        # observations relative to the targets (one scale for every observable; a failed point: 0, far from 1)
        s.set_sim_data(
            np.array([[[y[n] / self.prob.targets[n]["value"] if y[n] is not None else 0.0] for n in names] for y in Y])
        )
        self.calib.inference.solve(s)
        self.calib.curr_iter += 1
        s.curr_iter = self.calib.curr_iter

    def posterior(self):
        np = self.np
        post = self.calib.inference.Bayes_filter.posteriors[-1]
        X = np.array([[self.prob.point(u)[k] for k in self.prob.names] for u in self.calib.system.param_data])
        mean = post @ X
        std = np.sqrt(post @ (X - mean) ** 2)
        return {k: {"mean": float(mean[i]), "std": float(std[i])} for i, k in enumerate(self.prob.names)}, float(
            1 / (post @ post)
        )


def _result(prob, spec, history, best, per_seed, search, wall):
    import statistics

    post, ess = search.posterior()
    targets = {}
    for n, t in prob.targets.items():
        vals = [y[n] for y in per_seed if y[n] is not None]
        mean = statistics.fmean(vals) if vals else None
        targets[n] = {
            "target": t["value"],
            "weight": t["weight"],
            "scatter": t["scatter"],
            "search": best["measured"][n],
            "mean": mean,
            "std": statistics.stdev(vals) if len(vals) > 1 else None,
            "seeds": len(vals),
            "error": None if mean is None else (mean - t["value"]) / t["value"],
        }
    return {
        "best": best["params"],
        "misfit": best["misfit"],
        "targets": targets,
        "posterior": post,
        "posterior_ess": ess,
        "free": {k: {"bounds": list(v["bounds"]), "scale": v["scale"]} for k, v in prob.free.items()},
        "fixed": prob.fixed,
        "tests": prob.tests,
        "seed": prob.seed,
        "final_seeds": prob.final_seeds,
        "backend": prob.backend,
        "evaluations": len(history),
        "failed": sum(bool(h["failed"]) for h in history),
        "runs": (len(history) + len([s for s in prob.final_seeds if s != prob.seed])) * len(prob.tests),
        "wall_time_s": wall,
        "history": history,
        "reproduce": reproduce(prob, best["params"]),
        "command": spec.get("command", ""),
    }


def reproduce(prob, params):
    """Test -> the command that runs it with `params` at the search's seed: each test gets the fixed parameters it
    has (as its jobs do) and the free ones."""
    out = {}
    for t in prob.tests:
        args = " ".join(f"{k}={v!r}" for k, v in sorted(dict(prob.per_test[t], **params).items()))
        out[t] = f"build/bin/yade -j 1 -n -x scripts/{t}.py {args} seed={prob.seed} OUT=runs/best/{t}"
    return out


def _fmt(name, v):
    if v is None:
        return "-"
    scale, unit = UNITS[name]
    return f"{v * scale:.4g}{(' ' + unit) if unit else ''}"


def _write(work, prob, res, history):
    """calibration.json, calibration.md, convergence.png and scatter.png in `work` (vgcm.outputs, vgcm.plots)."""
    from . import outputs, plots

    os.makedirs(work, exist_ok=True)
    outputs.write_json(os.path.join(work, "calibration.json"), res)
    lines = [
        f"# Calibration: {prob.fixed['model']} model, {prob.fixed['law']} law",
        "",
        f"Backend {res['backend']}; {res['evaluations']} evaluations ({res['failed']} failed), {res['runs']} lab-test "
        f"runs ({', '.join(prob.tests)}), {res['wall_time_s'] / 60:.1f} min wall; best misfit {res['misfit']:.4g} "
        f"(search seed {prob.seed}).",
        "",
        "| target | target value | search (seed %d) | mean ± std over seeds %s | error |"
        % (prob.seed, ", ".join(map(str, prob.final_seeds))),
        "|---|---|---|---|---|",
    ]
    for n, t in res["targets"].items():
        err = "-" if t["error"] is None else f"{100 * t['error']:+.1f} %"
        lines.append(
            f"| {n} | {_fmt(n, t['target'])} | {_fmt(n, t['search'])} | {_fmt(n, t['mean'])} ± "
            f"{_fmt(n, t['std'])} | {err} |"
        )
    lines += [
        "",
        f"| parameter | best | posterior mean ± std (ESS {res['posterior_ess']:.0f}) | bounds | scale |",
        "|---|---|---|---|---|",
    ]
    for k in prob.names:
        p = res["posterior"][k]
        lines.append(
            f"| {k} | {res['best'][k]:.5g} | {p['mean']:.4g} ± {p['std']:.2g} | {prob.free[k]['bounds'][0]:g} – "
            f"{prob.free[k]['bounds'][1]:g} | {prob.free[k]['scale']} |"
        )
    lines += (
        [
            "",
            "Fixed: " + ", ".join(f"{k}={v!r}" for k, v in prob.fixed.items()),
            "",
            "Reproduce the best set:",
            "",
            "```",
        ]
        + list(res["reproduce"].values())
        + ["```", ""]
    )
    if res["command"]:
        lines += ["The calibration:", "", "```", res["command"], "```", ""]
    outputs.write_text(os.path.join(work, "calibration.md"), "\n".join(lines))
    scales = {k: prob.free[k]["scale"] for k in prob.names}
    targets = {t: (prob.targets[t]["value"], UNITS[t]) for t in prob.targets}
    plots.plot_calibration(work, history, prob.names, scales, targets)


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


def main(argv, root):
    """scripts/calibrate.py SPEC [key=value ...]: SPEC a JSON file or a name of SPECS; settings over the
    spec's (budget, batch, work, executor, ...; fixed.KEY=VALUE for a fixed script parameter)."""
    if not argv or "=" in argv[0]:
        raise ValueError(
            f"usage: calibrate.py SPEC.json|{'|'.join(SPECS)} [budget=N] [batch=N] [executor=local|slurm|batch] "
            f"[work=DIR] [fixed.KEY=VALUE] ..."
        )
    if argv[0] in SPECS:
        spec = json.loads(json.dumps(SPECS[argv[0]]))
    else:
        with open(argv[0]) as f:
            spec = json.load(f)
    fixed = [a for a in argv[1:] if a.startswith("fixed.")]
    spec["fixed"] = dict(spec.get("fixed") or {}, **_jobs.settings_from([a[6:] for a in fixed], None))
    spec.update(_jobs.settings_from([a for a in argv[1:] if a not in fixed], SPEC_KEYS))
    spec["command"] = "build/bin/yade -n -x scripts/calibrate.py " + " ".join(argv)
    res = calibrate(spec, root)
    for n, t in res["targets"].items():
        print(
            f"  {n}: target {_fmt(n, t['target'])}, measured {_fmt(n, t['mean'])} ± {_fmt(n, t['std'])}"
            + ("" if t["error"] is None else f" ({100 * t['error']:+.1f} %)")
        )
    print("  best: " + ", ".join(f"{k}={v:.5g}" for k, v in res["best"].items()))
    return 0
