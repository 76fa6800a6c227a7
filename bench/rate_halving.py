# SPDX-License-Identifier: GPL-2.0-or-later
"""Halving the constant rate, judged against the converged reference (docs/studies/reference.md, "Halving the
rate"): for every case of bench/reference/ with constant-rate strengths at two rates a factor 2 apart, both
strengths, the change on halving and each one's error against the case's bracket.  From the committed cases
only: no runs.

    python3 bench/rate_halving.py [FOLDER]      # the markdown tables (FOLDER: bench/reference)

The constant-rate strengths of a case are its runs of control 'constant' that ended ok and the base run of its
bracket (the same test at a constant rate to its stop rules, with snapshots for the holds).  The base run's
peak bounds the bracket from above, so its error is >= 0, and 0 where its peak is the bracket's upper end."""

import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import reference  # noqa: E402

#: the tests in the tables' order; direct tension has no pair (its constant run is at 1/64, its base at 1/512)
TESTS = ("uniaxial", "brazilian", "biaxial", "tension")


def strengths(case):
    """{rate: (strength, 'base' or 'constant')} of the case's constant-rate runs (the first run of a rate)."""
    out = {}
    base = case.get("base") or {}
    if base.get("status", "ok") == "ok" and base.get("strength") is not None and base.get("rate"):
        out[float(base["rate"])] = (base["strength"], "base")
    for r in case.get("runs", []):
        if r.get("status") == "ok" and r.get("control") == "constant" and r.get("strength") is not None:
            out.setdefault(float(r["rate"]), (r["strength"], "constant"))
    return out


def halvings(case):
    """One dict per pair of the case's constant rates a factor 2 apart, faster first: fast, slow (rates), s_fast,
    s_slow (strengths), change (s_slow / s_fast - 1), e_fast, e_slow (errors against the bracket, reference.error_vs),
    slow_run ('base' or 'constant') and at_upper (the slower strength is the bracket's upper end)."""
    b = case.get("bracket")
    if not b or b.get("lower") is None:
        return []
    lo, hi = reference.interval(b)
    s = strengths(case)
    rates = sorted(s, reverse=True)
    out = []
    for fast, slow in zip(rates, rates[1:]):
        if abs(fast / slow - 2.0) > 1e-9:
            continue
        (sf, _), (ss, run) = s[fast], s[slow]
        out.append(
            dict(
                fast=fast,
                slow=slow,
                s_fast=sf,
                s_slow=ss,
                change=ss / sf - 1.0,
                e_fast=reference.error_vs(sf, lo, hi),
                e_slow=reference.error_vs(ss, lo, hi),
                slow_run=run,
                at_upper=ss == hi,
            )
        )
    return out


def _order(case):
    return (TESTS.index(case["test"]) if case["test"] in TESTS else len(TESTS), case["case"])


def rows(cases):
    """[(case, halving dict)] of every case, in TESTS order."""
    return [(c, h) for c in sorted(cases, key=_order) for h in halvings(c)]


def _label(rate):
    return reference._rate_label(rate, None)


def _pct(v):
    return f"{100 * v:+.2f} %"


def table(cases):
    """The markdown table: a row per case and halving."""
    lines = [
        "| case | rates | strength [MPa] | change | error vs bracket | bracket [MPa] | slower run |",
        "|---|---|---|---|---|---|---|",
    ]
    for c, h in rows(cases):
        lo, hi = reference.interval(c["bracket"])
        slower = "base, its peak the upper end" if h["at_upper"] else h["slow_run"]
        lines.append(
            f"| {c['case']} | {_label(h['fast'])} → {_label(h['slow'])} | "
            f"{h['s_fast'] / 1e6:.2f} → {h['s_slow'] / 1e6:.2f} | {_pct(h['change'])} | "
            f"{_pct(h['e_fast'])} → {_pct(h['e_slow'])} | {lo / 1e6:.2f}–{hi / 1e6:.2f} | {slower} |"
        )
    return "\n".join(lines)


def summary(cases):
    """The markdown table per test and pair of rates: the cases (and of them those whose slower strength is the
    bracket's upper end), the ranges of the change on halving and of the errors at both rates."""
    groups = {}
    for c, h in rows(cases):
        groups.setdefault((c["test"], h["fast"], h["slow"]), []).append(h)
    span = lambda v: f"{_pct(min(v))} to {_pct(max(v))}"
    lines = [
        "| test | rates | cases | slower run at the upper end | change on halving | "
        "error at the faster rate | error at the slower rate |",
        "|---|---|---|---|---|---|---|",
    ]
    for (test, fast, slow), hs in groups.items():
        lines.append(
            f"| {test} | {_label(fast)} → {_label(slow)} | {len(hs)} | {sum(h['at_upper'] for h in hs)} | "
            f"{span([h['change'] for h in hs])} | "
            f"{span([h['e_fast'] for h in hs])} | {span([h['e_slow'] for h in hs])} |"
        )
    return "\n".join(lines)


def main(argv):
    cases = reference.load_cases(argv[0]) if argv else reference.load_cases()
    print(summary(cases))
    print()
    print(table(cases))


if __name__ == "__main__":
    main(sys.argv[1:])
