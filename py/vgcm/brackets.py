# SPDX-License-Identifier: GPL-2.0-or-later
"""The hold-test bracket of the quasi-static strength (`Loading.control = 'bracket'`; docs/lab-tests.md,
hold tests; docs/studies/reference.md):

    base run   the test at a constant `rate` (the usual start-up ramp) to its stop rules, with a
               snapshot (O.saveTmp) every snapshot_every steps from 3/4 of the running peak load on
               until the peak is confirmed;
               its curves are the run's curves (E, nu, the base peak)
    holds      for each level (an axial strain, Brazilian: platen approach / D): back to the last
               snapshot from which the face, braked over ramp_steps, comes to rest at <= the level; on
               at `rate`, braked, and held at rest.  The hold is
                 stable        once no contact point has broken for settle_steps steps and the
                               unbalanced force ratio is <= settle_unbalanced, the load still above
                               (1 - peak_drop) x its value when the rest began;
                 failed        once the load falls below (1 - peak_drop) x that value;
                 unclassified  neither after hold_max steps of rest, nor after hold_max more (a
                               creeping hold is never called stable).
    bracket    lower bound: the relaxed load (at the end of the hold) of the highest stable level;
               upper bound: the lower of the start load of the lowest failed level above it and the
               base run's peak (with the bilinear law a held level may never fail: the base peak then
               bounds it); a failed level that started below the lower bound (it was failing while the
               face braked) bounds nothing.  Levels are `Loading.levels` as given, or chosen by bisection in strain
               (`next_level`) until the bracket is <= bracket_width wide (relative to its middle),
               max_holds holds have run, or two levels are closer than LEVEL_RESOLUTION x the peak strain
               or two samples' travel at `rate`.

The scene ends in the base run's final state (the crack pattern and the files are the base run's).
`Bracket` is the logic one sample at a time, without YADE; `BracketControl` feeds it from the scene; `drive`
runs the phases on a `vgcm.loading.Sampler`; `bracket` and `next_level` are pure functions of the holds."""

import math
from dataclasses import dataclass

from . import stops
from .loading import Control, run_sampled

#: levels closer than this fraction of the base peak strain are not split further
LEVEL_RESOLUTION = 1e-3
#: the first level of the bisection, and the steps down from it while no level is stable (x peak strain)
FIRST_LEVEL, STEP_DOWN = 0.95, 0.05
#: snapshots are kept from this fraction of the running peak load on (the holds' levels lie above it)
SNAPSHOT_FROM = 0.75
#: outcomes of a hold
STABLE, FAILED, UNCLASSIFIED = "stable", "failed", "unclassified"


def bracket(holds, base_peak):
    """(lower, upper, width, why) of the quasi-static strength from the held levels (dicts with strain,
    outcome, start_load, end_load) and the base run's peak load; width = (upper - lower) / middle; lower is
    None without a stable level (why says so).  A failed level above the highest stable one bounds the
    strength from above by its start load, unless that load is below the stable level's relaxed one: its
    cracks grew while the face braked, the specimen was failing before the rest began (why counts them)."""
    stable = [h for h in holds if h["outcome"] == STABLE]
    if not stable:
        return None, base_peak, None, "no stable level"
    top = max(stable, key=lambda h: h["strain"])
    lower = top["end_load"]
    above = [h["start_load"] for h in holds if h["outcome"] == FAILED and h["strain"] > top["strain"]]
    failed = [v for v in above if v >= lower]
    upper = min([base_peak] + failed)
    why = (
        ""
        if len(failed) == len(above)
        else (
            f"{len(above) - len(failed)} failed level(s) started below the relaxed "
            "load of the highest stable one (failing while braked): no bound"
        )
    )
    return lower, upper, (upper - lower) / (0.5 * (upper + lower)), why


def next_level(holds, peak_strain, max_holds, resolution=0.0):
    """The next strain to hold at, or (None, why the search ends), from the holds so far (dicts with level,
    strain at rest, outcome), the base peak strain, the hold budget and the finest spacing of two levels
    (at least LEVEL_RESOLUTION x the peak strain): FIRST_LEVEL x the peak strain first; while no level is
    stable, down from the lowest one by STEP_DOWN x the peak strain x 1, 2, 4, ...; then the middle of the
    highest stable strain and the lowest strain above it that was not stable (or the peak strain)."""
    if len(holds) >= max_holds:
        return None, f"max_holds {max_holds} holds run"
    if not holds:
        return FIRST_LEVEL * peak_strain, ""
    at = lambda h: h["strain"] if h.get("strain") is not None else h["level"]
    stable = [at(h) for h in holds if h["outcome"] == STABLE]
    other = [at(h) for h in holds if h["outcome"] != STABLE]
    lo = max(stable) if stable else None
    hi = min([peak_strain] + [e for e in other if lo is None or e > lo])
    if lo is None:
        e = hi - STEP_DOWN * 2 ** (len(other) - 1) * peak_strain
        return (e, "") if e > 0 else (None, "no stable level above zero strain")
    resolution = max(resolution, LEVEL_RESOLUTION * peak_strain)
    if hi - lo < resolution:
        return None, f"levels {lo:.6g} and {hi:.6g} closer than the resolution {resolution:.3g}"
    return 0.5 * (lo + hi), ""


@dataclass
class Snapshot:
    """A saved state of the base run: O.saveTmp mark, iteration, |strain|, speed factor."""

    mark: str
    iteration: int
    strain: float
    factor: float


class Bracket:
    """The bracket control one sample at a time (the driver is `drive`).

    phase    'base' (the ramp, then rate) -> per hold: 'approach' (rate) -> 'brake' -> 'rest' -> 'done'
    factor   the speed now, a multiple of rate; it changes by at most sample_every/ramp_steps per sample
    holds    the finished holds: level, snapshot_strain, strain (at rest), start_load, end_load, min_load,
             cracks (at the start and end of the rest), rest_steps, steps (approach and rest),
             unbalanced (at the end), extended (a second hold_max), outcome"""

    def __init__(self, load):
        if load.control != "bracket":
            raise ValueError(f"Bracket needs control='bracket', got {load.control!r}")
        self.load, self.phase, self.factor, self.start = load, "base", 0.0, None
        self.snapshots, self.holds = [], []
        self.strain_per_step = None  # |strain| per step at full speed, from the base run
        self.hold = None

    def update(self, iteration, row):
        """The speed factor for the next sample_every steps, from the iteration and the last row
        (None before the first)."""
        L = self.load
        if self.start is None:
            self.start = iteration
        target = {
            "base": min(1.0, (iteration - self.start) / L.ramp_steps),
            "approach": 1.0,
            "brake": 0.0,
            "rest": 0.0,
            "done": 0.0,
        }[self.phase]
        # the row is a sample old: brake once the strain where the face would come to rest from the next
        # sample on reaches the level
        ahead = self.factor * L.sample_every * (self.strain_per_step or 0.0)
        if (
            self.phase == "approach"
            and row is not None
            and self.brake_strain(abs(row["strain"]) + ahead) >= self.hold["level"]
        ):
            self.phase, target = "brake", 0.0
        step = L.sample_every / L.ramp_steps
        self.factor = (
            target if abs(target - self.factor) <= step else self.factor + math.copysign(step, target - self.factor)
        )
        return self.factor

    def brake_strain(self, strain, factor=None):
        """Where the face comes to rest if it brakes from `strain` at speed `factor` (default: the current one),
        over factor x ramp_steps steps at a mean factor/2."""
        factor = self.factor if factor is None else factor
        return strain + 0.5 * factor**2 * self.load.ramp_steps * (self.strain_per_step or 0.0)

    # snapshots of the base run -----------------------------------------------
    def wants_snapshot(self, iteration, load, running_max):
        last = self.snapshots[-1].iteration if self.snapshots else -(10**18)
        return (
            self.phase == "base"
            and iteration - last >= self.load.snapshot_every
            and load >= SNAPSHOT_FROM * running_max
            and self.factor == 1.0
        )

    def add_snapshot(self, iteration, strain):
        s = Snapshot(f"vgcmBracket{len(self.snapshots)}", int(iteration), abs(float(strain)), self.factor)
        self.snapshots.append(s)
        return s

    def base_sample(self, iteration, strain):
        """A sample of the base run: the strain per step at full speed, from the last two full-speed samples."""
        strain = abs(float(strain))
        last = getattr(self, "_last_full", None)
        if self.factor == 1.0:
            if last is not None and iteration > last[0]:
                self.strain_per_step = (strain - last[1]) / (iteration - last[0])
            self._last_full = (iteration, strain)

    def choose(self, level):
        """The last snapshot from which the face comes to rest at <= level (the first, at the start, if none)."""
        ok = [s for s in self.snapshots if self.brake_strain(s.strain, s.factor) <= level]
        return ok[-1] if ok else self.snapshots[0]

    # one hold -----------------------------------------------------------------
    def begin_hold(self, snapshot, level, iteration):
        self.phase, self.factor = "approach", snapshot.factor
        self.hold = {
            "level": float(level),
            "snapshot_strain": snapshot.strain,
            "strain": None,
            "start_load": None,
            "end_load": None,
            "min_load": None,
            "cracks": None,
            "rest_steps": 0,
            "steps": 0,
            "unbalanced": None,
            "extended": False,
            "outcome": None,
            "_from": int(iteration),
        }
        self.rest_start = self.quiet_since = self.cracks_last = None

    def watch(self, iteration, row, cracks, unbalanced):
        """At rest: the hold's outcome once decided (STABLE, FAILED, UNCLASSIFIED), else None."""
        L, h = self.load, self.hold
        if self.phase == "brake" and self.factor == 0.0:
            self.phase, self.rest_start, self.quiet_since, self.cracks_last = "rest", iteration, iteration, cracks
            h.update(
                strain=abs(float(row["strain"])),
                start_load=float(row["load"]),
                min_load=float(row["load"]),
                cracks=[int(cracks), None],
            )
            return None
        if self.phase != "rest":
            return None
        v = float(row["load"])
        h["min_load"] = min(h["min_load"], v)
        if cracks != self.cracks_last:
            self.cracks_last, self.quiet_since = cracks, iteration
        rest = iteration - self.rest_start
        outcome = None
        if v < (1 - L.peak_drop) * h["start_load"]:
            outcome = FAILED
        elif iteration - self.quiet_since >= L.settle_steps and unbalanced <= L.settle_unbalanced:
            outcome = STABLE
        elif rest >= L.hold_max * (2 if h["extended"] else 1):
            if h["extended"]:
                outcome = UNCLASSIFIED
            else:
                h["extended"] = True
        if outcome:
            h.update(
                end_load=v,
                cracks=[h["cracks"][0], int(cracks)],
                rest_steps=int(rest),
                steps=int(iteration - h.pop("_from")),
                unbalanced=float(unbalanced),
                outcome=outcome,
            )
            self.holds.append(h)
            self.phase, self.hold = "done", None
        return outcome

    def levels(self, peak_strain):
        """The levels to hold at, one at a time (Loading.levels, or the bisection of `next_level`); sets
        self.end (why the search ended)."""
        L = self.load
        if L.levels:
            for e in L.levels:
                yield float(e)
            self.end = "the given levels"
            return
        while True:
            width = self.result(None)["width"] if self.holds else None
            if width is not None and 0 <= width <= L.bracket_width:
                self.end = f"bracket <= {L.bracket_width:g} wide"
                return
            # two levels closer than two samples' travel come to rest at the same sample
            e, why = next_level(
                self.holds, peak_strain, L.max_holds, 2 * L.sample_every * (self.strain_per_step or 0.0)
            )
            if e is not None and any(h["level"] == e for h in self.holds):
                e, why = None, f"level {e:.6g} asked again (the face comes to rest where it did)"
            if e is None:
                self.end = why
                return
            yield e

    def result(self, base_peak):
        lo, hi, width, why = bracket(self.holds, base_peak if base_peak is not None else self.base_peak)
        return {"lower": lo, "upper": hi, "width": width, "why": why}


class BracketControl(Control):
    """Loading.control = 'bracket' (vgcm.loading.Control): `Bracket` fed from the scene and the sampler's last
    row, run by `drive`."""

    def __init__(self, load, scene):
        from yade.wrapper import Omega

        super().__init__(load, scene)
        self.O, self.logic, self.row = Omega(), Bracket(load), None
        self.logic.start = self.O.iter  # the ramp counts from here, as vgcm.loading.Speed's

    def speed(self):
        return self.logic.update(self.O.iter, self.row)

    def drive(self, sampler, restore, moduli):
        return drive(sampler, self, restore)

    @property
    def record(self):
        return dict(getattr(self.logic, "record", {}) or {}) or None


def drive(sampler, control, restore):
    """Run the base run and the holds on `sampler` (`control` a BracketControl); returns (wall time [s], steps
    spent).  The curves, stop reason and peak rule left on the sampler are the base run's; the record is
    `control.record`."""
    load, O = sampler.load, sampler.O
    ctl = control.logic
    start = O.iter

    def row_of(row):
        return {"strain": row[sampler.strain_key], "load": row[sampler.key]}

    def base_hook(row):
        control.row = row_of(row)
        ctl.base_sample(O.iter, row[sampler.strain_key])
        if sampler.peak.found is None and ctl.wants_snapshot(
            O.iter, row[sampler.key], sampler.peak.max
        ):  # levels lie before the peak
            O.saveTmp(ctl.add_snapshot(O.iter, row[sampler.strain_key]).mark)

    O.saveTmp(ctl.add_snapshot(O.iter, 0.0).mark)  # the start: always a snapshot
    sampler.hook = base_hook
    wall = run_sampled(sampler, load.sample_every, load.max_steps)
    base_rows, base_stop, base_rule, base_end = sampler.rows, sampler.stop, sampler.peak, O.iter
    O.saveTmp("vgcmBracketEnd")
    ctl.base_peak = base_rule.found[0] if base_rule.found else None
    record = ctl.record = {
        "base_steps": int(base_end - start),
        "snapshots": len(ctl.snapshots),
        "holds": ctl.holds,
        "base_peak": list(base_rule.found) if base_rule.found else None,
        "hold_steps": 0,
        "end": None,
        "bracket": None,
    }
    if base_rule.found is None:
        record["end"] = "the base run confirmed no peak"
        sampler.hook = None
        return wall, base_end - start
    never = type(base_rule)(load.peak_drop, 10**12)  # at rest no peak is sought
    spent = base_end - start
    for level in ctl.levels(abs(base_rule.found[1])):
        snap = ctl.choose(level)
        O.loadTmp(snap.mark)
        restore()
        sampler.rows, sampler.stop, sampler.peak = [], "", never
        ctl.begin_hold(snap, level, O.iter)
        control.row = None

        def hold_hook(row):
            control.row = row_of(row)
            outcome = ctl.watch(
                O.iter, control.row, sum(sampler.scene.law.crackCounts()), sampler.scene.integrator.unbalanced
            )
            if outcome:
                sampler.stop = stops.hold_ended(outcome)

        sampler.hook = hold_hook
        budget = max(
            1,
            int(abs(level - snap.strain) / (ctl.strain_per_step or 1e-12))
            + 2 * load.ramp_steps
            + 2 * load.hold_max
            + load.settle_steps,
        )
        wall += run_sampled(sampler, load.sample_every, budget)
        used = O.iter - snap.iteration
        spent += used
        record["hold_steps"] += int(used)
        if ctl.hold is not None:  # the budget ran out before the rest ended (it cannot, unless braking failed)
            h = ctl.hold
            h.update(outcome=UNCLASSIFIED, steps=int(used), why="the face did not come to rest within the budget")
            h.pop("_from", None)
            ctl.holds.append(h)
            ctl.hold, ctl.phase = None, "done"
    record["end"] = getattr(ctl, "end", None)
    record["bracket"] = ctl.result(ctl.base_peak)
    O.loadTmp("vgcmBracketEnd")
    restore()
    sampler.rows, sampler.stop, sampler.peak, sampler.hook = base_rows, base_stop, base_rule, None
    record["steps_spent"] = int(spent)
    return wall, spent
