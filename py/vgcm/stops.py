# SPDX-License-Identifier: GPL-2.0-or-later
"""Why a loading run stopped, as values (`Why`) with their messages (`Stop`).

    r = vgcm.protocols.compression(scene)
    r.stop.why                  # vgcm.stops.Why.LOAD_DROP
    r.stop.after_peak           # a strain-limit or step-budget stop after a confirmed peak
    str(r.stop)                 # 'load below 0.7 x peak' (the JSON's `stop`)

Code decides on `why` and `after_peak`, never on the wording.  A lab test's JSON carries the message
(`stop`), the value (`stop_reason`: Why's value) and `stop_after_peak`; `no_peak_in` reads them.

Only the standard library is imported (vgcm.jobs reads results without numpy or YADE)."""

import enum


class Why(enum.Enum):
    """The stop rules (vgcm.loading.Sampler) and the controls' own stops (vgcm.adaptive, vgcm.brackets)."""

    LOAD_DROP = "load_drop"  # after the peak, the load fell below stop_fraction x it
    POST_PEAK_STRAIN = "post_peak_strain"  # after the peak, the strain passed post_peak_strain x its strain
    STRAIN_LIMIT = "strain_limit"  # max_strain
    STEP_BUDGET = "step_budget"  # max_steps
    NON_FINITE = "non_finite"  # the load is not finite
    FAST_PEAK = "fast_peak"  # adaptive: the fast pass confirmed its peak
    PROBE_SETTLED = "probe_settled"  # adaptive: the probe's rest settled
    LATE_PEAK = "late_peak"  # adaptive: the slow pass's peak is late (a fallback follows)
    HOLD_ENDED = "hold_ended"  # bracket: a hold was classified


#: the stops of a run that has no confirmed peak unless `after_peak`
NO_PEAK = (Why.STEP_BUDGET, Why.STRAIN_LIMIT, Why.NON_FINITE)
#: the prefix of the message of a strain-limit or step-budget stop after a confirmed peak
AFTER_PEAK = "after the peak: "


class Stop(str):
    """A stop reason: its message (this string), `why` (a Why), `after_peak` (the peak had been confirmed)
    and `detail` (a control's own words, e.g. why a peak is late)."""

    def __new__(cls, why, message, after_peak=False, detail=""):
        self = super().__new__(cls, message)
        self.why, self.after_peak, self.detail = why, bool(after_peak), detail
        return self

    def __reduce__(self):
        return (Stop, (self.why, str(self), self.after_peak, self.detail))

    @property
    def no_peak(self):
        """The run ended without a confirmed peak (its largest load is a lower bound, not a strength)."""
        return self.why in NO_PEAK and not self.after_peak


def load_drop(fraction):
    return Stop(Why.LOAD_DROP, f"load below {fraction:g} x peak", True)


def post_peak_strain(multiple):
    return Stop(Why.POST_PEAK_STRAIN, f"strain {multiple:g} x the strain at the peak", True)


def strain_limit(limit, after_peak):
    return Stop(Why.STRAIN_LIMIT, AFTER_PEAK * bool(after_peak) + f"strain limit {limit:g}", after_peak)


def step_budget(steps, after_peak):
    return Stop(Why.STEP_BUDGET, AFTER_PEAK * bool(after_peak) + f"step budget {steps}", after_peak)


NON_FINITE = Stop(Why.NON_FINITE, "non-finite load")
FAST_PEAK = Stop(Why.FAST_PEAK, "peak of the fast pass", True)
PROBE_SETTLED = Stop(Why.PROBE_SETTLED, "probe settled")


def late_peak(why):
    return Stop(Why.LATE_PEAK, "late peak: " + why, True, why)


def hold_ended(outcome):
    return Stop(Why.HOLD_ENDED, f"hold {outcome}", False, outcome)


def as_json(stop):
    """The JSON entries of a stop: stop (the message), stop_reason (Why's value), stop_after_peak."""
    if isinstance(stop, Stop):
        return {"stop": str(stop), "stop_reason": stop.why.value, "stop_after_peak": stop.after_peak}
    return {"stop": str(stop), "stop_reason": None, "stop_after_peak": None}


#: the messages' beginnings of the NO_PEAK stops, for results written before `stop_reason` existed
_OLD_NO_PEAK = ("step budget", "strain limit", "non-finite load")


def no_peak_in(run):
    """A lab test's JSON dict (or one of its `runs`) ended without a confirmed peak: by its stop_reason and
    stop_after_peak, or, in results that predate them, by the words its stop begins with."""
    reason = run.get("stop_reason")
    if reason is not None:
        return reason in {w.value for w in NO_PEAK} and not run.get("stop_after_peak")
    return str(run.get("stop", "")).startswith(_OLD_NO_PEAK)
