# SPDX-License-Identifier: GPL-2.0-or-later
"""Shared bits of the bench scripts (run as yade -n -x bench/NAME.py key=value ...)."""

from vgcm.parameters import literal, parse


def parse_args(argv, defaults, script):
    """key=value arguments over `defaults` (vgcm.parameters.parse; each value converted to its default's type:
    a text stays a text, "1,2" included); unknown keys are refused."""
    try:
        given = parse(argv, defaults, aliases={}, literals=False)
    except ValueError as e:
        raise SystemExit(f"{script}: {e}") from None
    out = dict(defaults)
    for k, v in given.items():
        kind = type(defaults[k])
        if kind is bool:
            v = literal(v)
            if not isinstance(v, bool):
                raise SystemExit(f"{script}: {k} must be True or False, got {v!r}")
            out[k] = v
        else:
            out[k] = kind(v)
    return out


def write_json(path, data):
    """Write the results to `path` (nothing if the path is empty)."""
    if path:
        import json

        with open(path, "w") as f:
            json.dump(data, f, indent=1)
