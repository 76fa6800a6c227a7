#!/usr/bin/python3
# SPDX-License-Identifier: GPL-2.0-or-later
"""A stand-in for build/bin/yade with the same interface, for tests of vgcm.jobs, vgcm.executors
and vgcm.calibrate: `fake_yade.py [-j N] [--threads=N] [--nice=N] [-n] -x scripts/<test>.py
key=value ... OUT=dir` (or yade-batch's YADE_BATCH=table:line) writes OUT/<test>.json with
macro-properties that are smooth analytic functions of the material keywords (`response`),
in milliseconds.

Environment (each optional):
    FAKE_YADE_LOG      append one line per run: the test and its arguments
    FAKE_YADE_FAIL     a Python expression of the parameters: when true, exit 1 with a ValueError
    FAKE_YADE_NOPEAK   the same, but write a JSON whose run ended on the step budget (no peak)
    FAKE_YADE_SLEEP    seconds to sleep before writing (timeouts)"""

import ast
import json
import math
import os
import sys
import time

#: the inputs the responses depend on, and their values where the parameters do not say
DEFAULTS = dict(kn=2.1156e13, eta=0.285, mu=0.5, sigma_t=11.5e6, tau=33.25e6, gfn=66.1, gfs=2078.7, seed=1)


def response(p):
    """Macro-properties of the stand-in: E, nu, strengths, c, phi, m_HB [SI; phi in degrees].
    The seed scales each by < 1 % (the packing's scatter); seed 1 is the reference."""
    q = dict(DEFAULTS, **{k: v for k, v in p.items() if v is not None})
    kn, eta, mu, st, tau, gfn = q["kn"], q["eta"], q["mu"], q["sigma_t"], q["tau"], q["gfn"]
    s = q["seed"]
    # the packing's scatter (seed 1: none) and a rough response (0.3 %: crack paths change with the parameters)
    rough = 0.003 * math.sin(40 * mu + 3e-6 * st + 2e-7 * tau + 30 * eta + 0.05 * gfn)
    noise = lambda i: 1 + 0.008 * math.sin(1.7 * s * (i + 1) + i) - 0.008 * math.sin(1.7 * (i + 1) + i) + rough
    E = 25e9 * (kn / 2e13) ** 0.8 * (1 + 0.6 * (eta - 0.3)) * (1 - 0.15 * math.tanh(st / tau - 0.3)) * noise(0)
    nu = (0.25 - 0.35 * (eta - 0.3) + 0.04 * math.tanh(4 * (mu - 0.5))) * noise(1)
    sc = (
        3.0
        * tau
        * (1 + 0.8 * mu)
        * (st / 12e6) ** 0.3
        * (gfn / 100) ** 0.05
        * (1 + 0.1 * math.tanh(4 * (eta - 0.3)))
        * noise(2)
    )
    std = 0.6 * st * (gfn / 100) ** 0.12 * noise(3)
    sti = 0.75 * st * (gfn / 100) ** 0.18 * (1 + 0.1 * mu) * noise(4)
    c = 0.45 * tau * (st / 12e6) ** 0.2 * noise(5)
    phi = (30 + 40 * mu / (1 + mu)) * noise(6)
    m_hb = 8 + 10 * mu * (tau / st) / 3
    return dict(
        E=E, nu=nu, sigma_c=sc, tensile_strength_direct=std, tensile_strength_indirect=sti, c=c, phi_deg=phi, hb_m=m_hb
    )


def _args(argv):
    script, kv, i = None, {}, 0
    while i < len(argv):
        a = argv[i]
        if a in ("-j", "--threads", "--nice"):
            i += 1
        elif a == "-x":
            script, i = argv[i + 1], i + 1
        elif "=" in a and not a.startswith("-"):
            k, _, v = a.partition("=")
            kv[k] = v
        i += 1
    batch = os.environ.get("YADE_BATCH")
    if batch:  # yade-batch: the table's line
        table, line = batch.rsplit(":", 1)
        rows = [l.split("#")[0].split() for l in open(table)]
        head, vals = rows[0], rows[int(line) - 1]
        kv.update({k.lstrip("!"): v for k, v in zip(head, vals) if k != "!SCRIPT"})
    return script, {k: _literal(v) for k, v in kv.items()}


def _literal(v):
    try:
        return ast.literal_eval(v)
    except (ValueError, SyntaxError):
        return v


def main(argv):
    script, p = _args(argv)
    test = os.path.splitext(os.path.basename(script))[0]
    if os.environ.get("FAKE_YADE_LOG"):
        with open(os.environ["FAKE_YADE_LOG"], "a") as f:
            f.write(f"{test} {' '.join(sorted(f'{k}={v!r}' for k, v in p.items() if k != 'OUT'))}\n")
    env = {k: v for k, v in p.items() if isinstance(v, (int, float, str))}
    if os.environ.get("FAKE_YADE_SLEEP"):
        time.sleep(float(os.environ["FAKE_YADE_SLEEP"]))
    if os.environ.get("FAKE_YADE_FAIL") and eval(os.environ["FAKE_YADE_FAIL"], {}, dict(DEFAULTS, **env)):
        print("Traceback (most recent call last):\nValueError: injected failure (FAKE_YADE_FAIL)")
        return 1
    r = response(p)
    nopeak = os.environ.get("FAKE_YADE_NOPEAK") and eval(os.environ["FAKE_YADE_NOPEAK"], {}, dict(DEFAULTS, **env))
    data = {
        "test": test,
        "stop": "step budget 100" if nopeak else "load below 0.8 x peak",
        "steps": 1234,
        "cracks": {"tensile": 3, "shear": 1},
        "params": p,
        "wall_time_s": 0.01,
    }
    if test in ("uniaxial", "envelope"):
        data.update(E=r["E"], nu=r["nu"], peak_stress=r["sigma_c"])
    if test == "envelope":
        data.update(sigma_c=r["sigma_c"], c=r["c"], phi_deg=r["phi_deg"], hb_m=r["hb_m"])
    if test == "tension":
        data.update(tensile_strength_direct=r["tensile_strength_direct"], peak_stress=r["tensile_strength_direct"])
    if test == "brazilian":
        data.update(
            tensile_strength_indirect=r["tensile_strength_indirect"], peak_stress=r["tensile_strength_indirect"]
        )
    out = p.get("OUT", "out")
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, test + ".json"), "w") as f:
        json.dump(data, f)
    print("Yade: normal exit.")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
