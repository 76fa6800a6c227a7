# SPDX-License-Identifier: GPL-2.0-or-later
"""How a lab test is driven: the loading rates, `Loading` (rate, start-up ramp,
servo, stop rules), and the stepping loop that samples the curves.

    SOURCE_RATE      6.25e-7 m per step with O.dt = 1: the rate of the source (formulation §8)
    RATE             SOURCE_RATE / 64: the default of the compression and tension tests
    BRAZILIAN_RATE   SOURCE_RATE / 256: the default of the Brazilian test

Loading is by prescribed velocity: `Loading.rate` metres per step (the velocity
is rate / O.dt).  The source's rate is not quasi-static in this model, and neither are the
defaults: against the hold-test brackets of the quasi-static strength (docs/studies/reference.md)
the default σ_c of the main job reads 4.3 % high, and the other tests -4.6 to +2.8 %.  `Loading.control = 'adaptive'` spends the
steps where the strength is decided instead (`vgcm.adaptive`); 'bracket' brackets the quasi-static
strength by hold tests (`vgcm.brackets`).

The curves are sampled inside YADE's engine loop (a PyRunner every
`Loading.sample_every` steps, `run_sampled`), which also stops the run: after
the peak, once the load has fallen below `Loading.stop_fraction` of it, or past
`Loading.post_peak_strain` x the strain at the peak, or at `Loading.max_strain`,
or after `Loading.max_steps` steps (vgcm.stops: the reasons as values; those two with
`after_peak` when the peak was confirmed before: the peak is then a result, vgcm.jobs).

The controls (`Loading.control`) share one interface, `Control`; `Constant` is the constant rate,
vgcm.adaptive and vgcm.brackets hold the others and vgcm.controls.make picks one.

Only the standard library and vgcm.stops are imported at the top (the rates and `Loading` are
read by code that runs without numpy or YADE)."""

import math
import time
from dataclasses import asdict, dataclass

from . import stops

SOURCE_RATE = 6.25e-7
#: default loading rate of the compression and tension tests [m per step]
RATE = SOURCE_RATE / 64
#: default loading rate of the Brazilian test [m per step] (its strength needs a slower rate than sigma_c)
BRAZILIAN_RATE = SOURCE_RATE / 256


#: the values of Loading.control
CONTROLS = ("constant", "adaptive", "bracket")


@dataclass
class Loading:
    """How a test is driven and when it stops.

    rate           platen (face) displacement per step [m]; velocity = rate / O.dt
    ramp_steps     the velocity grows linearly from 0 to rate/O.dt over this many steps (a
                   sudden start sends a stress wave of about E v/c through the specimen and
                   cracks it near the loaded face), >= 1
    peak_drop      the peak is the first maximum after which the load falls by more than this
                   fraction of it (a Brazilian disc splits, then the platens compact the halves
                   and the load rises again: the first peak is the strength), in (0, 1); no
                   peak is sought during the velocity ramp
    stop_fraction  stop after the peak once the load is below this fraction of it, in (0, 1)
    post_peak_strain  ... or once the strain exceeds this multiple of the strain at the peak, > 1
    max_strain     stop at this axial strain (Brazilian: platen displacement / D), > 0
    max_steps      step budget of the loading phase, >= 1
    sample_every   steps between two points of the curves, >= 1
    iso_steps      biaxial: steps of the linear ramp of the isotropic pressure, >= 1
    iso_tolerance  biaxial: the isotropic phase ends when the axial reaction is within this
                   relative tolerance of p (and at least after iso_steps), in (0, 1)
    servo          quasi-static servo: 0 = constant rate; > 0: at every sample the loading
                   speed is rate x clip(2 - u/servo, 0, 1), u = VgcmIntegrator.unbalanced (the
                   unbalanced force ratio): full speed while u <= servo, held while u >= 2 servo
                   (after a crack burst the specimen relaxes before it is loaded further); it acts
                   after the start-up ramp, and the speed changes by at most
                   rate x sample_every/ramp_steps per sample, >= 0
    progress       seconds of wall time between progress lines on stdout; 0: silent
    control        'constant' (default): the speed is the ramp (and the servo); 'adaptive': a fast
                   pass, a probe of E and nu at rest, a rewind, a hold, a slow pass and the rest
                   after the peak (`vgcm.adaptive`); the fields below act only then
    fast           adaptive: the fast pass loads at fast x rate until the peak is confirmed (the
                   peak_drop rule), >= 1
    slow           adaptive: the slow pass (from the rewind to its confirmed peak) loads at slow x rate,
                   in (0, 1] (0.5: the quasi-static reference of docs/studies/quasi-static.md, half the
                   default)
    after_peak     adaptive: once the slow pass has confirmed the peak (strength, strain at the peak
                   and E are then decided), the loading goes on to the stop rules at after_peak x
                   rate, > 0
    rewind         adaptive: after the fast pass, the scene goes back to its last snapshot from which
                   the face, braked over ramp_steps, stops at an axial strain <= rewind x the strain
                   at the fast pass's peak, in (0, 1)
    fallback       adaptive: if the load at rest falls below stop_fraction x its value when the hold
                   began, or the slow pass's peak comes within its restart ramp, the hold began past
                   the quasi-static peak: the scene goes back to <= fallback x that hold's strain, and
                   the hold and slow pass run again, as often as needed, in (0, 1)
    probe          adaptive, tests that measure E and nu: after the fast pass the specimen rests at a
                   load of (0.4 to 1) x probe x the fast peak, and E and nu are the secants from the
                   start of the loading to the settled state, in [0, 1); 0: E and nu from the
                   curve (modulus_range)
    snapshot_every adaptive: steps between two snapshots (O.saveTmp) of the fast pass, >= sample_every
    settle_steps   adaptive: a rest (probe, hold) ends once no point has broken for this many
                   steps and the unbalanced force ratio is <= settle_unbalanced, >= sample_every
    settle_unbalanced  adaptive: see settle_steps, > 0
    hold_max       adaptive: ... or after this many steps of rest (a hold ended so falls back), >= 1;
                   bracket: a hold neither stable nor failed after hold_max steps of rest gets hold_max
                   more, then is unclassified
    levels         bracket: the strains to hold at (increasing, > 0; Brazilian: platen approach / D), or ()
                   to choose them by bisection (`vgcm.brackets`)
    bracket_width  bracket: the bisection ends once the bracket is this wide relative to its middle, in (0, 1)
    max_holds      bracket: ... or after this many holds, >= 1

    Why the adaptive control is built so, and what it was measured to give: docs/studies/adaptive-loading.md."""

    rate: float = RATE
    ramp_steps: int = 1000
    peak_drop: float = 0.05
    stop_fraction: float = 0.7
    post_peak_strain: float = 1.5
    max_strain: float = 0.02
    max_steps: int = 400000
    sample_every: int = 20
    iso_steps: int = 2000
    iso_tolerance: float = 0.005
    servo: float = 0.0
    progress: float = 10.0
    control: str = "constant"
    fast: float = 4.0
    slow: float = 0.5
    rewind: float = 0.9
    fallback: float = 0.9
    probe: float = 0.25
    snapshot_every: int = 500
    settle_steps: int = 1000
    settle_unbalanced: float = 1e-4
    hold_max: int = 20000
    after_peak: float = 4.0
    levels: tuple = ()
    bracket_width: float = 0.005
    max_holds: int = 10

    def __post_init__(self):
        if self.control not in CONTROLS:
            raise ValueError(f"control must be one of {', '.join(map(repr, CONTROLS))}, got {self.control!r}")
        checks = (
            ("rate", self.rate > 0, "> 0 [m per step]"),
            ("ramp_steps", self.ramp_steps >= 1, ">= 1"),
            ("peak_drop", 0 < self.peak_drop < 1, "in (0, 1)"),
            ("stop_fraction", 0 < self.stop_fraction < 1, "in (0, 1)"),
            ("post_peak_strain", self.post_peak_strain > 1, "> 1"),
            ("max_strain", self.max_strain > 0, "> 0"),
            ("max_steps", self.max_steps >= 1, ">= 1"),
            ("sample_every", self.sample_every >= 1, ">= 1"),
            ("iso_steps", self.iso_steps >= 1, ">= 1"),
            ("iso_tolerance", 0 < self.iso_tolerance < 1, "in (0, 1)"),
            ("servo", self.servo >= 0, ">= 0 (0: constant rate)"),
            ("progress", self.progress >= 0, ">= 0 [s]"),
            ("fast", self.fast >= 1, ">= 1 (a multiple of rate)"),
            ("slow", 0 < self.slow <= 1, "in (0, 1] (a fraction of rate)"),
            ("rewind", 0 < self.rewind < 1, "in (0, 1) (a fraction of the strain at the fast peak)"),
            ("fallback", 0 < self.fallback < 1, "in (0, 1) (a fraction of the failed hold's strain)"),
            ("probe", 0 <= self.probe < 1, "in [0, 1) (a fraction of the fast peak load; 0: no probe)"),
            ("snapshot_every", self.snapshot_every >= self.sample_every, ">= sample_every [steps]"),
            ("settle_steps", self.settle_steps >= self.sample_every, ">= sample_every [steps]"),
            ("settle_unbalanced", self.settle_unbalanced > 0, "> 0"),
            ("hold_max", self.hold_max >= 1, ">= 1 [steps]"),
            ("after_peak", self.after_peak > 0, "> 0 (a multiple of rate)"),
            ("bracket_width", 0 < self.bracket_width < 1, "in (0, 1) (relative to the bracket's middle)"),
            ("max_holds", self.max_holds >= 1, ">= 1"),
        )
        for name, ok, allowed in checks:
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v) or not ok:
                raise ValueError(f"{name} must be {allowed}, got {v!r}")
        try:
            levels = tuple(float(e) for e in self.levels)
        except (TypeError, ValueError):
            levels = None
        if levels is None or any(not (math.isfinite(e) and e > 0) for e in levels) or list(levels) != sorted(levels):
            raise ValueError(
                f"levels must be () or increasing strains > 0 (e.g. levels=(5.3e-3, 5.4e-3)), got {self.levels!r}"
            )
        self.levels = levels
        if self.control != "constant" and self.servo > 0:
            raise ValueError(
                f"servo must be 0 with control={self.control!r} (the control sets the speed), got servo={self.servo!r}"
            )

    def as_dict(self):
        return asdict(self)


def peak_skip(load):
    """Samples at the start of a curve where no peak is sought: the velocity ramp, and at least 5
    (start-up wobbles would pass for a peak otherwise)."""
    return max(5, int(math.ceil(load.ramp_steps / load.sample_every)))


class Control:
    """The interface of a loading control, all that vgcm.protocols and vgcm.lab know of one
    (`vgcm.controls.make(load, scene)` gives the one of `load.control`):

    speed()         the speed factor for the next sample_every steps, a multiple of load.rate; the
                    protocol's measure() calls it at every sample and moves the face accordingly
    drive(sampler, restore, moduli)
                    run the loading of `sampler` (a Sampler) to its end; returns (wall time [s], steps
                    spent).  restore(): what the protocol re-applies after O.loadTmp (its cached face
                    velocity, the pressures); moduli: the test measures E and nu
    starting(test, scene)
                    called before the loading: a control that is not validated for that case warns
    record          what the control did (the JSON's `control`), None when nothing to say
    peak_from       the first row of the curves where the peak is sought (earlier rows carry a faster
                    pass's overstress)
    secants         None, or (first row, row at rest, description): E and nu as secants between them"""

    record = None
    peak_from = 0
    secants = None

    def __init__(self, load, scene):
        self.load, self.scene = load, scene

    def speed(self):
        raise NotImplementedError

    def drive(self, sampler, restore, moduli):
        raise NotImplementedError

    def starting(self, test, scene):
        pass


class Speed:
    """The loading speed factor in [0, 1] at each sample: the start-up ramp, then (Loading.servo)
    the unbalanced-force servo on `scene.integrator.unbalanced`; it changes by at most
    sample_every/ramp_steps per sample."""

    def __init__(self, load, scene):
        from yade.wrapper import Omega

        self.O, self.load, self.scene = Omega(), load, scene
        self.start, self.factor = self.O.iter, 0.0

    def __call__(self):
        L = self.load
        ramp = min(1.0, (self.O.iter - self.start) / L.ramp_steps)
        target = 1.0
        if L.servo > 0 and ramp >= 1:  # from rest the ratio means nothing: the servo acts after the ramp
            target = min(1.0, max(0.0, 2.0 - self.scene.integrator.unbalanced / L.servo))
        change = L.sample_every / L.ramp_steps
        self.factor = min(ramp, self.factor + change, max(self.factor - change, target))
        return self.factor


class Constant(Control):
    """Loading.control = 'constant': the start-up ramp to `rate` (and the servo, Loading.servo), one pass
    to a stop rule or max_steps."""

    def __init__(self, load, scene):
        super().__init__(load, scene)
        self.speed = Speed(load, scene)

    def drive(self, sampler, restore, moduli):
        O = sampler.O
        start = O.iter
        return run_sampled(sampler, self.load.sample_every, self.load.max_steps), O.iter - start


class Sampler:
    """One row of the curves per call (`measure()` -> dict, plus step, crack counts and the circle
    contacts now, Law2_VgcmGeom_VgcmPhys_CohesiveFrictional.circleContacts: `circle_contacts`, the
    contacts between cells that were not Laguerre neighbours, platens left out, and
    `circle_contacts_compressed`, those in compression), the peak watch and the stop rules of
    `load`, progress lines; pauses O when `stop` is set (a vgcm.stops.Stop).

    name        the test (progress lines)
    measure     callable -> dict of the row's quantities
    key         the row's load (peak and stop rules), strain_key its strain
    hook        None, or a callable of each row, called after the peak rule and before the stop rules;
                a control's (it may set `stop`, and then no stop rule is looked at)
    observers   what watches the run without changing it (`Observer`s: a VTK time series,
                vgcm.series.Series): each sees every row after the hook, and the end (`finish`)"""

    def __init__(self, name, load, measure, key, strain_key, scene, observers=()):
        from yade.wrapper import Omega

        from .macro import FirstPeak

        self.O, self.name, self.load, self.measure, self.key, self.strain_key = (
            Omega(),
            name,
            load,
            measure,
            key,
            strain_key,
        )
        self.scene = scene
        self.rows, self.stop, self.start = [], "", self.O.iter
        self.peak = FirstPeak(load.peak_drop, peak_skip(load))
        self.hook = None
        self.observers = tuple(observers)
        self.t0 = self.tlast = time.time()

    def __call__(self):
        import numpy as np

        row = self.measure()
        row["step"] = self.O.iter - self.start
        row["cracks_tensile"], row["cracks_shear"] = self.scene.law.crackCounts()
        row["circle_contacts"], row["circle_contacts_compressed"] = self.scene.law.circleContacts()
        self.rows.append(row)
        v, eps = row[self.key], row[self.strain_key]
        if not np.isfinite(v):
            self.stop = stops.NON_FINITE
            self.O.pause()
            return
        first = self.peak.add(v, abs(eps))  # (load, |strain|) at the peak, once confirmed
        if self.hook is not None:
            self.hook(row)
        for o in self.observers:
            o.sample(self, row)
        if not self.stop:
            L = self.load
            if first is not None and v < L.stop_fraction * first[0]:
                self.stop = stops.load_drop(L.stop_fraction)
            elif first is not None and abs(eps) >= L.post_peak_strain * first[1]:
                self.stop = stops.post_peak_strain(L.post_peak_strain)
            elif abs(eps) >= L.max_strain:
                self.stop = stops.strain_limit(L.max_strain, first is not None)
        if self.load.progress and (time.time() - self.tlast >= self.load.progress or self.stop):
            self.tlast = time.time()
            rate = abs(eps) / max(time.time() - self.t0, 1e-9)
            eta = (self.load.max_strain - abs(eps)) / rate if rate > 0 else float("inf")
            print(
                f"[{self.name}] step {row['step']:7d}  strain {eps:.4e}  load {v / 1e6:9.3f} MPa  "
                f"(peak {self.peak.max / 1e6:.3f})  cracks {row['cracks_tensile']} tensile, {row['cracks_shear']} shear  "
                f"ETA <= {eta:.0f} s",
                flush=True,
            )
        if self.stop:
            self.O.pause()

    def finish(self, max_steps):
        """The stop reason once the loading has ended: the rule that fired, else the step budget; the observers'
        `finish` (the rows are then the curves kept, the scene in its final state)."""
        if not self.stop:
            self.stop = stops.step_budget(max_steps, self.peak.found is not None)
        for o in self.observers:
            o.finish(self)
        return self.stop

    def curves(self):
        import numpy as np

        return {k: np.array([r[k] for r in self.rows]) for k in self.rows[0]} if self.rows else {}


class Observer:
    """What watches a loading run without changing it (`Sampler.observers`; vgcm.series.Series writes a VTK
    time series).  A control's `Sampler.hook` steers the run; an observer only reads the scene and the rows.

    sample(sampler, row)  each new row of the curves, after the control's hook (sampler.rows[-1] is row)
    finish(sampler)       once, when the loading has ended: sampler.rows are the curves kept (a control that
                          rewinds the scene, O.loadTmp, drops rows it had shown to `sample`), the scene is in its
                          final state"""

    def sample(self, sampler, row):
        pass

    def finish(self, sampler):
        pass


_ACTIVE = None  # the sampler the PyRunner calls


def run_sampled(sampler, every, max_steps):
    """Run O with `sampler` (a callable with .O and .stop) in the engine loop every `every`
    steps, until it pauses O or max_steps pass; returns the wall time [s]."""
    global _ACTIVE
    from yade.wrapper import PyRunner

    from .scene import run

    O = sampler.O
    runner = PyRunner(iterPeriod=int(every), command="import vgcm.loading as _l; _l._ACTIVE()", label="vgcmSampler")
    O.engines = [e for e in O.engines if e.label != "vgcmSampler"] + [runner]
    _ACTIVE = sampler
    t0 = time.time()
    try:
        run(int(max_steps), intended_stop=lambda: bool(sampler.stop))  # the sampler pauses O when a stop rule fires
    finally:
        _ACTIVE = None
        O.engines = [e for e in O.engines if e.label != "vgcmSampler"]
    return time.time() - t0
