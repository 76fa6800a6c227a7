# SPDX-License-Identifier: GPL-2.0-or-later
"""The fracture-energy page (docs/studies/fracture-energy.md), its figure (docs/img/fracture-energy.png) and its
summary file (docs/studies/fracture-energy.json): how σ_c, σ_t,dir, σ_t,ind and σ_1 at σ_3 = 10 MPa of the bilinear
sets move when G_f,n and G_f,s (Table 1: 66.1 and 2078.7 N/m) are scaled together, G_f,n alone and G_f,s alone by
0.75, 0.5 and 0.25, both models, full size, seed 1 (the campaign scripts/tables/fracture-energy.txt).

    python3 studies/scripts/fracture_energy.py runs=RUNS out=docs/studies/fracture-energy.md code=CODE physics=ID

    collect(root)            the campaign's 80 jobs as Run records (missing ones too); ValueError when a JSON is not
                             the job its folder names (its G_f,n, G_f,s, model, law, seed, test or confinement)
    table(records, model)    one model's table (markdown), "–" for a run that is no strength, the reasons below it
    summary(records)         the answer's sentences, computed from the strengths
    plot(records, png)       the strengths over the scale, each normalised by its Table-1 run (matplotlib, Agg)
    write_page(root, out, code, physics)

A run is a strength when it holds its test's strength (STRENGTHS), vgcm.jobs.failure finds nothing against it (a
peak without a crack, `not_a_strength`; no confirmed peak; `quasi_static.established` false) and its evidence is
established (`quasi_static.established` true).  Standard library (and matplotlib for the figure)."""

import json
import math
import os
import re
from dataclasses import asdict, dataclass

from vgcm.jobs import failure
from vgcm.material import BILINEAR

CAMPAIGN = "fracture-energy"  # RUNS/fracture-energy/<variant>/<model>/<test>/<test>.json
TABLE = "scripts/tables/fracture-energy.txt"
GFN, GFS = BILINEAR["gfn"], BILINEAR["gfs"]  # Table 1's fracture energies [N/m]
SCALES = (0.75, 0.5, 0.25)  # the scaled variants (1: the Table-1 run, gf-1)
WAYS = ("both", "n", "s")  # G_f,n and G_f,s together, G_f,n alone, G_f,s alone
WAY_LABEL = {"both": "both", "n": "G_f,n", "s": "G_f,s"}
MODELS = ("flexible", "rigid")
#: (test, its strength's key in the JSON, its symbol), in the tables' order
STRENGTHS = (
    ("uniaxial", "peak_stress", "σ_c"),
    ("tension", "tensile_strength_direct", "σ_t,dir"),
    ("brazilian", "tensile_strength_indirect", "σ_t,ind"),
    ("biaxial", "peak_stress", "σ_1"),
)
LABEL = {t: s for t, _, s in STRENGTHS}
LEGEND = {"both": "both", "n": "G$_{f,n}$ alone", "s": "G$_{f,s}$ alone"}
TITLE = {
    "uniaxial": "σ$_c$",
    "tension": "σ$_{t,dir}$",
    "brazilian": "σ$_{t,ind}$",
    "biaxial": "σ$_1$ at σ$_3$ = 10 MPa",
}
CONFINEMENT = 10e6  # σ_3 of the biaxial runs [Pa] (the script's default)
LAW, SEED = "bilinear", 1
GF_RTOL = 1e-4  # a JSON's G_f against its folder's: the table writes 0.75 × 2078.7 as 1559.02
NEGLIGIBLE = 1.0  # [%, percentage points]: a change below it is read as none (one seed; the control's accuracy)
LOW = min(SCALES)
PHYSICS_ID = re.compile(r"[0-9a-f]{12}")


@dataclass
class Run:
    """One job of the campaign: what its JSON says, or that there is none (found False)."""

    variant: str  # gf-1, gfboth-<s>, gfn-<s>, gfs-<s>
    way: str | None  # both, n, s; None: the Table-1 run
    scale: float
    model: str
    test: str
    path: str  # its JSON, relative to the runs' root
    found: bool = False
    gfn: float | None = None  # [N/m], as the JSON says
    gfs: float | None = None
    strength: float | None = None  # [Pa]; None: no run or no strength (reason)
    reading: float | None = None  # the JSON's value of the strength's key, strength or not
    steps: int | None = None
    established: bool | None = None  # quasi_static.established
    reason: str = ""  # why it is no strength ('' if it is one)
    wall_time_s: float | None = None


def variants():
    """[(variant, way, scale)]: the Table-1 run first, then each way at 0.75, 0.5, 0.25."""
    return [("gf-1", None, 1.0)] + [(f"gf{w}-{s:g}", w, s) for w in WAYS for s in SCALES]


def nominal(way, scale):
    """(G_f,n, G_f,s) [N/m] of a variant: Table 1's, the scaled ones times scale."""
    return (GFN * scale if way in (None, "both", "n") else GFN), (GFS * scale if way in (None, "both", "s") else GFS)


def variant_label(way, scale):
    return "Table 1 (scale 1)" if way is None else f"{WAY_LABEL[way]} × {scale:g}"


def campaign_dir(root):
    """The campaign's folder: root/fracture-energy, or root itself when it holds the variants' folders."""
    sub = os.path.join(root, CAMPAIGN)
    if not os.path.isdir(sub) and any(os.path.isdir(os.path.join(root, v)) for v, _, _ in variants()):
        return root
    return sub


def fracture_energies(d, path):
    """(G_f,n, G_f,s) [N/m] a lab JSON ran with: its params' (the campaign sets them), else its material's (the
    resolved set); ValueError when neither has one or the two disagree."""
    p, m = d.get("params") or {}, d.get("material") or {}
    out = []
    for key, name in (("gfn", "G_f,n"), ("gfs", "G_f,s")):
        a, b = p.get(key), m.get(key)
        if a is None and b is None:
            raise ValueError(f"{path}: no {name} ({key}) in its params or material")
        if a is not None and b is not None and not math.isclose(a, b, rel_tol=GF_RTOL):
            raise ValueError(f"{path}: {name} {a:g} N/m in its params, {b:g} N/m in its material")
        out.append(float(a if a is not None else b))
    return tuple(out)


def load(path, rel, variant, way, scale, model, test):
    """The Run of one job's JSON; ValueError when the JSON is not the job its folder names."""
    with open(path) as f:
        d = json.load(f)
    p = d.get("params") or {}
    got = (d.get("test"), p.get("model"), p.get("law"), p.get("seed"))
    if got != (test, model, LAW, SEED):
        raise ValueError(f"{path}: JSON is test/model/law/seed {got}, the folder says {(test, model, LAW, SEED)}")
    if test == "biaxial" and not math.isclose(d.get("confinement") or -1.0, CONFINEMENT):
        raise ValueError(f"{path}: confinement {d.get('confinement')!r} Pa, the campaign's is {CONFINEMENT:g}")
    gfn, gfs = fracture_energies(d, path)
    want_n, want_s = nominal(way, scale)
    for name, got_gf, want, table1 in (("G_f,n", gfn, want_n, GFN), ("G_f,s", gfs, want_s, GFS)):
        if not math.isclose(got_gf, want, rel_tol=GF_RTOL):
            raise ValueError(
                f"{path}: {name} = {got_gf:g} N/m in its JSON, but the folder {variant} means {want:g} N/m "
                f"({want / table1:g} × Table 1's {table1:g})"
            )
    key = next(k for t, k, _ in STRENGTHS if t == test)
    qs = d.get("quasi_static") or {}
    reading = d.get(key)
    reason = failure(d)
    if not reason and qs.get("established") is not True:
        reason = "no quasi-static evidence recorded (no quasi_static.established)"
    if not reason and not (isinstance(reading, (int, float)) and math.isfinite(reading)):
        reason = f"no {key} in its JSON"
    return Run(
        variant,
        way,
        scale,
        model,
        test,
        rel,
        found=True,
        gfn=gfn,
        gfs=gfs,
        strength=None if reason else float(reading),
        reading=reading,
        steps=d.get("steps"),
        established=qs.get("established"),
        reason=reason,
        wall_time_s=d.get("wall_time_s"),
    )


def collect(root):
    """Every job of the campaign under root (RUNS, holding fracture-energy/, or that folder itself) as a Run, in
    the order variant, model, test; a missing JSON is a Run with found False."""
    base = campaign_dir(root)
    runs = []
    for variant, way, scale in variants():
        for model in MODELS:
            for test, _, _ in STRENGTHS:
                path = os.path.join(base, variant, model, test, f"{test}.json")
                rel = os.path.relpath(path, root)
                if os.path.exists(path):
                    runs.append(load(path, rel, variant, way, scale, model, test))
                else:
                    runs.append(Run(variant, way, scale, model, test, rel, reason=f"no run ({rel} missing)"))
    return runs


# --- the figures -----------------------------------------------------------------------------------------------


def index(records):
    return {(r.variant, r.model, r.test): r for r in records}


def strength(records, variant, model, test):
    r = index(records).get((variant, model, test))
    return None if r is None else r.strength


def change(records, variant, model, test):
    """The strength's change against the same model's Table-1 run [%]; None without both."""
    x, base = strength(records, variant, model, test), strength(records, "gf-1", model, test)
    return None if x is None or base is None else 100 * (x / base - 1)


def pct(x):
    return "not measured" if x is None else f"{x:+.1f} %".replace("-", "−")


def mpa(x):
    return f"{x / 1e6:.2f}"


def match_scale(records, test):
    """Where the flexible model's strength, both energies scaled, comes down to the rigid model's Table-1 one:
    ('not measured', None), ('weaker', None) (the flexible one is not the stronger at Table 1's energies),
    ('reached', scale) (linear between the measured scales next to it) or ('above', (lowest scale, change
    there against the rigid value [%]))."""
    fl, ri = strength(records, "gf-1", "flexible", test), strength(records, "gf-1", "rigid", test)
    if fl is None or ri is None:
        return "not measured", None
    if fl <= ri:
        return "weaker", None
    pts = [(1.0, fl)] + [(s, strength(records, f"gfboth-{s:g}", "flexible", test)) for s in SCALES]
    pts = [(s, v) for s, v in pts if v is not None]
    for (s1, v1), (s0, v0) in zip(pts, pts[1:]):
        if v0 <= ri:
            return "reached", s0 + (ri - v0) * (s1 - s0) / (v1 - v0)
    if len(pts) == 1:
        return "not measured", None
    s, v = pts[-1]
    return "above", (s, 100 * (v / ri - 1))


def dependence(dn, ds):
    """Which energy a strength follows, from its changes [%] with G_f,n alone and G_f,s alone at the lowest scale:
    None (not measured), 'neither' (both below NEGLIGIBLE), 'both' (both above it, within a factor 2), 'G_f,n' or
    'G_f,s'."""
    if dn is None or ds is None:
        return None
    a, b = abs(dn), abs(ds)
    if max(a, b) < NEGLIGIBLE:
        return "neither"
    if min(a, b) >= NEGLIGIBLE and max(a, b) < 2 * min(a, b):
        return "both"
    return "G_f,n" if a > b else "G_f,s"


DEPENDS = {
    "neither": f"on neither (each below {NEGLIGIBLE:g} %)",
    "both": "on both",
    "G_f,n": "mostly on G_f,n",
    "G_f,s": "mostly on G_f,s",
}


def _and(items):
    items = list(items)
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def summary(records):
    """The answer's sentences, each computed from the strengths (changes at the lowest scale against scale 1)."""
    out = []
    good = sum(r.strength is not None for r in records)
    if good < len(records):
        out.append(
            f"{good} of the {len(records)} runs are strengths; the others (“–” in the tables below, with the "
            "reason) count as not measured."
        )
    n0, s0 = nominal("both", LOW)
    both = {(m, t): change(records, f"gfboth-{LOW:g}", m, t) for m in MODELS for t, _, _ in STRENGTHS}
    parts = [f"{LABEL[t]} flexible {pct(both['flexible', t])}, rigid {pct(both['rigid', t])}" for t, _, _ in STRENGTHS]
    out.append(
        f"Scaled together from 1 to {LOW:g} × Table 1's (G_f,n {GFN:g} → {n0:g} N/m, G_f,s {GFS:g} → {s0:g} N/m), "
        "the strengths change by: " + "; ".join(parts) + " (σ_1 at σ_3 = 10 MPa)."
    )
    less, more, same, unknown = [], [], [], []
    for t, _, _ in STRENGTHS:
        f, r = both["flexible", t], both["rigid", t]
        if f is None or r is None:
            unknown.append(LABEL[t])
        elif abs(abs(f) - abs(r)) < NEGLIGIBLE:
            same.append(LABEL[t])
        else:
            (less if abs(f) < abs(r) else more).append(LABEL[t])
    said = []
    if less:
        said.append(f"less sensitive than the rigid one in {_and(less)}")
    if more:
        said.append(f"more sensitive in {_and(more)}")
    if same:
        said.append(f"as sensitive (within {NEGLIGIBLE:g} point) in {_and(same)}")
    if said:
        text = "So the flexible model is " + "; ".join(said)
        out.append(text + (f"; its sensitivity in {_and(unknown)} is not measured." if unknown else "."))
    elif unknown:
        out.append("The two models' sensitivities are not measured.")
    parts = []
    for t, _, _ in STRENGTHS:
        dn = {m: change(records, f"gfn-{LOW:g}", m, t) for m in MODELS}
        ds = {m: change(records, f"gfs-{LOW:g}", m, t) for m in MODELS}
        dep = {m: dependence(dn[m], ds[m]) for m in MODELS}
        nums = ", ".join(f"{m} {pct(dn[m])} / {pct(ds[m])}" for m in MODELS).replace(" %", "") + " %"
        if dep["flexible"] is None and dep["rigid"] is None:
            parts.append(f"{LABEL[t]}: not measured ({nums})")
        elif dep["flexible"] == dep["rigid"]:
            parts.append(f"{LABEL[t]} depends {DEPENDS[dep['flexible']]} ({nums})")
        else:
            f, r = (DEPENDS[dep[m]] if dep[m] else None for m in MODELS)
            if f and r:
                said = f"depends {f} in the flexible model and {r} in the rigid one"
            elif f:
                said = f"depends {f} in the flexible model and is not measured in the rigid one"
            else:
                said = f"is not measured in the flexible model and depends {r} in the rigid one"
            parts.append(f"{LABEL[t]} {said} ({nums})")
    out.append(f"Each alone at {LOW:g} (the changes with G_f,n alone / G_f,s alone): " + "; ".join(parts) + ".")
    parts, groups = [], {"reached": [], "above": [], "weaker": [], "not measured": []}
    for t, _, _ in STRENGTHS:
        kind, x = match_scale(records, t)
        groups[kind].append(LABEL[t])
        fl, ri = strength(records, "gf-1", "flexible", t), strength(records, "gf-1", "rigid", t)
        vs = f"{mpa(fl)} vs {mpa(ri)} MPa" if fl is not None and ri is not None else ""
        if kind == "not measured":
            parts.append(f"{LABEL[t]} not measured" + (f" below scale 1 ({vs})" if vs else ""))
        elif kind == "weaker":
            parts.append(f"{LABEL[t]} {vs}: the flexible model is not the stronger at Table 1's energies")
        elif kind == "reached":
            parts.append(f"{LABEL[t]} {vs}, the flexible one down to the rigid one's at ≈ {x:.2f} × its energies")
        else:
            parts.append(f"{LABEL[t]} {vs}, the flexible one still {pct(x[1])} above it at {x[0]:g} × its energies")
    out.append(
        "On the source's statement that the flexible model “requires a lower contact fracture energy”, each model "
        "with its own Table-1 set, the flexible one's energies scaled together: " + "; ".join(parts) + "."
    )
    said = []
    if groups["reached"]:
        said.append(f"gives the rigid model's Table-1 {_and(groups['reached'])} from lower fracture energies")
    if groups["above"]:
        said.append(f"would need less than {LOW:g} × them for {_and(groups['above'])} (beyond the scales run)")
    if said:
        verdict = "In this sense the runs agree with the statement: the flexible model " + ", and ".join(said)
        if groups["weaker"]:
            verdict += f"; not for {_and(groups['weaker'])}, where it is not the stronger to begin with"
        out.append(verdict + ".")
    elif groups["weaker"]:
        out.append(
            f"The runs do not support the statement for {_and(groups['weaker'])}: the flexible model is not the "
            "stronger at Table 1's energies, so lowering them moves it away from the rigid model's strength."
        )
    if groups["not measured"] and not (said or groups["weaker"]):
        out.append("What the runs say about the statement is not measured.")
    return out


# --- the page ----------------------------------------------------------------------------------------------------


def table(records, model):
    """One model's table (markdown): a row a variant, the strengths [MPa] with their change against the Table-1 run,
    “–” (n) for a run that is no strength and its reason as note (n) below the table, and the steps."""
    idx = index(records)
    head = " | ".join(f"{LABEL[t]}{' at σ_3 = 10 MPa' if t == 'biaxial' else ''} [MPa]" for t, _, _ in STRENGTHS)
    lines = [
        f"| variant | G_f,n [N/m] | G_f,s [N/m] | {head} | steps ({' / '.join(LABEL[t] for t, _, _ in STRENGTHS)}) |",
        "|---|---|---|" + "---|" * len(STRENGTHS) + "---|",
    ]
    notes = []
    for variant, way, scale in variants():
        runs = [idx[variant, model, t] for t, _, _ in STRENGTHS]
        found = [r for r in runs if r.found]
        gfn, gfs = (found[0].gfn, found[0].gfs) if found else nominal(way, scale)
        cells = []
        for r in runs:
            if r.strength is None:
                notes.append(f"({len(notes) + 1}) {variant_label(way, scale)}, {LABEL[r.test]}: {r.reason}")
                cells.append(f"– ({len(notes)})")
                continue
            c = change(records, variant, model, r.test)
            cells.append(mpa(r.strength) + ("" if way is None or c is None else f" ({pct(c)})"))
        steps = " / ".join("–" if r.steps is None else str(r.steps) for r in runs)
        lines.append(f"| {variant_label(way, scale)} | {gfn:g} | {gfs:g} | " + " | ".join(cells) + f" | {steps} |")
    return "\n".join(lines) + ("\n\n" + "  \n".join(notes) if notes else "")


def plot(records, png):
    """The four strengths over the scale, each normalised by its model's Table-1 run: a panel a strength, a colour
    a way (both, G_f,n, G_f,s), a line style a model; a missing point is a gap."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    colours = {"both": "black", "n": "tab:blue", "s": "tab:red"}
    styles = {"flexible": ("-", "o"), "rigid": ("--", "s")}
    fig, axes = plt.subplots(2, 2, figsize=(9, 7), sharex=True)
    xs = [1.0] + list(SCALES)
    for ax, (test, _, _) in zip(axes.flat, STRENGTHS):
        for model in MODELS:
            ls, marker = styles[model]
            base = strength(records, "gf-1", model, test)
            for way in WAYS:
                vs = [base] + [strength(records, f"gf{way}-{s:g}", model, test) for s in SCALES]
                ys = [math.nan if v is None or base is None else v / base for v in vs]
                ax.plot(xs, ys, ls=ls, marker=marker, color=colours[way], label=f"{model}, {LEGEND[way]}")
        ax.axhline(1.0, color="0.6", lw=0.6)
        ax.set_title(TITLE[test])
        ax.set_xticks(xs, [f"{x:g}" for x in xs])
        ax.grid(alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("scale of the fracture energies")
    for ax in axes[:, 0]:
        ax.set_ylabel("strength / its Table-1 value")
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=3, fontsize=8, frameon=False)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    os.makedirs(os.path.dirname(png) or ".", exist_ok=True)
    fig.savefig(png, dpi=100)
    plt.close(fig)


def summary_path(out):
    return out[: -len(".md")] + ".json" if out.endswith(".md") else out + ".json"


def png_path(out):
    """docs/img/<page>.png of a page docs/studies/<page>.md."""
    name = os.path.splitext(os.path.basename(out))[0] + ".png"
    return os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(out))), "img", name)


QUESTION = (
    "**Question.**  The bilinear law softens a contact point to zero strength over a failure displacement set by "
    "its fracture energies, u_f,n = 2 G_f,n / σ_n,t and u_f,s = 2 G_f,s / τ "
    "([formulation §4](../formulation.md#4-contact-forces-and-the-constitutive-law)); users calibrate G_f,n and G_f,s (Table 1: {gfn:g} and {gfs:g} N/m), "
    "and the source says the flexible model “requires a lower contact fracture energy”.  How much do σ_c, "
    "σ_t,dir, σ_t,ind and σ_1 at σ_3 = 10 MPa move when the two are scaled together, G_f,n alone and G_f,s alone "
    "by 0.75, 0.5 and 0.25, for each model, and what do the runs say about the statement?"
)


def document(records, root, out, code, physics, png):
    """The page's markdown."""
    found = [r for r in records if r.found]
    hours = sum(r.wall_time_s or 0.0 for r in found) / 3600
    img = os.path.relpath(png, os.path.dirname(os.path.abspath(out)))
    text = [
        "# The bilinear sets' dependence on the contact fracture energies",
        "",
        QUESTION.format(gfn=GFN, gfs=GFS),
        "",
        "**Answer.**  " + "  ".join(summary(records)),
        "",
        f"Runs: code {code}, physics {physics}.",
        "",
        "```sh",
        f"build/bin/yade -n -x scripts/campaign.py {TABLE} executor=local workers=2 work=runs/{CAMPAIGN}",
        f"python3 studies/scripts/fracture_energy.py runs={root} out={out} code={code} physics={physics}",
        "```",
        "",
        f"Campaign: {len(found)} of the {len(records)} runs found, {hours:.1f} h of job time (their wall_time_s "
        f"summed).  Full-size specimens (80 × 160 mm, the disc D 80 mm), seed 1, the bilinear law, the default "
        f"(adaptive) control; each model with its own Table-1 set, only G_f,n and G_f,s changed (their values as "
        f"the runs' JSONs give them).  A strength is shown only for a run whose quasi-static evidence is established "
        f"and that is a strength (`not_a_strength` empty, a confirmed peak); “–” (n): none, the reason in note (n) "
        f"below the table.  In brackets: the change against the same model's Table-1 run.  One seed and one "
        f"packing: a change below {NEGLIGIBLE:g} % is read as none.  Every run's figures: "
        f"[{os.path.basename(summary_path(out))}]({os.path.basename(summary_path(out))}).",
    ]
    for model in MODELS:
        text += ["", f"## The {model} model", "", table(records, model)]
    text += [
        "",
        "## The strengths over the scale",
        "",
        f"![σ_c, σ_t,dir, σ_t,ind and σ_1 at 10 MPa over the scale of the fracture energies, each over its Table-1 "
        f"value; colour: the energies scaled (both, G_f,n, G_f,s), line: the model]({img})",
        "",
    ]
    return "\n".join(text)


def summary_file(records, out, code, physics):
    """The summary file's content: every job's figures and where they came from (strengths in Pa)."""
    return {
        "page": os.path.basename(out),
        "campaign": TABLE,
        "code": code,
        "physics": physics,
        "table1": {"gfn": GFN, "gfs": GFS},
        "units": {"gfn": "N/m", "gfs": "N/m", "strength": "Pa", "reading": "Pa", "change": "%"},
        "runs": [
            dict(asdict(r), change=None if r.way is None else change(records, r.variant, r.model, r.test))
            for r in records
        ],
        "summary": summary(records),
    }


def check_args(root, code, physics):
    """SystemExit, naming the argument, unless code is given, physics is 12 hex digits and root is a folder."""
    if not code:
        raise SystemExit("code= is missing: give code=<git describe of the runs' code>")
    if not physics:
        raise SystemExit("physics= is missing: give physics=<its 12-digit tools/physics-id.sh id>")
    if not PHYSICS_ID.fullmatch(physics):
        raise SystemExit(f"physics={physics!r} is not 12 hex digits (tools/physics-id.sh)")
    if not root or not os.path.isdir(root):
        raise SystemExit(f"runs={root!r}: no such folder (the runs' root, holding {CAMPAIGN}/)")


ARGS = {"runs": "runs", "out": "docs/studies/fracture-energy.md", "code": "", "physics": "", "png": ""}


def parse_args(argv):
    """{'runs', 'out', 'code', 'physics', 'png'} from key=value arguments, checked (check_args)."""
    args = dict(ARGS)
    for a in argv:
        key, eq, value = a.partition("=")
        if not eq or key not in args:
            raise SystemExit(f"unknown argument {a!r}: give {'=, '.join(args)}=")
        args[key] = value
    if not args["out"].endswith(".md"):
        raise SystemExit(f"out={args['out']!r} is not a markdown page (.md)")
    check_args(args["runs"], args["code"], args["physics"])
    return args


def write_page(runs="runs", out="docs/studies/fracture-energy.md", code="", physics="", png=""):
    """Collect the runs under `runs`, write the page `out`, its figure (png; default png_path(out)) and its summary
    file (summary_path(out)); returns (out, png, text)."""
    check_args(runs, code, physics)
    records = collect(runs)
    if not any(r.found for r in records):
        raise SystemExit(f"runs={runs!r}: no run of the {CAMPAIGN} campaign under it")
    png = png or png_path(out)
    text = document(records, runs, out, code, physics, png)
    os.makedirs(os.path.dirname(out) or ".", exist_ok=True)
    with open(out, "w", encoding="utf-8") as f:
        f.write(text)
    with open(summary_path(out), "w", encoding="utf-8") as f:
        json.dump(summary_file(records, out, code, physics), f, indent=1, ensure_ascii=False)
        f.write("\n")
    plot(records, png)
    return out, png, text
