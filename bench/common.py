# SPDX-License-Identifier: GPL-2.0-or-later
"""Shared bits of the bench scripts (run as yade -n -x bench/NAME.py key=value ...)."""


def parse_args(argv, defaults, script):
    """key=value arguments over `defaults` (each converted to its default's type); unknown keys are refused."""
    out = dict(defaults)
    for a in argv:
        k, _, v = a.partition("=")
        if k not in out:
            raise SystemExit(f"{script}: unknown parameter {k!r}; known: {sorted(out)}")
        out[k] = type(out[k])(v)
    return out


def write_json(path, data):
    """Write the results to `path` (nothing if the path is empty)."""
    if path:
        import json

        with open(path, "w") as f:
            json.dump(data, f, indent=1)
