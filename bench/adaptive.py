# SPDX-License-Identifier: GPL-2.0-or-later
"""Adaptive against constant loading: steps and answers over seeds, models, laws and tests.

    yade -n -x bench/adaptive.py [seeds=1,2,3] [models=flexible,rigid] [laws=brittle,bilinear]
        [tests=uniaxial,tension,brazilian,biaxial] [workers=2] [work=runs/bench-adaptive] [report=FILE.md]
    /usr/bin/python3 bench/adaptive.py report [work=runs/bench-adaptive] [report=FILE.md]

Every case (seed, model, law, test) runs three times on the reduced specimens (40 x 80 mm, disc
D 40 mm; the biaxial test at 30 MPa): at the default constant rate, at half of it (the quasi-static
reference) and with control='adaptive' (its default settings).  The jobs run seed by seed through
vgcm.jobs (journal in work/: a stopped run resumes without repeating a finished job); then the
report compares, per case, the steps against the default rate and the strength, E and nu against
the reference (the targets: steps <= 1/3 of the default's, strength within 1 %, E and nu within
0.5 %), and the uniaxial nu of the constant runs over two ranges of the load (MODULUS_RANGES).
Compare steps and CPU seconds, not wall seconds, when other jobs share the machine."""

import json
import os
import sys

# the bench folder: yade -x runs this file as __main__ with __file__ = the yade launcher's
BENCH = os.path.dirname(os.path.abspath(sys.argv[0] if __name__ == "__main__" else __file__))
ROOT = os.path.dirname(BENCH)
sys.path.insert(0, BENCH)
from common import parse_args  # noqa: E402

try:  # under python3 (the report): the package from the source tree
    import vgcm  # noqa: F401
except ImportError:
    sys.path.insert(0, os.path.join(ROOT, "py"))
from vgcm.loading import BRAZILIAN_RATE, RATE  # noqa: E402   the reference runs at half of them
from vgcm.results import STRENGTH_KEY, read_curves  # noqa: E402

CONFINEMENT = 30e6
SPECIMEN = {"rect": {"width": 0.04, "height": 0.08}, "disc": {"diameter": 0.04}}
CONTROLS = ("constant", "reference", "adaptive")
#: the issue's targets: steps vs the default rate, |strength|, |E| and |nu| vs the reference
TARGET_STEPS, TARGET_STRENGTH, TARGET_MODULI = 1 / 3, 0.01, 0.005
#: the uniaxial nu over the lab tests' modulus_range and over a range below the onset of dilatancy
MODULUS_RANGES = ((0.05, 0.25), (0.02, 0.10))


#: what each list argument may hold
CHOICES = {
    "models": ("flexible", "rigid", "pcm-flexible", "pcm-rigid"),
    "laws": ("brittle", "bilinear"),
    "tests": ("uniaxial", "tension", "brazilian", "biaxial"),
}


def _args(argv):
    a = parse_args(
        argv,
        dict(
            seeds="1,2,3",
            models="flexible,rigid",
            laws="brittle,bilinear",
            tests="uniaxial,tension,brazilian,biaxial",
            workers=2,
            work="runs/bench-adaptive",
            report="",
        ),
        "bench/adaptive.py",
    )
    for k, allowed in CHOICES.items():
        bad = [v for v in a[k].split(",") if v not in allowed]
        if bad:
            raise SystemExit(
                f"bench/adaptive.py: {k} must be a comma-separated list of {', '.join(allowed)}; got {bad}"
            )
    if not all(v.strip().isdigit() and int(v) >= 1 for v in a["seeds"].split(",")):
        raise SystemExit(
            f"bench/adaptive.py: seeds must be a comma-separated list of integers >= 1, got {a['seeds']!r}"
        )
    if a["workers"] < 1:
        raise SystemExit(f"bench/adaptive.py: workers must be >= 1, got {a['workers']}")
    return a


def cases(a):
    """(seed, model, law, test), seed by seed (a run stopped early has every case of its first seeds);
    the longest tests first within a seed."""
    order = [t for t in ("biaxial", "uniaxial", "brazilian", "tension") if t in a["tests"].split(",")]
    return [
        (int(s), m, law, t)
        for s in a["seeds"].split(",")
        for t in order
        for m in a["models"].split(",")
        for law in a["laws"].split(",")
    ]


def case_jobs(case, work):
    """The three jobs of a case: {control: vgcm.jobs.Job}."""
    from vgcm.jobs import Job

    seed, model, law, test = case
    base = dict(
        SPECIMEN["disc" if test == "brazilian" else "rect"], model=model, law=law, plots=False, vtk=False, progress=0
    )
    if test == "biaxial":
        base["confinement"] = CONFINEMENT
    rate = BRAZILIAN_RATE if test == "brazilian" else RATE
    extra = {"constant": {}, "reference": {"rate": rate / 2}, "adaptive": {"control": "adaptive"}}
    return {
        c: Job(test, dict(base, **extra[c]), seed, out=os.path.join(work, f"s{seed}", f"{model}-{law}", f"{test}-{c}"))
        for c in CONTROLS
    }


def run(a):
    from vgcm import executors, jobs

    todo = [j for case in cases(a) for j in case_jobs(case, a["work"]).values()]
    settings = jobs.Settings(ROOT)
    with executors.from_settings({"workers": a["workers"]}) as ex:
        recs = jobs.run_jobs(todo, os.path.join(ROOT, a["work"]), ex, settings)
    return [r for r in recs if r["status"] != "ok"]


def _load(job):
    path = os.path.join(ROOT, job.out, job.test + ".json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def _dev(x, ref):
    return (x - ref) / ref if x is not None and ref not in (None, 0) else None


def _pct(x, sign="+"):
    return "–" if x is None else f"{100 * x:{sign}.2f} %"


def rows(a):
    """One dict per case whose three runs are finished."""
    out = []
    for case in cases(a):
        r = {c: _load(j) for c, j in case_jobs(case, a["work"]).items()}
        if any(v is None for v in r.values()):
            continue
        seed, model, law, test = case
        k = STRENGTH_KEY[test]
        row = dict(
            seed=seed,
            model=model,
            law=law,
            test=test,
            steps={c: r[c]["steps"] for c in CONTROLS},
            cpu={c: r[c]["cpu_time_s"] for c in CONTROLS},
            strength={c: r[c][k] for c in CONTROLS},
            E={c: r[c].get("E") for c in CONTROLS},
            nu={c: r[c].get("nu") for c in CONTROLS},
            fallbacks=len((r["adaptive"].get("control") or {}).get("fallbacks", [])),
        )
        row["steps_ratio"] = row["steps"]["adaptive"] / row["steps"]["constant"]
        for q in ("strength", "E", "nu"):
            row[q + "_dev"] = {c: _dev(row[q][c], row[q]["reference"]) for c in ("constant", "adaptive")}
        row["accurate"] = abs(row["strength_dev"]["adaptive"]) <= TARGET_STRENGTH and all(
            row[q + "_dev"]["adaptive"] is None or abs(row[q + "_dev"]["adaptive"]) <= TARGET_MODULI
            for q in ("E", "nu")
        )
        row["cheap"] = row["steps_ratio"] <= TARGET_STEPS
        out.append(row)
    return out


def nu_ranges(a):
    """Table lines: the uniaxial nu of the constant runs over MODULUS_RANGES, the default rate against the
    reference (how rate-converged each range is) and the ranges against each other."""
    from vgcm import macro

    out = []
    for case in cases(a):
        js = case_jobs(case, a["work"])
        if case[3] != "uniaxial" or any(_load(js[c]) is None for c in ("constant", "reference")):
            continue
        curve = {c: read_curves(os.path.join(ROOT, js[c].out, "uniaxial.csv")) for c in ("constant", "reference")}
        nu = {
            (c, r): macro.elastic_moduli(curve[c]["eps_a"], curve[c]["load"], curve[c]["eps_l"], lo=r[0], hi=r[1])[1]
            for c in curve
            for r in MODULUS_RANGES
        }
        out.append(
            f"| {case[1]} | {case[2]} | {case[0]} | "
            + " | ".join(
                f"{nu['reference', r]:.4f} ({_pct(_dev(nu['constant', r], nu['reference', r]))})"
                for r in MODULUS_RANGES
            )
            + f" | {_pct(_dev(nu['reference', MODULUS_RANGES[1]], nu['reference', MODULUS_RANGES[0]]))} |"
        )
    if not out:
        return []
    head = " | ".join(
        f"ν over {100 * lo:g}–{100 * hi:g} % of the peak: reference (default vs it)" for lo, hi in MODULUS_RANGES
    )
    return [
        "",
        f"| model | law | seed | {head} | second range vs first (reference) |",
        "|---|---|---|---|---|---|",
    ] + out


def report(a):
    rs = rows(a)
    lines = [
        "| test | model | law | seed | steps: default / reference / adaptive | adaptive ÷ default | CPU ÷ default "
        "| strength vs ref: default, adaptive | E vs ref (adaptive) | ν vs ref (adaptive) | fallbacks |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rs:
        s, c = r["steps"], r["cpu"]
        lines.append(
            f"| {r['test']} | {r['model']} | {r['law']} | {r['seed']} | {s['constant']} / {s['reference']} / "
            f"{s['adaptive']} | {r['steps_ratio']:.2f} | {c['adaptive'] / c['constant']:.2f} | "
            f"{_pct(r['strength_dev']['constant'])}, {_pct(r['strength_dev']['adaptive'])} | "
            f"{_pct(r['E_dev']['adaptive'])} | {_pct(r['nu_dev']['adaptive'])} | {r['fallbacks']} |"
        )
    lines += [
        "",
        "| test | cases | adaptive ÷ default steps: mean (range) | max abs strength vs ref: default, adaptive "
        "| max abs E vs ref | max abs ν vs ref | cases within 1 % / 0.5 % | cases within 1/3 of the steps |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for test in ("uniaxial", "tension", "brazilian", "biaxial"):
        g = [r for r in rs if r["test"] == test]
        if not g:
            continue
        ratio = [r["steps_ratio"] for r in g]
        mx = lambda q, c="adaptive", g=g: max(
            (abs(r[q + "_dev"][c]) for r in g if r[q + "_dev"][c] is not None), default=None
        )
        lines.append(
            f"| {test} | {len(g)} | {sum(ratio) / len(ratio):.2f} ({min(ratio):.2f}–{max(ratio):.2f}) | "
            f"{_pct(mx('strength', 'constant'), '')}, {_pct(mx('strength'), '')} | {_pct(mx('E'), '')} | {_pct(mx('nu'), '')} | "
            f"{sum(r['accurate'] for r in g)} of {len(g)} | {sum(r['cheap'] for r in g)} of {len(g)} |"
        )
    steps = {c: sum(r["steps"][c] for r in rs) for c in CONTROLS}
    cpu = {c: sum(r["cpu"][c] for r in rs) for c in CONTROLS}
    if rs:
        lines += [
            "",
            f"All {len(rs)} cases: steps default {steps['constant']}, reference {steps['reference']}, adaptive "
            f"{steps['adaptive']} ({steps['adaptive'] / steps['constant']:.2f} of the default's); CPU seconds "
            f"{cpu['constant']:.0f} / {cpu['reference']:.0f} / {cpu['adaptive']:.0f}.",
        ]
    lines += nu_ranges(a)
    text = "\n".join(lines) + "\n"
    if a["report"]:
        with open(a["report"], "w") as f:
            f.write(text)
    return text


if __name__ == "__main__":
    argv = sys.argv[1:]
    only_report = bool(argv) and argv[0] == "report"
    a = _args(argv[1:] if only_report else argv)
    failed = [] if only_report else run(a)
    print(report(a))
    for r in failed:
        print(f"FAILED {r['test']} {r['out']}: {r['message']}")
    sys.exit(1 if failed else 0)
