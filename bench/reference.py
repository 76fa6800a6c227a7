# SPDX-License-Identifier: GPL-2.0-or-later
"""The converged reference (docs/studies/reference.md): hold brackets of the quasi-static strength per case,
collected from a campaign's runs into bench/reference/<case>.json, and the table of them.

    python3 bench/reference.py collect runs/reference [version=DESCRIBE] [WORK2 [version=V2] ...]
                                                                          # -> bench/reference/*.json
    python3 bench/reference.py table                                      # the markdown table
    python3 bench/reference.py moduli                                     # E and nu over three load ranges
    python3 bench/reference.py rates                                      # E and nu at every rate run
    python3 bench/reference.py errors                                     # -> py/vgcm/reference_errors.json

A case is (test, model, law, seed[, confinement]).  Its file holds the bracket (lower, upper, width, why the
search ended, every hold), the base run (rate, steps, peak, E, nu and its curves down-sampled to <= 20 kB),
the constant default's run of the same case (strength, steps) and its error against the bracket, any
other constant-rate run of the case (e.g. 1/256), and the code version the runs came from.  A case bracketed
from several base runs keeps the consistent bracket of the slowest one and lists the others.  The bracket
is computed again from the holds by vgcm.brackets.bracket (the rule of this code), not read from the run."""

import csv
import json
import os
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "py"))
from vgcm import evidence  # noqa: E402  (standard library only)
from vgcm.brackets import bracket as _bracket  # noqa: E402

REFERENCE = os.path.join(ROOT, "bench", "reference")
#: the strength of each test in its JSON, and the load column of its CSV
STRENGTH = {
    "uniaxial": ("peak_stress", "load"),
    "biaxial": ("peak_stress", "load"),
    "tension": ("tensile_strength_direct", "load"),
    "brazilian": ("tensile_strength_indirect", "sigma_t"),
}
CURVE_COLUMNS = ("step", "eps_a", "eps_l", "load", "sigma_t", "P", "cracks_tensile", "cracks_shear")
MAX_ROWS = 250
SOURCE_RATE = 6.25e-7


def case_name(test, model, law, seed, confinement=0.0, platen_law="frictional"):
    """The case's name: test-model-law-s<seed>, -p<MPa>MPa for a confined test, -material-platens for a Brazilian
    test with platen_law 'material'."""
    name = f"{test}-{model}-{law}-s{seed}" + (f"-p{confinement / 1e6:g}MPa" if confinement else "")
    return name + ("-material-platens" if test == "brazilian" and platen_law == "material" else "")


def platen_law_of(test, params):
    """The platen law of a Brazilian run from its parameters ('frictional' before the option existed); None for
    the other tests."""
    return (params or {}).get("platen_law", "frictional") if test == "brazilian" else None


def case_of(data, fallback):
    """The name of the case a lab run's JSON belongs to, from its parameters; `fallback` when it has none."""
    p, test = data.get("params") or {}, data.get("test")
    if not test or not all(k in p for k in ("model", "law", "seed")):
        return fallback
    conf = float(p.get("confinement", 0.0)) if test == "biaxial" else 0.0
    return case_name(test, p["model"], p["law"], p["seed"], conf, platen_law_of(test, p))


def default_run(case):
    """The case's run by today's default control and settings (vgcm.parameters: the test's control, rate and the
    control's settings, evidence.CONTROL_SETTINGS), or None."""
    from vgcm import parameters

    test = case["test"]
    control = parameters.default("control", test)
    d = {k: parameters.default(k, test) for k in ("rate",) + evidence.CONTROL_SETTINGS.get(control, ())}
    mine = evidence.settings(control, d)
    for r in case["runs"]:
        if (
            r.get("status", "ok") == "ok"
            and r["control"] == control
            and float(r["rate"]) == d["rate"]
            and r.get("settings", {}) == mine
        ):
            return r
    return None


def error_vs(value, lower, upper):
    """The relative distance of value from the bracket [lower, upper]: 0 inside, > 0 above, < 0 below."""
    if lower is None or value is None:
        return None
    if value > upper:
        return (value - upper) / upper
    if value < lower:
        return (value - lower) / lower
    return 0.0


def downsample(path):
    """The CSV's CURVE_COLUMNS (those present) at <= MAX_ROWS rows, the peak row kept."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    cols = [c for c in CURVE_COLUMNS if c in rows[0]]
    every = max(1, -(-len(rows) // MAX_ROWS))
    key = "sigma_t" if "sigma_t" in rows[0] else "load"
    peak = max(range(len(rows)), key=lambda i: float(rows[i][key]))
    keep = sorted(set(range(0, len(rows), every)) | {peak, len(rows) - 1})
    whole = {"step", "cracks_tensile", "cracks_shear"}
    return {c: [int(float(rows[i][c])) if c in whole else float(rows[i][c]) for i in keep] for c in cols}


#: the pre-peak curve of a constant-rate run (E and nu under any definition): <= ELASTIC_ROWS rows, two thirds
#: of them up to ELASTIC_DENSE x the peak load (where the elastic ranges lie)
ELASTIC_ROWS, ELASTIC_DENSE = 150, 0.3


def elastic_part(path):
    """The CSV's step, eps_a, eps_l and load columns from the start to the peak row, down-sampled to
    <= ELASTIC_ROWS rows, denser below ELASTIC_DENSE x the peak load."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "eps_l" not in rows[0]:
        return {}
    load = [float(r["load"]) for r in rows]
    peak = max(range(len(rows)), key=lambda i: load[i])
    knee = next((i for i in range(peak + 1) if load[i] >= ELASTIC_DENSE * load[peak]), peak)
    dense, rest = 2 * ELASTIC_ROWS // 3, ELASTIC_ROWS // 3
    keep = set(range(0, knee + 1, max(1, -(-(knee + 1) // dense))))
    keep |= set(range(knee, peak + 1, max(1, -(-(peak + 1 - knee) // rest)))) | {peak}
    keep = sorted(keep)
    out = {c: [float(rows[i][c]) for i in keep] for c in ("eps_a", "eps_l", "load")}
    out["step"] = [int(float(rows[i]["step"])) for i in keep]
    return out


def _rate_label(rate, test):
    return f"1/{SOURCE_RATE / rate:g}"


def collect(works):
    """bench/reference/<case>.json from the jobs of the campaign folders `works` ([(folder, code version)]: their
    journals; a case run by several code versions names them all)."""
    records = {}
    for work, version in works:
        with open(os.path.join(work, "journal.jsonl")) as f:
            for line in f:
                try:
                    r = json.loads(line)
                except ValueError:
                    continue
                r["_version"] = version
                records[(work, r["key"])] = r
    cases = {}
    for r in records.values():
        p = {k: _literal(v) for k, v in r["params"].items()}
        test = r["test"]
        conf = float(p.get("confinement", 0.0)) if test == "biaxial" else 0.0
        result = os.path.join(r["out"], f"{test}.json")
        if test == "brazilian" and os.path.exists(result):  # the law the run had, whatever the table says
            with open(result) as f:
                p = dict(p, platen_law=platen_law_of(test, json.load(f).get("params")))
        platen = platen_law_of(test, p)
        name = case_name(test, p.get("model", "flexible"), p.get("law", "brittle"), r["seed"], conf, platen)
        c = cases.setdefault(
            name,
            {
                "_versions": set(),
                "case": name,
                "test": test,
                "model": p.get("model", "flexible"),
                "law": p.get("law", "brittle"),
                "seed": r["seed"],
                "confinement": conf,
                "runs": [],
            }
            | ({"platen_law": platen} if platen else {}),
        )
        c["_versions"].add(r["_version"])
        if r["status"] != "ok":
            c["runs"].append(
                {
                    "control": p.get("control", "constant"),
                    "rate": p.get("rate"),
                    "status": "failed",
                    "message": r["message"],
                }
            )
            continue
        data = json.load(open(os.path.join(r["out"], f"{test}.json")))
        key, col = STRENGTH[test]
        run = {
            "control": data["params"].get(
                "control", p.get("control", "constant")
            ),  # the run's own (a table may omit it)
            "rate": data["params"]["rate"],
            "rate_label": _rate_label(data["params"]["rate"], test),
            "status": "ok",
            "steps": data["steps"],
            "strength": data.get(key),
            "peak_strain": data.get("peak_strain"),
            "E": data.get("E"),
            "nu": data.get("nu"),
            "cracks": data.get("cracks"),
            "cpu_time_s": data.get("cpu_time_s"),
            "wall_time_s": data.get("wall_time_s"),
        }
        if run["control"] in evidence.CONTROL_SETTINGS:  # what a run checked against this one must share
            run["settings"] = evidence.settings(run["control"], data["params"])
        if run["control"] != "bracket" and test in ("uniaxial", "tension", "biaxial"):
            run["elastic"] = elastic_part(os.path.join(r["out"], f"{test}.csv"))
        if run["control"] == "bracket":
            ctl = data["control"]
            shift = data["peak_stress"] - data["peak_deviator"] if "peak_deviator" in data else 0.0  # biaxial: sigma_1
            b = ctl["bracket"]
            if ctl.get("base_peak"):  # the bracket of the holds by today's rule (vgcm.brackets.bracket)
                lo, hi, width, why = _bracket(ctl["holds"], ctl["base_peak"][0])
                b = {"lower": lo, "upper": hi, "width": width, "why": why}
            c.setdefault("_brackets", []).append(
                (
                    {
                        "lower": b["lower"] + shift if b["lower"] is not None else None,
                        "upper": b["upper"] + shift,
                        "width": b["width"],
                        "why": b["why"],
                        "end": ctl["end"],
                        "base_steps": ctl["base_steps"],
                        "hold_steps": ctl["hold_steps"],
                        "holds": ctl["holds"],
                        "load_shift": shift,
                        "base_peak": ctl["base_peak"][0] + shift if ctl.get("base_peak") else None,
                    },
                    dict(
                        run,
                        modulus_method=data.get("modulus_method"),
                        curves=downsample(os.path.join(r["out"], f"{test}.csv")),
                    ),
                )
            )
        else:
            c["runs"].append(run)
    os.makedirs(REFERENCE, exist_ok=True)
    for name, c in sorted(cases.items()):
        found = c.pop("_brackets", [])
        if found:  # several: from base runs at different rates; the consistent one of the slowest base
            best = min(found, key=lambda bb: (bb[0]["width"] is None or bb[0]["width"] < 0, bb[1]["rate"]))
            c["bracket"], c["base"] = best
            c["other_brackets"] = [
                dict(
                    {k: bb[0][k] for k in ("lower", "upper", "width", "why", "end")},
                    rate=bb[1]["rate"],
                    rate_label=bb[1]["rate_label"],
                    steps=bb[1]["steps"],
                )
                for bb in found
                if bb is not best
            ]
        b = c.get("bracket")
        if b:
            b["interval"] = list(interval(b))
        for run in c["runs"]:
            if b and run["status"] == "ok":
                run["error_vs_bracket"] = error_vs(run["strength"], *b["interval"])
        c["version"] = " + ".join(sorted(c.pop("_versions")))
        with open(os.path.join(REFERENCE, name + ".json"), "w") as f:
            json.dump(c, f, indent=1, sort_keys=True)
            f.write("\n")
    return cases


def _literal(text):
    import ast

    try:
        return ast.literal_eval(text)
    except (ValueError, SyntaxError):
        return text


def interval(b):
    """The bracket's (low, high): (lower, upper), or (upper, lower) when held levels overlap (a failed level
    started below the relaxed load of a stable one: the strength lies between, to the holds' scatter)."""
    if b["lower"] is None or b["upper"] >= b["lower"]:
        return b["lower"], b["upper"]
    return b["upper"], b["lower"]


def load_cases(folder=REFERENCE):
    out = []
    for n in sorted(os.listdir(folder)) if os.path.isdir(folder) else []:
        if n.endswith(".json"):
            with open(os.path.join(folder, n)) as f:
                out.append(json.load(f))
    return out


def table(cases):
    """The markdown table: per case the bracket, its width, the base run, the constant default's error."""
    mpa = lambda v: f"{v / 1e6:.2f}" if v is not None else "–"
    pct = lambda v: f"{100 * v:+.2f} %" if v is not None else "–"
    lines = [
        "| case | bracket [MPa] | width | holds (stable/failed/uncl.) | base run: rate, steps, peak [MPa] | "
        "default: rate, steps, strength [MPa], error vs bracket | other runs |",
        "|---|---|---|---|---|---|---|",
    ]
    for c in cases:
        b, base = c.get("bracket"), c.get("base")
        if not b:
            lines.append(f"| {c['case']} | not run | | | | | |")
            continue
        n = lambda o, b=b: sum(h["outcome"] == o for h in b["holds"])
        runs = [
            r for r in c["runs"] if r["status"] == "ok" and r["control"] == "constant"
        ]  # adaptive: bench/candidate.py
        default = [
            r
            for r in runs
            if r["rate_label"] in ("1/64",)
            and c["test"] != "brazilian"
            or r["rate_label"] == "1/256"
            and c["test"] == "brazilian"
        ]
        other = [r for r in runs if r not in default]
        d = default[0] if default else None
        other_b = "; ".join(
            f"bracket from {o['rate_label']}: {mpa(o['lower'])}–{mpa(o['upper'])}" for o in c.get("other_brackets", [])
        )
        lo, hi = interval(b)
        width = (
            f"{100 * b['width']:.2f} %"
            if b["width"] is not None and b["width"] >= 0
            else f"holds overlap {-100 * b['width']:.2f} %"
            if b["width"] is not None
            else f"– ({b['why']})"
        )
        lines.append(
            f"| {c['case']} | {mpa(lo)}–{mpa(hi)} | {width} | "
            f"{n('stable')}/{n('failed')}/{n('unclassified')} | "
            f"{base['rate_label']}, {base['steps']}, {mpa(base['strength'])} | "
            + (f"{d['rate_label']}, {d['steps']}, {mpa(d['strength'])}, {pct(d.get('error_vs_bracket'))}" if d else "–")
            + " | "
            + "; ".join(
                [f"{r['rate_label']}: {mpa(r['strength'])} ({pct(r.get('error_vs_bracket'))})" for r in other]
                + ([other_b] if other_b else [])
            )
            + " |"
        )
    return "\n".join(lines)


#: the load ranges (fractions of the peak) over which `moduli` regresses E and nu
MODULUS_RANGES = ((0.05, 0.25), (0.02, 0.10), (0.10, 0.50))


def moduli(cases):
    """The markdown table of E and nu of each uniaxial and direct-tension case from its kept base curves, over
    MODULUS_RANGES of the peak load (vgcm.macro.elastic_moduli), beside the base run's own (5-25 %)."""
    import numpy as np

    from vgcm import macro

    head = " | ".join(f"E, ν {100 * lo:g}–{100 * hi:g} %" for lo, hi in MODULUS_RANGES)
    lines = [f"| case | E [GPa], ν of the run | {head} |", "|---|---|" + "---|" * len(MODULUS_RANGES)]
    for c in cases:
        if c["test"] not in ("uniaxial", "tension") or not c.get("base") or not c["base"].get("E"):
            continue
        cv, sign = c["base"]["curves"], -1.0 if c["test"] == "tension" else 1.0
        strain, lateral, load = sign * np.array(cv["eps_a"]), sign * np.array(cv["eps_l"]), np.array(cv["load"])
        cells = [f"{c['base']['E'] / 1e9:.2f}, {c['base']['nu']:.3f}"]
        for lo, hi in MODULUS_RANGES:
            try:
                E, nu = macro.elastic_moduli(strain, load, lateral, lo=lo, hi=hi)
                cells.append(f"{E / 1e9:.2f}, {nu:.3f}")
            except ValueError:
                cells.append("–")
        lines.append(f"| {c['case']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


#: the compact table of the reference that the library reads (vgcm.evidence)
ERRORS = os.path.join(ROOT, "py", "vgcm", "reference_errors.json")


def errors(cases):
    """{case: test, model, law, seed, confinement, bracket (low, high), width, and its runs by the constant and
    adaptive controls (control, rate, settings, strength, error against the bracket, steps)}: what
    vgcm.evidence checks a run against."""
    out = {}
    for c in cases:
        b = c.get("bracket")
        if not b or b["lower"] is None:
            continue
        out[c["case"]] = {
            "test": c["test"],
            "model": c["model"],
            "law": c["law"],
            "seed": c["seed"],
            "confinement": c["confinement"],
            **({"platen_law": c.get("platen_law", "frictional")} if c["test"] == "brazilian" else {}),
            "bracket": list(interval(b)),
            "width": b["width"],
            "runs": [
                {
                    "control": r["control"],
                    "rate": float(r["rate"]),
                    "settings": r.get("settings", {}),
                    "strength": r["strength"],
                    "error": r.get("error_vs_bracket"),
                    "steps": r["steps"],
                }
                for r in c["runs"]
                if r["status"] == "ok" and r["control"] in evidence.CONTROL_SETTINGS
            ],
        }
    return out


def write_errors(cases, path=ERRORS):
    with open(path, "w") as f:
        json.dump(
            {"source": "bench/reference (docs/studies/reference.md)", "cases": errors(cases)},
            f,
            indent=1,
            sort_keys=True,
        )
        f.write("\n")


#: the definitions compared by `moduli_by_rate`
DEFINITIONS = ((0.02, 0.10), (0.05, 0.25))


def _fit(curves, lo, hi, sign):
    import numpy as np

    from vgcm import macro

    try:
        E, nu = macro.elastic_moduli(
            sign * np.array(curves["eps_a"]), np.array(curves["load"]), sign * np.array(curves["eps_l"]), lo=lo, hi=hi
        )
        return E, nu
    except ValueError:
        return None


def moduli_by_rate(cases):
    """The markdown table of E and nu over each of DEFINITIONS at every rate a case was run at (the base run's
    curves and each constant run's pre-peak curve), for the compression and direct-tension cases."""
    head = " | ".join(f"{100 * lo:g}–{100 * hi:g} %: E [GPa], ν by rate" for lo, hi in DEFINITIONS)
    lines = [f"| case | {head} |", "|---|" + "---|" * len(DEFINITIONS)]
    for c in cases:
        if c["test"] not in ("uniaxial", "tension", "biaxial") or not c.get("base"):
            continue
        sign = -1.0 if c["test"] == "tension" else 1.0
        curves = [(c["base"]["rate_label"], c["base"]["curves"])]
        curves += [
            (r["rate_label"], r["elastic"]) for r in c["runs"] if r.get("elastic") and r["control"] == "constant"
        ]
        curves.sort(key=lambda rc: -float(rc[0].split("/")[1]))  # slowest first
        cells = []
        for lo, hi in DEFINITIONS:
            fits = [(label, _fit(cv, lo, hi, sign)) for label, cv in curves]
            cells.append(
                "; ".join(f"{label}: {f[0] / 1e9:.2f}, {f[1]:.4f}" if f else f"{label}: –" for label, f in fits)
            )
        lines.append(f"| {c['case']} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def main(argv):
    if not argv or argv[0] not in ("collect", "table", "moduli", "rates", "errors"):
        raise SystemExit("usage: python3 bench/reference.py collect WORK [version=V] | table | moduli | rates | errors")
    if argv[0] == "errors":
        write_errors(load_cases())
        print(f"wrote {ERRORS}")
        return
    if argv[0] == "moduli":
        print(moduli(load_cases()))
        return
    if argv[0] == "rates":
        print(moduli_by_rate(load_cases()))
        return
    if argv[0] == "collect":
        works = []  # WORK [version=V] [WORK2 [version=V2] ...]
        for a in argv[1:]:
            if a.startswith("version="):
                if not works:
                    raise SystemExit("collect: version= follows the folder it names")
                works[-1] = (works[-1][0], a.split("=", 1)[1])
            else:
                works.append((a, ""))
        if not works:
            raise SystemExit("usage: python3 bench/reference.py collect WORK [version=V] [WORK2 [version=V2] ...]")
        cases = collect(works)
        print(f"wrote {len(cases)} cases to {REFERENCE}")
        write_errors(load_cases())
        print(f"wrote {ERRORS}")
    print(table(load_cases()))


if __name__ == "__main__":
    main(sys.argv[1:])
