# SPDX-License-Identifier: GPL-2.0-or-later
"""The searches of a calibration (vgcm.calibrate): each proposes points of the unit cube and learns from
what was measured there.

    GaussianProcess   a scikit-learn Gaussian process per target, batch Thompson sampling (backend 'gp')
    GrainLearning     GrainLearning's iterative Bayesian filter (backend 'grainlearning')
    SEARCHES          backend name -> class

Each has ask(n) (n points of the cube), tell(points, measured) (the targets measured at them, None where a
job failed) and posterior() (per free parameter its mean and std, and the effective sample size)."""

import math
import warnings

from .calibration_spec import TARGETS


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


#: backend name (calibration_spec.BACKENDS) -> the search
SEARCHES = {"gp": GaussianProcess, "grainlearning": GrainLearning}
