# SPDX-License-Identifier: GPL-2.0-or-later
"""The adaptive loading control (`Loading.control = 'adaptive'`, docs/lab-tests.md, loading control):

    fast pass  the face loads at fast x rate, with a snapshot (O.saveTmp) every snapshot_every steps,
               until the peak is confirmed (Loading.peak_drop)
    probe      (E and nu wanted, Loading.probe > 0) back to the start (a loaded start, after the confined
               tests' isotropic phase: first at rest there until settled, the secants' origin); the face moves to the strain
               probe x the fast peak / the fast pass's slope, accelerating over ramp_steps and braking over
               ramp_steps, and the specimen rests until settled; E and nu are the secants from the start of the loading to that state (the elastic
               moduli at rest: below the first cracks, vgcm.parameters.ELASTIC_RANGE)
    hold       back to the last snapshot from which the face stops at <= rewind x the strain at the
               fast peak; the specimen rests until settled (the cracks the fast pass left behind grow
               at constant strain)
    slow pass  slow x rate until the peak is confirmed again
    fallback   the slow pass must rise to its peak after its restart: a load at rest below
               stop_fraction x its value when the rest began (the specimen fails at constant strain),
               a hold that does not settle within hold_max steps (the cracks keep growing at rest),
               or a peak within the restart ramp (the load does not rise after the rest), means the
               hold began past the quasi-static peak; the scene then goes back to <= fallback x that
               hold's strain limit, rests, and runs the slow pass again from there, and so on (the
               first snapshot, at the start, is the last resort)
    after      after_peak x rate to the stop rules

`Adaptive` is the logic one sample at a time, without YADE; `AdaptiveControl` feeds it from the scene
(the vgcm.loading.Control of this control); `drive` runs the phases on a `vgcm.loading.Sampler`."""

import math
from dataclasses import dataclass

from . import stops
from .loading import Control, peak_skip, run_sampled


class Adaptive:
    """The adaptive control one sample at a time (the driver is `drive`).

    phase     'fast' -> ['origin' (at rest; a loaded start)] -> 'approach' -> 'probe' (at rest; ends once settled: 'probed') -> 'hold' (at rest; ends once
              settled) -> 'slow' (until the peak is confirmed, `peak_confirmed`) -> 'after'
    factor    the speed now, as a multiple of rate; towards the phase's target it changes by at
              most max(speed at the phase's start, target) x sample_every/ramp_steps per sample,
              so every change of speed (the start, the braking into a rest, the restart) takes
              ramp_steps
    snapshots [Snapshot]: the fast pass's saved states, oldest first
    record    what happened (JSON 'control'): fast_steps (the fast pass, discarded_steps of them after
              the hold's snapshot), fast_peak (load, strain), probe_steps, probe_end, probe_strain (where
              the probe's rest began), rewind_strain (the hold's snapshot), hold_strain (its
              stop_strain), hold_steps, hold_end (why), hold_cracks (broken points at its start and
              end), hold_load (the load at its start and at its end, at rest), slow_steps, after_steps, fallbacks (the failed attempts: hold_strain, steps spent,
              why), late_peak (why the peak is late when no snapshot was left to fall back to, else
              None), peak_from (the first row of the curves where the peak is sought: the slow pass's),
              steps_spent (every step, discarded ones included)"""

    def __init__(self, load):
        if load.control != "adaptive":
            raise ValueError(f"Adaptive needs control='adaptive', got {load.control!r}")
        self.load, self.phase, self.factor, self.span = load, "fast", 0.0, load.fast
        self.snapshots = []
        self.travel, self.last_iteration = 0.0, None  # fast pass: sum of factor x steps (rate x steps = metres)
        self.rest_start = self.stopped_at = self.quiet_since = self.cracks_last = None
        self.left = 0.0  # approach: the travel still to go (factor x steps)
        self.after_start = None
        self.record = {
            "fast_steps": 0,
            "discarded_steps": 0,
            "fast_peak": None,
            "probe_steps": 0,
            "probe_end": None,
            "probe_strain": None,
            "rewind_strain": None,
            "hold_strain": None,
            "hold_steps": 0,
            "hold_end": None,
            "hold_cracks": None,
            "hold_load": None,
            "slow_steps": 0,
            "after_steps": 0,
            "fallbacks": [],
            "late_peak": None,
            "peak_from": 0,
        }

    def target(self):
        L = self.load
        targets = {"fast": L.fast, "origin": 0.0, "approach": self.span, "probe": 0.0, "probed": 0.0, "hold": 0.0}
        return dict(targets, slow=L.slow, after=L.after_peak)[self.phase]

    def peak_confirmed(self, iteration):
        """The sampler has confirmed the peak: in the slow pass, go on at after_peak x rate."""
        if self.phase == "slow":
            self.phase, self.span, self.after_start = "after", max(self.factor, self.load.after_peak), int(iteration)

    def update(self, iteration, cracks, unbalanced):
        """The speed factor for the next sample_every steps, from the iteration, the broken points
        so far and the unbalanced force ratio now.  At rest (probe, hold) the phase ends once no
        point has broken for settle_steps steps with the face stopped and unbalanced <=
        settle_unbalanced, or after hold_max steps."""
        L = self.load
        if self.phase == "fast" and self.last_iteration is not None:
            self.travel += self.factor * (iteration - self.last_iteration)
        if self.phase == "approach":
            self.left -= self.factor * (iteration - self.last_iteration)
            if self.left <= 0.5 * self.factor**2 / self.span * L.ramp_steps:  # the braking distance from here
                self.phase, self.rest_start = "probe", iteration
        self.last_iteration = iteration
        if self.phase in ("origin", "probe", "hold"):
            if self.factor == 0.0 and self.stopped_at is None:
                self.stopped_at = self.quiet_since = iteration
            if cracks != self.cracks_last:
                self.cracks_last, self.quiet_since = cracks, iteration
            quiet = self.stopped_at is not None and iteration - max(self.quiet_since, self.stopped_at) >= L.settle_steps
            if quiet and unbalanced <= L.settle_unbalanced:
                self._end_rest(iteration, cracks, "settled")
            elif iteration - self.rest_start >= L.hold_max:
                self._end_rest(iteration, cracks, f"hold_max {L.hold_max} steps")
        target = self.target()
        step = self.span * L.sample_every / L.ramp_steps
        self.factor = (
            target if abs(target - self.factor) <= step else self.factor + math.copysign(step, target - self.factor)
        )
        return self.factor

    def _end_rest(self, iteration, cracks, why):
        if self.phase == "origin":  # the loaded start has settled: the probe's approach begins
            self.phase, self.last_iteration = "approach", iteration
            self.stopped_at = self.quiet_since = self.cracks_last = None  # the probe's rest starts afresh
            self.record.update(origin_end=why)
            return
        if self.phase == "probe":  # its steps: the driver counts them (it runs on to the next sample)
            self.phase = "probed"
            self.record.update(probe_end=why)
            return
        self.phase, self.span = "slow", max(self.factor, self.load.slow)
        self.record.update(
            hold_steps=int(iteration - self.rest_start),
            hold_end=why,
            hold_cracks=[self.record["hold_cracks"][0], int(cracks)],
        )

    def _rest(self, snapshot, phase):
        self.phase, self.factor, self.span = phase, snapshot.factor, snapshot.factor
        self.rest_start, self.stopped_at, self.quiet_since, self.cracks_last = snapshot.iteration, None, None, None

    def steps_left(self, iteration, strain, peak):
        """(steps, phase): an estimate of the steps still to run from the phases' lengths, or None in the fast
        pass (its peak is not known yet).  strain: |strain| now; peak: (load, |strain|) of the slow pass's
        confirmed peak, or None.  Each rest (origin, probe, hold) takes ramp_steps + settle_steps (a rest that
        has taken longer: one more sample); the slow pass runs, at slow x rate, from the hold's strain to the
        fast pass's peak strain; after the peak the loading goes on at after_peak x rate to post_peak_strain x
        the peak strain; at the fast pass's strain per unit of travel.  The slow pass's peak comes at 0.13-2.25
        of the way from the hold's strain to the fast peak's (docs/lab-tests.md), a load-drop stop ends a run
        sooner and a fallback adds a hold and a slow pass: the estimate is firm once the peak is confirmed."""
        L, per, fast_peak = self.load, self._per_travel(), self.record["fast_peak"]
        if self.phase == "fast" or not per or not fast_peak:
            return None
        rest = min(L.ramp_steps + L.settle_steps, L.hold_max)
        left = max(L.sample_every, rest - (iteration - self.rest_start)) if self.rest_start is not None else rest
        top = fast_peak[1]
        slow = lambda e: max(0.0, top - e) / (L.slow * per)
        after = lambda e, at: max(0.0, L.post_peak_strain * at - e) / (L.after_peak * per)
        if self.phase == "after":
            return int(after(strain, peak[1] if peak is not None else top)), "after the peak"
        if self.phase == "slow":
            return int(slow(strain) + after(top, top)), "slow pass"
        if self.phase == "hold":
            return int(left + slow(self.record["hold_strain"]) + after(top, top)), "hold"
        # the probe (origin, approach, probe, probed), then a hold at about rewind x the fast peak's strain
        approach = max(0.0, self.left) / self.span if self.phase in ("origin", "approach") and self.span else 0.0
        rests = {"origin": left + rest, "approach": rest, "probe": left}.get(self.phase, 0)
        return int(approach + rests + rest + slow(L.rewind * top) + after(top, top)), "probe"

    # snapshots of the fast pass ------------------------------------------------
    def wants_snapshot(self, iteration):
        return self.phase == "fast" and (
            not self.snapshots or iteration - self.snapshots[-1].iteration >= self.load.snapshot_every
        )

    def add_snapshot(self, iteration, rows, strain):
        """Register a snapshot, saved under the name `mark()` gave (every snapshot of the fast pass is kept:
        the probe, the hold and the fallbacks each go back to one)."""
        self.snapshots.append(
            Snapshot(self.mark(), int(iteration), int(rows), abs(float(strain)), self.factor, self.travel)
        )

    def mark(self):
        """The name of the next snapshot (O.saveTmp)."""
        return f"vgcmAdaptive{len(self.snapshots)}"

    def stop_strain(self, snapshot):
        """The strain where the face stops after a rewind to `snapshot`: its strain plus the braking
        distance (from snapshot.factor to 0 over ramp_steps), at the strain per unit of travel
        (factor x steps) of the fast pass so far."""
        return snapshot.strain + 0.5 * snapshot.factor * self.load.ramp_steps * self._per_travel()

    def choose(self, limit):
        """The snapshot to rewind to: the last whose `stop_strain` (where the rest begins) is <= limit
        (the first, at the start of the loading, if no other is)."""
        if not self.snapshots:
            raise RuntimeError("adaptive loading: no snapshot to rewind to")
        ok = [s for s in self.snapshots if self.stop_strain(s) <= limit]
        return ok[-1] if ok else self.snapshots[0]

    def probe_travel(self, strains, loads, peak_load):
        """The travel (factor x steps) from the start to the strain probe x peak_load / E_fast, E_fast the slope of
        the fast pass's curve (strains, loads) over 30-70 % of its peak (early in the fast pass the load leads
        the strain: the specimen's inertia while the face accelerates), at the strain per unit of travel of the
        fast pass (None: no slope)."""
        import numpy as np

        e, f = np.abs(np.asarray(strains, float)), np.asarray(loads, float)
        top = int(np.argmax(f))
        sel = (f[: top + 1] >= 0.3 * peak_load) & (f[: top + 1] <= 0.7 * peak_load)
        per_travel = self._per_travel()
        if sel.sum() < 3 or not per_travel:
            return None
        slope = float(np.polyfit(e[: top + 1][sel], f[: top + 1][sel], 1)[0])
        return self.load.probe * peak_load / slope / per_travel if slope > 0 else None

    def rewound(self, snapshot, iteration_before, start, cracks, peak):
        """The scene is back at `snapshot` after the fast pass (iteration_before; start: the loading's first
        iteration; peak: (load, strain) of the fast pass): the hold begins."""
        self._rest(snapshot, "hold")
        self.record.update(
            fast_steps=int(iteration_before - start),
            discarded_steps=int(iteration_before - snapshot.iteration),
            rewind_strain=snapshot.strain,
            hold_strain=self.stop_strain(snapshot),
            fast_peak=[float(peak[0]), float(peak[1])],
            hold_cracks=[int(cracks), None],
        )

    def approaching(self, snapshot, travel, settle_first=False):
        """The scene is back at the start (`snapshot`) for the probe: the face moves by `travel` (factor x
        steps) at up to travel / ramp_steps x rate, accelerating and braking over ramp_steps, then rests.
        settle_first (a loaded start: the isotropic phase of the confined tests ends before the specimen is at
        rest): the specimen first rests at the start until settled, the probe's origin."""
        self.phase, self.factor, self.span, self.left = "approach", 0.0, travel / self.load.ramp_steps, travel
        if settle_first:
            self.phase, self.rest_start = "origin", snapshot.iteration
        self.last_iteration = snapshot.iteration
        self.stopped_at, self.quiet_since, self.cracks_last = None, None, None
        self.record.update(probe_strain=snapshot.strain + travel * self._per_travel())

    def _per_travel(self):
        moved = [s for s in self.snapshots if s.travel > 0 and s.strain > 0]
        return moved[-1].strain / moved[-1].travel if moved else 0.0

    def fell_back(self, snapshot, steps, why, cracks):
        """The slow pass found its peak at the hold (`why`): the scene is back at `snapshot`, after `steps`
        steps of hold and slow pass that no result keeps; the hold begins again."""
        r = self.record
        r["fallbacks"].append(
            {"hold_strain": r["hold_strain"], "hold_steps": r["hold_steps"], "steps": int(steps), "why": why}
        )
        self._rest(snapshot, "hold")
        self.after_start = None
        r.update(
            rewind_strain=snapshot.strain,
            hold_strain=self.stop_strain(snapshot),
            hold_steps=0,
            hold_end=None,
            hold_cracks=[int(cracks), None],
            hold_load=None,
        )


@dataclass
class Snapshot:
    """A saved state of the fast pass: O.saveTmp mark, iteration, rows of the curves then, |strain|,
    speed factor, travel (sum of factor x steps so far)."""

    mark: str
    iteration: int
    rows: int
    strain: float
    factor: float
    travel: float = 0.0


class AdaptiveControl(Control):
    """Loading.control = 'adaptive' (vgcm.loading.Control): `Adaptive` fed from the scene, run by `drive`."""

    def __init__(self, load, scene):
        from yade.wrapper import Omega

        super().__init__(load, scene)
        self.O, self.logic = Omega(), Adaptive(load)

    def speed(self):
        return self.logic.update(self.O.iter, sum(self.scene.law.crackCounts()), self.scene.integrator.unbalanced)

    def drive(self, sampler, restore, moduli):
        return drive(sampler, self, restore, moduli)

    @property
    def record(self):
        return dict(self.logic.record)

    @property
    def peak_from(self):
        return self.logic.record.get("peak_from", 0)

    @property
    def secants(self):
        r = self.logic.record
        probe = r.get("probe_row")
        if not probe:
            return None
        return (
            r["probe_origin"],
            probe,
            f"secants from the start of the loading to the adaptive probe's state at rest "
            f"({100 * probe['load'] / r['fast_peak'][0]:.0f} % of the fast peak load)",
        )


def late_peak(peak_rule, load):
    """Why the slow pass's confirmed peak (`peak_rule`, fed from the slow pass's first row on) cannot be
    the strength ('' if it can): it came within the restart ramp (the load did not rise after the
    rest: the hold was past the quasi-static peak)."""
    return "the peak came within the restart ramp" if peak_rule.max_index < peak_skip(load) else ""


def collapsed(load_now, load_at_rest_start, load):
    """At rest, the specimen fails at constant strain: the load is below stop_fraction x its value when the
    rest began."""
    return load_now < load.stop_fraction * load_at_rest_start


def unsettled(hold_end):
    """The hold ended at hold_max, not settled (`Adaptive.record['hold_end']`): the cracks kept growing at
    constant strain, so the hold began past the quasi-static peak."""
    return bool(hold_end) and hold_end.startswith("hold_max")


def drive(sampler, control, restore, probe):
    """Run the adaptive loading of `sampler` (`control` an AdaptiveControl); returns (wall time [s], steps spent).

    The fast pass with snapshots to the confirmed peak; if `probe` (the test measures E and nu) and
    Loading.probe > 0, O.loadTmp of the start, the probe's approach and rest, its settled row kept in the record
    (probe_origin: the curves' first row); O.loadTmp of the hold's snapshot, the curves cut back to it,
    the hold, the slow pass (the peak is sought from its first row on: the loads of the fast pass and of the
    braking into the rest carry the fast pass's overstress), the fallbacks while the slow pass's peak is
    late, the rest at after_peak x rate to a stop rule.  `restore()` re-applies after every O.loadTmp what it does not restore (the protocol's cached
    face velocity, the pressures).  max_steps bounds the steps spent, discarded ones included."""
    load, O = sampler.load, sampler.O
    ctl = control.logic
    start = O.iter

    def snapshot_hook(row):
        if ctl.wants_snapshot(O.iter):
            O.saveTmp(ctl.mark())
            ctl.add_snapshot(O.iter, len(sampler.rows), row[sampler.strain_key])
        if sampler.peak.found is not None:  # the fast pass ends at its confirmed peak
            sampler.stop = stops.FAST_PEAK

    O.saveTmp(ctl.mark())  # the start: always a snapshot
    ctl.add_snapshot(O.iter, 0, 0.0)
    sampler.hook = snapshot_hook
    wall = run_sampled(sampler, load.sample_every, load.max_steps)
    sampler.hook = None
    spent = O.iter - start
    if getattr(sampler.stop, "why", None) is not stops.Why.FAST_PEAK:
        ctl.record.update(fast_steps=int(spent), steps_spent=int(spent))
        return wall, spent
    peak, fast_rows, fast_end = sampler.peak.found, sampler.rows, O.iter
    ctl.record["fast_peak"] = [float(peak[0]), float(peak[1])]
    sampler.left = lambda row, first: ctl.steps_left(O.iter, abs(row[sampler.strain_key]), first)
    PeakRule = type(sampler.peak)
    Never = PeakRule(load.peak_drop, 10**12)  # at rest no peak is sought

    def rewind_to(snap, rows):
        O.loadTmp(snap.mark)
        sampler.rows, sampler.stop = rows, ""
        sampler.peak = Never
        restore()

    if probe and load.probe > 0:
        strains = [r[sampler.strain_key] for r in fast_rows]
        travel = ctl.probe_travel(strains, [r[sampler.key] for r in fast_rows], peak[0])
        if travel is None:
            ctl.record["probe_end"] = "no rising branch in the fast pass to aim the probe at"
        else:
            snap, origin = ctl.snapshots[0], [fast_rows[0]]
            rewind_to(snap, [])
            ctl.approaching(snap, travel, settle_first=sampler.loaded_start)

            def probe_hook(row):
                if ctl.phase == "origin":
                    origin[0] = row  # the last row at rest before the approach: the secants' origin
                elif ctl.phase == "probed":
                    sampler.stop = stops.PROBE_SETTLED

            sampler.hook = probe_hook
            wall += run_sampled(sampler, load.sample_every, max(1, load.max_steps - spent))
            spent += O.iter - snap.iteration
            ctl.record.update(
                probe_steps=int(O.iter - snap.iteration),
                probe_origin=dict(origin[0]),
                probe_row=dict(sampler.rows[-1]) if sampler.rows else None,
            )
    limit = load.rewind * abs(peak[1])
    snap = ctl.choose(limit)
    rewind_to(snap, fast_rows[: snap.rows])
    ctl.rewound(snap, fast_end, start, sum(sampler.scene.law.crackCounts()), peak)
    while True:
        first = [None, None, None]  # the rest's first load, the slow pass's first row, the rest's last load

        # the hooks of this pass: first and snap bound when they are defined
        def hook(row, first=first):
            if ctl.phase == "hold":
                first[0] = row[sampler.key] if first[0] is None else first[0]
                first[2] = row[sampler.key]
                if collapsed(row[sampler.key], first[0], load):
                    fall_back("the load fell during the hold")
                return
            if ctl.phase == "slow" and first[1] is None:  # the peak is sought from the end of the rest on
                ctl.record["hold_load"] = [first[0], first[2]]
                if unsettled(ctl.record["hold_end"]):
                    fall_back("the hold did not settle within hold_max steps")
                    if sampler.stop:
                        return
                first[1] = len(sampler.rows) - 1
                ctl.record["peak_from"] = first[1]
                sampler.peak = PeakRule(load.peak_drop, 0)
                cracks = row["cracks_tensile"] + row["cracks_shear"] if sampler.cracked_peak else None
                sampler.peak.add(row[sampler.key], abs(row[sampler.strain_key]), cracks)
            if sampler.peak.found is not None and ctl.phase == "slow":
                why = late_peak(sampler.peak, load)
                if why:
                    fall_back(why)
                    if sampler.stop:
                        return
                ctl.peak_confirmed(O.iter)

        def fall_back(why, snap=snap):
            if snap is not ctl.snapshots[0]:
                sampler.stop = stops.late_peak(why)
            elif ctl.record["late_peak"] is None:
                ctl.record["late_peak"] = why  # no snapshot left to fall back to: flagged

        sampler.hook = hook
        wall += run_sampled(sampler, load.sample_every, max(1, load.max_steps - spent))
        if getattr(sampler.stop, "why", None) is not stops.Why.LATE_PEAK:
            break
        used = O.iter - snap.iteration
        spent += used
        limit = load.fallback * min(limit, ctl.stop_strain(snap))
        why, snap = sampler.stop.detail, ctl.choose(limit)
        rewind_to(snap, fast_rows[: snap.rows])
        ctl.fell_back(snap, used, why, sum(sampler.scene.law.crackCounts()))
    sampler.hook = sampler.left = None
    spent += O.iter - snap.iteration
    after = O.iter - ctl.after_start if ctl.after_start is not None else 0
    ctl.record.update(
        steps_spent=int(spent),
        after_steps=int(after),
        slow_steps=int(O.iter - snap.iteration - ctl.record["hold_steps"] - after),
    )
    return wall, spent
