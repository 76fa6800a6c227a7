# SPDX-License-Identifier: GPL-2.0-or-later
"""The allowed ranges of parameters (vgcm.parameters): a `Rule` is a text for messages and docs, a test and
a conversion; `real`, `integer`, `choice`, BOOL and TEXT make the common ones.  Standard library only."""

import math
import numbers
from dataclasses import dataclass
from typing import Any, Callable


@dataclass(frozen=True)
class Rule:
    """An allowed range: `text` for messages and docs, `ok(value)`, `convert(value)` once accepted."""

    text: str
    ok: Callable[[Any], bool]
    convert: Callable[[Any], Any] = lambda v: v

    def __call__(self, name, value):
        if not self.ok(value):
            raise ValueError(f"{name} must be {self.text}, got {value!r}")
        return self.convert(value)


def _is_real(v):
    return isinstance(v, numbers.Real) and not isinstance(v, bool) and math.isfinite(v)


def _bound_text(lo, hi, lo_open, hi_open):
    if hi is None:
        return f"{'>' if lo_open else '>='} {lo:g}"
    if lo is None:
        return f"{'<' if hi_open else '<='} {hi:g}"
    return f"in {'(' if lo_open else '['}{lo:g}, {hi:g}{')' if hi_open else ']'}"


def real(lo=None, hi=None, lo_open=False, hi_open=False, unit="", none=None):
    """A finite number in a range; `none`: None is allowed too and means this (text)."""

    def inside(v):
        return (
            _is_real(v)
            and (lo is None or (v > lo if lo_open else v >= lo))
            and (hi is None or (v < hi if hi_open else v <= hi))
        )

    text = "a number" if lo is None and hi is None else _bound_text(lo, hi, lo_open, hi_open)
    text += f" [{unit}]" if unit else ""
    if none is not None:
        return Rule(f"None ({none}) or {text}", lambda v: v is None or inside(v))
    return Rule(text, inside)


def integer(lo=None, hi=None, unit=""):
    """An integer (not a bool) in [lo, hi]."""

    def inside(v):  # 1e6 is an integer too
        whole = isinstance(v, numbers.Integral) or (_is_real(v) and float(v).is_integer())
        return whole and not isinstance(v, bool) and (lo is None or v >= lo) and (hi is None or v <= hi)

    text = f"{_bound_text(lo, hi, False, False)} (an integer)" if lo is not None or hi is not None else "an integer"
    return Rule((f"{text} [{unit}]" if unit else text), inside, int)


def choice(*values):
    """One of `values`."""
    return Rule("one of " + ", ".join(map(repr, values)), lambda v: any(v == c and type(v) is type(c) for c in values))


BOOL = Rule("True or False", lambda v: isinstance(v, bool))
TEXT = Rule("a string", lambda v: isinstance(v, str))


def fraction_pair_ok(v):
    return isinstance(v, (tuple, list)) and len(v) == 2 and all(_is_real(x) for x in v) and 0 <= v[0] < v[1] <= 1


def pressures_ok(v):
    return isinstance(v, (tuple, list)) and len(v) >= 2 and all(_is_real(x) and x >= 0 for x in v)


def fit_range_ok(v):
    return v is None or (
        isinstance(v, (tuple, list)) and len(v) == 2 and all(_is_real(x) for x in v) and 0 <= v[0] < v[1]
    )


def levels_ok(v):
    if _is_real(v):  # a single number is one level
        v = (v,)
    try:
        lv = tuple(float(e) for e in v)
    except (TypeError, ValueError):
        return False
    return all(math.isfinite(e) and e > 0 for e in lv) and list(lv) == sorted(lv)


def as_levels(v):
    return (float(v),) if _is_real(v) else tuple(float(e) for e in v)
