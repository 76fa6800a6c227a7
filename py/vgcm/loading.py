# SPDX-License-Identifier: GPL-2.0-or-later
"""How a lab test is driven: the loading rates, `Loading` (rate, start-up ramp,
servo, stop rules), and the stepping loop that samples the curves.

    SOURCE_RATE      6.25e-7 m per step with O.dt = 1: the rate of the source (formulation §8)
    RATE             SOURCE_RATE / 64: the default of the compression and tension tests
    BRAZILIAN_RATE   SOURCE_RATE / 256: the default of the Brazilian test

Loading is by prescribed velocity: `Loading.rate` metres per step (the velocity
is rate / O.dt).  A constant rate is not quasi-static in this model, neither the source's nor the
default (docs/studies/reference.md measures by how much).  The default control,
`Loading.control = 'adaptive'` (`vgcm.adaptive`), spends the steps where the strength is decided
(docs/studies/default-control.md: how close it lands to the reference); 'constant' is one pass at
`rate`; 'bracket' brackets the quasi-static strength by hold tests (`vgcm.brackets`).

The curves are sampled inside YADE's engine loop (a PyRunner every
`Loading.sample_every` steps, `run_sampled`), which also stops the run: after
the peak, once the load has fallen below `Loading.stop_fraction` of it, or past
`Loading.post_peak_strain` x the strain at the peak, or at `Loading.max_strain`,
or after `Loading.max_steps` steps (vgcm.stops: the reasons as values; those two with
`after_peak` when the peak was confirmed before: the peak is then a result, vgcm.jobs).

The controls (`Loading.control`) share one interface, `Control`; `Constant` is the constant rate,
vgcm.adaptive and vgcm.brackets hold the others and vgcm.controls.make picks one.

Only the standard library, vgcm.stops and vgcm.parameters are imported at the top (the rates and
`Loading` are read by code that runs without numpy or YADE)."""

import math
import time
from dataclasses import asdict, dataclass, fields

from . import stops
from .parameters import BRAZILIAN_RATE as BRAZILIAN_RATE  # the rates and control names, read here too
from .parameters import CONTROLS as CONTROLS
from .parameters import LAB
from .parameters import RATE as RATE
from .parameters import SOURCE_RATE as SOURCE_RATE


def _d(name):
    return LAB[name].default


@dataclass
class Loading:
    """How a test is driven and when it stops.  Each field is the script parameter of the same name
    (vgcm.parameters, where its default, range and doc line are declared); the fields:
    """

    rate: float = _d("rate")
    ramp_steps: int = _d("ramp_steps")
    peak_drop: float = _d("peak_drop")
    stop_fraction: float = _d("stop_fraction")
    post_peak_strain: float = _d("post_peak_strain")
    max_strain: float = _d("max_strain")
    max_steps: int = _d("max_steps")
    sample_every: int = _d("sample_every")
    iso_steps: int = _d("iso_steps")
    iso_tolerance: float = _d("iso_tolerance")
    servo: float = _d("servo")
    progress: float = _d("progress")
    control: str = _d("control")
    fast: float = _d("fast")
    slow: float = _d("slow")
    rewind: float = _d("rewind")
    fallback: float = _d("fallback")
    probe: float = _d("probe")
    snapshot_every: int = _d("snapshot_every")
    settle_steps: int = _d("settle_steps")
    settle_unbalanced: float = _d("settle_unbalanced")
    hold_max: int = _d("hold_max")
    after_peak: float = _d("after_peak")
    levels: tuple = _d("levels")
    bracket_width: float = _d("bracket_width")
    max_holds: int = _d("max_holds")

    def __post_init__(self):
        for f in fields(self):  # each field's own range (vgcm.parameters)
            setattr(self, f.name, LAB[f.name].check(getattr(self, f.name)))
        for name in ("snapshot_every", "settle_steps"):  # the rules that tie two fields together
            if getattr(self, name) < self.sample_every:
                raise ValueError(f"{name} must be >= sample_every [steps], got {getattr(self, name)!r}")
        if self.control != "constant" and self.servo > 0:
            raise ValueError(
                f"servo must be 0 with control={self.control!r} (the control sets the speed), got servo={self.servo!r}"
            )

    def as_dict(self):
        return asdict(self)


Loading.__doc__ += "\n".join("    " + LAB[f.name].line() for f in fields(Loading)) + (
    "\n\n    What the default (adaptive) control was measured to give: docs/studies/default-control.md."
)


def peak_skip(load):
    """Samples at the start of a curve where no peak is sought: the velocity ramp, and at least 5
    (start-up wobbles would pass for a peak otherwise)."""
    return max(5, int(math.ceil(load.ramp_steps / load.sample_every)))


def eta_bound(load, strain, strain_rate, peak, step, step_rate):
    """Seconds left at most, at the run's mean speeds (strain and steps per second): to the first stop rule
    that must fire, the step budget, max_strain, and once the peak (load, strain) is confirmed,
    post_peak_strain x its strain."""
    inf = float("inf")
    bounds = [(load.max_strain - strain) / strain_rate if strain_rate > 0 else inf]
    bounds.append((load.max_steps - step) / step_rate if step_rate > 0 else inf)
    if peak is not None and strain_rate > 0:
        bounds.append((load.post_peak_strain * peak[1] - strain) / strain_rate)
    return max(0.0, min(bounds))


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
                vgcm.series.Series): each sees every row after the hook, and the end (`finish`)
    cracked_peak  True: the peak rule confirms a peak only once a contact point has broken (a confined
                specimen's faces wobble after the isotropic phase: a dip with no crack is no peak;
                vgcm.macro.FirstPeak)
    loaded_start  True: the loading starts from a loaded state not yet at rest (after the confined tests'
                isotropic phase); a control that measures from the start lets it settle first"""

    def __init__(
        self, name, load, measure, key, strain_key, scene, observers=(), cracked_peak=False, loaded_start=False
    ):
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
        self.cracked_peak, self.loaded_start = cracked_peak, loaded_start
        self.hook = self.left = None
        self.observers = tuple(observers)
        self.t0 = self.tlast = time.time()
        self.executed = 0  # steps run so far (a control that rewinds runs some twice)

    def __call__(self):
        import numpy as np

        row = self.measure()
        self.executed += self.load.sample_every
        row["step"] = self.O.iter - self.start
        row["cracks_tensile"], row["cracks_shear"] = self.scene.law.crackCounts()
        row["circle_contacts"], row["circle_contacts_compressed"] = self.scene.law.circleContacts()
        self.rows.append(row)
        v, eps = row[self.key], row[self.strain_key]
        if not np.isfinite(v):
            self.stop = stops.NON_FINITE
            stop_after_this_step(self.O)
            return
        cracks = row["cracks_tensile"] + row["cracks_shear"] if self.cracked_peak else None
        first = self.peak.add(v, abs(eps), cracks)  # (load, |strain|) at the peak, once confirmed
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
            print(
                f"[{self.name}] step {row['step']:7d}  strain {eps:.4e}  load {v / 1e6:9.3f} MPa  "
                f"(peak {self.peak.max / 1e6:.3f})  cracks {row['cracks_tensile']} tensile, {row['cracks_shear']} shear  "
                + self.eta(row, abs(eps), first),
                flush=True,
            )
        if self.stop:
            stop_after_this_step(self.O)

    def eta(self, row, strain, first):
        """The progress line's time left: the control's estimate from its phases' lengths (`left`: callable of
        the row and the confirmed peak -> (steps, phase) or None) at the run's mean speed in steps per second,
        else the bound `eta_bound`."""
        elapsed = max(time.time() - self.t0, 1e-9)
        left = self.left(row, first) if self.left is not None else None
        if left is not None:
            steps = min(left[0], max(0, self.load.max_steps - self.executed))
            return f"ETA ~{steps * elapsed / max(self.executed, 1):.0f} s ({left[1]}: ~{steps} steps left)"
        eta = eta_bound(self.load, strain, strain / elapsed, first, row["step"], row["step"] / elapsed)
        return f"ETA <= {eta:.0f} s" + ("" if first else " (before the peak: to max_strain or the step budget)")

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


def stop_after_this_step(O):
    """Stop O's loop once the step under way has ended (from an engine: the sampler, a phase's runner).
    O.stopAtIter, not O.pause(): YADE ends the loop after the whole step then (the iteration counter and the
    time advanced), while O.pause() clears the running flag at once, so that O.wait() may return, and the
    caller read O.iter or O.saveTmp/O.loadTmp the scene, while the engine thread is still finishing the step
    (at times one step short: the step counts of a rewinding control then differ between two runs)."""
    O.stopAtIter = O.iter + 1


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
