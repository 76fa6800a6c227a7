# SPDX-License-Identifier: GPL-2.0-or-later
"""A loading control judged on the converged reference (docs/studies/reference.md, bench/reference/): the
campaign table of a candidate on the reference cases, and the verdict of its finished runs.

    python3 bench/candidate.py table NAME [seeds=1,2,3] [tests=uniaxial,tension,brazilian,biaxial] key=value ...
                # -> scripts/tables/candidate-NAME.txt (the unconfined cases x the candidate's settings) and
                #    scripts/tables/candidate-NAME-biaxial.txt (the biaxial ones: their scripts take confinement)
    python3 bench/candidate.py judge WORK [WORK2 ...]       # the markdown verdict of the runs in WORK

Targets (per case): the strength within 1 % + the bracket's half-width of the bracket, E within 1 % and nu
within 2 % of the reference's elastic moduli (the base run's regression over ELASTIC of the peak load); per
test, the steps summed over its cases <= 0.5 x the constant default's on the same cases.  The biaxial cases
are seed 1 at 10 and 30 MPa (the reference's slice (c)).  Standard library and numpy only."""

import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import reference as ref  # noqa: E402

#: the range of the peak load over which the reference's elastic moduli are the base run's regression
ELASTIC = (0.02, 0.10)
#: the targets: strength within STRENGTH_TOL + the bracket's half-width; E and nu within these
STRENGTH_TOL, E_TOL, NU_TOL, STEPS_TOL = 0.01, 0.01, 0.02, 0.5
SCRIPT = {t: f"scripts/{t}.py" for t in ("uniaxial", "tension", "brazilian", "biaxial")}
MODELS, LAWS = ("flexible", "rigid"), ("brittle", "bilinear")
CONFINEMENTS = (10e6, 30e6)


def cases(seeds, tests):
    """(test, model, law, seed, confinement) of the reference that a candidate runs."""
    out = []
    for test in tests:
        for seed in seeds if test != "biaxial" else (1,):
            for p in CONFINEMENTS if test == "biaxial" else (0.0,):
                out += [(test, m, law, seed, p) for m in MODELS for law in LAWS]
    return out


def table(name, seeds, tests, settings, confined=False):
    """The campaign table of the candidate on the unconfined cases of `tests` (confined: the biaxial ones)."""
    keys = sorted(settings)
    head = ["!SCRIPT", "model", "law", "seed"] + (["confinement"] if confined else []) + ["vtk", "plots"]
    head += keys + ["OUT"]
    rows = [head]
    for test, model, law, seed, p in cases(seeds, tests):
        if (test == "biaxial") != confined:
            continue
        case = ref.case_name(test, model, law, seed, p, settings.get("platen_law", "frictional"))
        out = f"runs/candidate-{name}/{case}"
        conf = [repr(p)] if confined else []
        rows.append(
            [SCRIPT[test], repr(model), repr(law), str(seed)]
            + conf
            + ["False", "False"]
            + [repr(settings[k]) for k in keys]
            + [repr(out)]
        )
    width = [max(len(r[i]) for r in rows) for i in range(len(head))]
    text = [
        f"# Candidate loading control {name!r} on the reference cases (bench/candidate.py; docs/studies/reference.md)",
        f"#   python3 bench/candidate.py table {name} seeds={','.join(map(str, seeds))} tests={','.join(tests)} "
        + " ".join(f"{k}={settings[k]!r}" for k in keys),
        f"#   VGCM_YADE=../yade ../yade -n -x scripts/campaign.py scripts/tables/candidate-{name}"
        + ("-biaxial" if confined else "")
        + ".txt executor=local "
        f"workers=1 work=runs/candidate-{name}",
        f"#   python3 bench/candidate.py judge runs/candidate-{name}",
    ]
    text += ["  ".join(c.ljust(w) for c, w in zip(r, width)).rstrip() for r in rows]
    return "\n".join(text) + "\n"


def _result(folder, test):
    path = os.path.join(folder, f"{test}.json")
    if not os.path.exists(path):
        return None
    with open(path) as f:
        return json.load(f)


def elastic_reference(case):
    """(E, nu) of the reference case: its base run's regression over ELASTIC, or None."""
    base = case.get("base") or {}
    if case["test"] not in ("uniaxial", "tension", "biaxial") or not base.get("curves"):
        return None
    return ref._fit(base["curves"], *ELASTIC, -1.0 if case["test"] == "tension" else 1.0)


def verdicts(works):
    """One dict per finished run of the works: case, steps, default steps, strength, error vs the bracket,
    its tolerance, E and nu errors, ok."""
    known = {c["case"]: c for c in ref.load_cases()}
    out = []
    for work in works:
        for folder in sorted(os.listdir(work)):
            case = known.get(folder)
            if case is None:
                continue
            r = _result(os.path.join(work, folder), case["test"])
            if r is None:
                continue
            name = ref.case_of(r, folder)  # the parameters name the case (a Brazilian run's platen law)
            case = known.get(name)
            if case is None or not case.get("bracket"):  # not (yet) bracketed
                continue
            lo, hi = ref.interval(case["bracket"])
            default = next(
                (x for x in case["runs"] if x["control"] == "constant" and x.get("rate_label") in ("1/64", "1/256")),
                None,
            )
            strength = r.get(ref.STRENGTH[case["test"]][0])
            err = ref.error_vs(strength, lo, hi) if not r.get("not_a_strength") else None
            tol = STRENGTH_TOL + 0.5 * (hi - lo) / hi
            el = elastic_reference(case)
            e_err = nu_err = None
            if el and r.get("E"):
                e_err, nu_err = r["E"] / el[0] - 1.0, r["nu"] / el[1] - 1.0
            ok = err is not None and abs(err) <= tol
            ok = ok and (e_err is None or abs(e_err) <= E_TOL) and (nu_err is None or abs(nu_err) <= NU_TOL)
            out.append(
                dict(
                    case=name,
                    test=case["test"],
                    seed=case["seed"],
                    default_error=default.get("error_vs_bracket") if default else None,
                    steps=r["steps"],
                    default_steps=default["steps"] if default else None,
                    strength=strength,
                    bracket=(lo, hi),
                    error=err,
                    tolerance=tol,
                    E=e_err,
                    nu=nu_err,
                    ok=ok,
                    qs=(r.get("quasi_static") or {}).get("method", ""),
                    fallbacks=len(((r.get("control") or {}).get("fallbacks")) or []),
                )
            )
    return out


def judge(works):
    rows = verdicts(works)
    pct = lambda v: f"{100 * v:+.2f} %" if v is not None else "–"
    lines = [
        "| case | steps (÷ default) | strength [MPa] | bracket [MPa] | error (tolerance) | E | ν | fallbacks | ok |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for v in rows:
        ratio = f"{v['steps'] / v['default_steps']:.2f}" if v["default_steps"] else "–"
        lines.append(
            f"| {v['case']} | {v['steps']} ({ratio}) | {v['strength'] / 1e6:.2f} | "
            f"{v['bracket'][0] / 1e6:.2f}–{v['bracket'][1] / 1e6:.2f} | {pct(v['error'])} (±{100 * v['tolerance']:.2f} %) | "
            f"{pct(v['E'])} | {pct(v['nu'])} | {v['fallbacks']} | {'yes' if v['ok'] else 'NO'} |"
        )
    lines += [
        "",
        "| test | seeds | cases | within targets | steps ÷ default (summed) | strength error: candidate | "
        "constant default |",
        "|---|---|---|---|---|---|---|",
    ]
    span = lambda xs: f"{pct(min(xs))} to {pct(max(xs))}" if xs else "–"
    for test in sorted({v["test"] for v in rows}):
        for label, pick in (("1–3", lambda v: v["seed"] <= 3), ("4", lambda v: v["seed"] > 3)):
            vs = [v for v in rows if v["test"] == test and pick(v)]
            if not vs:
                continue
            paired = [v for v in vs if v["default_steps"]]
            ratio = sum(v["steps"] for v in paired) / sum(v["default_steps"] for v in paired) if paired else None
            errs = [v["error"] for v in vs if v["error"] is not None]
            dflt = [v["default_error"] for v in vs if v["default_error"] is not None]
            lines.append(
                f"| {test} | {label} | {len(vs)} | {sum(v['ok'] for v in vs)} | "
                + (f"{ratio:.2f}" if ratio is not None else "–")
                + f" | {span(errs)} | {span(dflt)} |"
            )
    return "\n".join(lines)


def main(argv):
    if not argv or argv[0] not in ("table", "judge"):
        sys.exit(__doc__)
    if argv[0] == "judge":
        print(judge(argv[1:]))
        return
    name, rest = argv[1], dict(a.split("=", 1) for a in argv[2:])
    seeds = tuple(int(s) for s in rest.pop("seeds", "1,2,3").split(","))
    tests = tuple(rest.pop("tests", "uniaxial,tension,brazilian,biaxial").split(","))
    settings = {k: ref._literal(v) for k, v in rest.items()}
    for confined in (False, True):
        if confined != ("biaxial" in tests) and (confined or tests == ("biaxial",)):
            continue
        suffix = "-biaxial" if confined else ""
        path = os.path.join(os.path.dirname(HERE), "scripts", "tables", f"candidate-{name}{suffix}.txt")
        with open(path, "w") as f:
            f.write(table(name, seeds, tests, settings, confined))
        print(path)


if __name__ == "__main__":
    main(sys.argv[1:])
