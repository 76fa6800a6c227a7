# SPDX-License-Identifier: GPL-2.0-or-later
"""docs/studies/performance.md, the benchmark findings page (plain python3, no yade).

    python3 bench/report.py bench/results docs/studies/performance.md   # the page from bench/run.sh's results
    python3 bench/report.py --keep docs/studies/performance.md          # the template's prose around the page's
                                                                        # measured block as it stands (no results needed)
    python3 bench/report.py --run-info > bench/results/run.json         # this machine, the wait policy and the
                                                                        # kernel's compile line ($VGCM_KERNEL_CXX), JSON

The page is the template bench/report-template.md (the findings' prose: edit it, not the page) with
the measured block, the tables computed from the results, between <!-- bench:begin --> and
<!-- bench:end -->.  bench/run.sh stores the machine and the OpenMP wait policy with the results
and the reference kernel's compile line (run.json; the growth series keeps its own, growth-run.json),
so the page names the machine that measured it, wherever the page is regenerated."""

import glob
import json
import os
import re
import sys

BEGIN, END = "<!-- bench:begin -->", "<!-- bench:end -->"
TEMPLATE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "report-template.md")
MODELS = ("pcm-rigid", "rigid", "flexible", "pcm-flexible")
#: steps of the default uniaxial test (rectangle, 1/64 of the source's rate) and Brazilian test (disc, 1/256):
#: the floor of the Table-1 campaign's time is these tests of the four sets at the measured step costs
CAMPAIGN_STEPS = {"rect": 99000, "disc": 84000}
CAMPAIGN_TARGET_MIN = 5.0


def _read(path):
    with open(path) as f:
        return f.read()


def _load(res):
    def best(table, key, d, t):  # each configuration's fastest round
        if key not in table or t < table[key][0]:
            table[key] = (t, d)

    steps, jc, ref = {}, {}, {}
    for f in glob.glob(os.path.join(res, "steps-*.json")):
        d = json.loads(_read(f))
        best(steps, (d["model"], d["specimen"], d["threads"]), d, d["ms_per_step_median"])
    for f in glob.glob(os.path.join(res, "jcfpm-j*.json")):
        d = json.loads(_read(f))
        best(jc, d["threads"], d, d["ms_per_step_median"])
    bare = {}
    for pattern, table in (("ref-j*.txt", ref), ("ref-bare-j*.txt", bare)):
        for f in glob.glob(os.path.join(res, pattern)):
            m = re.search(r"threads (\d+) .* median ([\d.]+) ms/step \(min ([\d.]+) \.\. max ([\d.]+)\)", _read(f))
            if m:
                best(table, int(m[1]), tuple(float(x) for x in m.groups()[1:]), float(m[2]))
    rounds = max([1] + [int(m[1]) for m in (re.search(r"-r(\d+)\.\w+$", f) for f in os.listdir(res)) if m])
    steps, jc, ref, bare = ({k: v[1] for k, v in t.items()} for t in (steps, jc, ref, bare))
    opt = lambda name: _read(os.path.join(res, name)).strip() if os.path.exists(os.path.join(res, name)) else ""
    growth = json.loads(opt("growth.json")) if opt("growth.json") else None
    compare, order = {}, {}
    for pattern, table in (("compare-j*.json", compare), ("order-j*.json", order)):
        for f in glob.glob(os.path.join(res, pattern)):
            d = json.loads(_read(f))
            table[d["threads"]] = d
    footprint = json.loads(opt("footprint-j1.json")) if opt("footprint-j1.json") else None
    spin = {}  # 2 threads, OMP_WAIT_POLICY=active: {what: best ms/step}
    for f in glob.glob(os.path.join(res, "spin-*-r*.*")):
        if f.endswith(".txt"):
            m = re.search(r"median ([\d.]+) ms/step", _read(f))
            what, t = "kernel", float(m[1]) if m else None
        else:
            d = json.loads(_read(f))
            what, t = d.get("model", "jcfpm"), d["ms_per_step_median"]
        if t is not None and (what not in spin or t < spin[what]):
            spin[what] = t
    run = json.loads(opt("run.json")) if opt("run.json") else {}
    return dict(
        steps=steps,
        jc=jc,
        ref=ref,
        bare=bare,
        check=opt("ref-check.txt"),
        growth=growth,
        rounds=rounds,
        compare=compare,
        order=order,
        footprint=footprint,
        spin=spin,
        machine=run.get("machine") or machine(),
        wait=run.get("wait_policy") or os.environ.get("OMP_WAIT_POLICY", "passive"),
        kernel_cxx=run.get("kernel_cxx", ""),
        growth_machine=json.loads(opt("growth-run.json")).get("machine") if opt("growth-run.json") else None,
    )


def _ms(d):
    return f"{d['ms_per_step_median']:.3f} ({d['ms_per_step_min']:.3f}–{d['ms_per_step_max']:.3f})"


def machine():
    """This machine: cores, CPU model, L3 size."""
    cpu = ""
    try:
        cpu = next(l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    try:
        l3 = _read("/sys/devices/system/cpu/cpu0/cache/index3/size").strip()
        cpu += f", L3 {l3}"
    except OSError:
        pass
    return f"{os.cpu_count()} cores, {cpu}"


def _targets(r):
    """(target, measured, met) rows: the one-process ratios where measured (they survive the host's drift)."""
    steps, jc, ref, compare = r["steps"], r["jc"], r["ref"], r["compare"]
    rows = []
    c1 = compare.get(1)

    def st(m, t=1, spec="rect"):
        d = steps.get((m, spec, t))
        return d["ms_per_step_median"] if d else None

    if c1:
        fj, rj, fr = c1["ratio_to_jcfpm"]["flexible"][0], c1["ratio_to_jcfpm"]["rigid"][0], c1["flexible_over_rigid"][0]
        rows += [
            ("flexible step ≤ 2 × JCFpm's (1 thread, one process)", f"{fj:.2f} ×", fj <= 2),
            ("rigid VGCM step ≤ 1 × JCFpm's (1 thread, one process)", f"{rj:.2f} ×", rj <= 1),
            ("flexible / rigid ≤ 2.5 (same assembly, one process)", f"{fr:.2f}", fr <= 2.5),
        ]
    elif jc.get(1) and st("flexible"):
        j = jc[1]["ms_per_step_median"]
        rows.append(("flexible step ≤ 2 × JCFpm's", f"{st('flexible') / j:.2f} ×", st("flexible") / j <= 2))
        rows.append(("rigid VGCM step ≤ 1 × JCFpm's", f"{st('rigid') / j:.2f} ×", st("rigid") / j <= 1))
    if not c1 and st("flexible") and st("rigid"):
        rows.append(
            (
                "flexible / rigid ≤ 2.5 (same assembly)",
                f"{st('flexible') / st('rigid'):.2f}",
                st("flexible") / st("rigid") <= 2.5,
            )
        )
    for m in ("flexible", "rigid"):
        if st(m) and st(m, 2):
            rows.append((f"2-thread speed-up ≥ 1.6 ({m})", f"{st(m) / st(m, 2):.2f}", st(m) / st(m, 2) >= 1.6))
    if jc.get(1) and jc.get(2):
        rows.append(
            (
                "(JCFpm 2-thread speed-up, for reference)",
                f"{jc[1]['ms_per_step_median'] / jc[2]['ms_per_step_median']:.2f}",
                None,
            )
        )
    if c1 and "flexible_over_kernel" in c1:
        fk = c1["flexible_over_kernel"][0]
        rows.append(("YADE flexible step ≤ 2 × reference kernel (1 thread, one process)", f"{fk:.2f} ×", fk <= 2))
    elif ref.get(1) and st("flexible"):
        rows.append(
            (
                "YADE flexible step ≤ 2 × reference kernel",
                f"{st('flexible') / ref[1][0]:.2f} ×",
                st("flexible") / ref[1][0] <= 2,
            )
        )
    c2 = compare.get(2)
    if c2 and "flexible_over_kernel" in c2:
        fk = c2["flexible_over_kernel"][0]
        rows.append(("YADE flexible step ≤ 2 × reference kernel (2 threads, one process)", f"{fk:.2f} ×", fk <= 2))
    costs = [st(m, 2, spec) for spec in CAMPAIGN_STEPS for m in ("flexible", "rigid")]
    if all(
        costs
    ):  # two laws x (flexible, rigid) x (uniaxial on the rectangle, Brazilian on the disc), one job at a time
        floor = (
            2
            * sum(CAMPAIGN_STEPS[spec] * st(m, 2, spec) for spec in CAMPAIGN_STEPS for m in ("flexible", "rigid"))
            / 6e4
        )
        rows.append(
            (
                f"Table-1 campaign < {CAMPAIGN_TARGET_MIN:g} min on 2 cores",
                f"≥ {floor:.1f} min (the four sets' uniaxial and Brazilian tests alone, at the 2-thread step costs)",
                floor < CAMPAIGN_TARGET_MIN,
            )
        )
    return rows


def tables(res):
    """The measured block: the tables of the results in folder `res`."""
    r = _load(res)
    steps, jc, ref, bare, spin, compare = r["steps"], r["jc"], r["ref"], r["bare"], r["spin"], r["compare"]
    targets = _targets(r)
    judged = [t for t in targets if t[2] is not None]
    missed = [t[0] for t in judged if not t[2]]
    out = [
        f"Measured with `bench/run.sh` on {r['machine']}. Medians over timed blocks of steps "
        f"(min–max in brackets), the fastest of {r['rounds']} round-robin rounds per configuration (the host is shared and its "
        "speed drifts by tens of % over minutes); ns per cell-step = step time / cells, per node-step = step time / nodes (flexible cells).",
        "",
    ]
    if judged:
        out += [
            f"**Targets met: {len(judged) - len(missed)} of {len(judged)}**"
            + (f" (not met: {'; '.join(missed)})." if missed else "."),
            "",
        ]
    out += [
        "### Step cost",
        "",
        "| model | specimen | cells | nodes | contacts | 1 thread ms/step | 2 threads ms/step | speed-up | ns/cell-step | ns/node-step |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for spec in ("rect", "disc"):
        for m in MODELS:
            a, b = steps.get((m, spec, 1)), steps.get((m, spec, 2))
            if not a:
                continue
            t1 = a["ms_per_step_median"]
            sp = f"{t1 / b['ms_per_step_median']:.2f}" if b else "–"
            node = f"{1e6 * t1 / a['nodes']:.0f}" if a["nodes"] else "–"
            out.append(
                f"| {m} | {spec} | {a['cells']} | {a['nodes']} | {a['contacts']} | {_ms(a)} | {_ms(b) if b else '–'} | {sp} | "
                f"{1e6 * t1 / a['cells']:.0f} | {node} |"
            )
    out.append("")
    passive = {
        "rigid": steps.get(("rigid", "rect", 2)),
        "flexible": steps.get(("flexible", "rect", 2)),
        "jcfpm": jc.get(2),
    }
    passive = {k: v["ms_per_step_median"] for k, v in passive.items() if v}
    if ref.get(2):
        passive["kernel"] = ref[2][0]
    if spin:
        wait = r["wait"]
        out += [
            "### Threads: libgomp's wait policy (2 threads, rect)",
            "",
            f"The tables here ran with OMP_WAIT_POLICY={wait} (build/bin/yade sets passive unless the variable is set). "
            "With spinning threads (active; libgomp's default spins too) whichever thread wakes first takes the first "
            "chunk of YADE's InteractionLoop (guided schedule), so the contacts of a step and the cells of VgcmIntegrator "
            "(static schedule) run on different cores at random.",
            "",
            f"| step | {wait} ms/step | active (spinning) ms/step | active / {wait} |",
            "|---|---|---|---|",
        ]
        for k, label in (
            ("rigid", "VGCM rigid"),
            ("flexible", "VGCM flexible"),
            ("jcfpm", "JCFpm"),
            ("kernel", "reference kernel"),
        ):
            if k in spin and k in passive:
                out.append(f"| {label} | {passive[k]:.3f} | {spin[k]:.3f} | {spin[k] / passive[k]:.2f} |")
        out.append("")
    if jc:
        out += [
            "### Peer: YADE's JCFpm (bench/jcfpm.py)",
            "",
            "| threads | particles | bonds | ms/step | ns/particle-step |",
            "|---|---|---|---|---|",
        ]
        for t in sorted(jc):
            d = jc[t]
            out.append(f"| {t} | {d['particles']} | {d['bonds']} | {_ms(d)} | {d['ns_per_particle_step']:.0f} |")
        out.append("")
    if ref:
        out += [
            "### Flat-array reference kernel (bench/ref/kernel.cpp, same flexible-step math, no YADE)",
            "",
            "The kernel computes what the YADE step computes: the motion and the diagnostics of the stability guard "
            "and the unbalanced force (energies, |F| per point, free node forces, stresses; tests/test_ref_kernel.py "
            "finds YADE's numbers). *Motion only* is the same kernel built with `-DVGCM_REF_BARE`."
            + (f" Built with `{r['kernel_cxx']} bench/ref/kernel.cpp`." if r["kernel_cxx"] else ""),
            "",
            "| threads | kernel ms/step | motion only ms/step | diagnostics' share | YADE flexible / kernel | YADE flexible / motion only |",
            "|---|---|---|---|---|---|",
        ]
        for t in sorted(ref):
            y = steps.get(("flexible", "rect", t))
            b = bare.get(t)
            ratio = f"{y['ms_per_step_median'] / ref[t][0]:.2f}" if y else "–"
            rb = f"{y['ms_per_step_median'] / b[0]:.2f}" if y and b else "–"
            share = f"{1 - b[0] / ref[t][0]:.0%}" if b else "–"
            bt = f"{b[0]:.3f} ({b[1]:.3f}–{b[2]:.3f})" if b else "–"
            out.append(f"| {t} | {ref[t][0]:.3f} ({ref[t][1]:.3f}–{ref[t][2]:.3f}) | {bt} | {share} | {ratio} | {rb} |")
        out += [
            "",
            "Agreement (bench/ref/check.py): "
            + "; ".join(l.replace("check: ", "") for l in r["check"].splitlines()[-2:]),
            "",
        ]
    if compare:
        out += [
            "### Ratios in one process (bench/compare.py: JCFpm, the VGCM scenes and the reference kernel stepped in alternating blocks)",
            "",
            "| threads | JCFpm ms/step | rigid ms/step | flexible ms/step | kernel ms/step | rigid / JCFpm | flexible / JCFpm | flexible / rigid | flexible / kernel |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        r3 = lambda v: f"{v[0]:.2f} ({v[1]:.2f}–{v[2]:.2f})"
        for t in sorted(compare):
            d = compare[t]
            ms = d["ms_per_step"]
            k = f"{ms['kernel'][0]:.3f}" if "kernel" in ms else "–"
            fk = r3(d["flexible_over_kernel"]) if "flexible_over_kernel" in d else "–"
            out.append(
                f"| {t} | {ms['jcfpm'][0]:.3f} | {ms['rigid'][0]:.3f} | {ms['flexible'][0]:.3f} | {k} | "
                f"{r3(d['ratio_to_jcfpm']['rigid'])} | {r3(d['ratio_to_jcfpm']['flexible'])} | {r3(d['flexible_over_rigid'])} | {fk} |"
            )
        out += [
            "",
            f"Medians over {compare[min(compare)]['rounds']} rounds of {compare[min(compare)]['steps']} steps per scene "
            "(min–max of the per-round ratios in brackets).",
            "",
        ]
    if r["order"]:
        out += [
            "### Cell numbering (bench/order.py: the same circles numbered along the Morton curve and at random, one process)",
            "",
            "| threads | model | cells | Morton ms/step | random ms/step | random / Morton | median neighbour id gap (Morton, random) |",
            "|---|---|---|---|---|---|---|",
        ]
        for t in sorted(r["order"]):
            d = r["order"][t]
            q, g = d["random_over_morton"], d["median_id_gap"]
            out.append(
                f"| {t} | {d['model']} | {d['cells']} | {d['ms_per_step']['morton']:.3f} | {d['ms_per_step']['random']:.3f} | "
                f"{q[0]:.2f} ({q[1]:.2f}–{q[2]:.2f}) | {g['morton']:g}, {g['random']:g} |"
            )
        out.append("")
    if r["footprint"]:
        out += [
            "### YADE / kernel against the specimen size (bench/footprint.py, 1 thread, one process)",
            "",
            "| specimen | cells | contacts | heap [MB] | built [B/cell] | first step [B/cell] | YADE ns/cell-step | "
            "kernel ns/cell-step | YADE / kernel |",
            "|---|---|---|---|---|---|---|---|---|",
        ]
        for f in r["footprint"]["rows"]:
            out.append(
                f"| {f['width'] * 1e3:g} × {f['height'] * 1e3:g} mm | {f['cells']} | {f['contacts']} | {f['heap_mb']:.1f} | "
                f"{f['heap_bytes_per_cell']:.0f} | {f['heap_first_step_per_cell']:.0f} | {f['yade_ns_per_cell']:.0f} | "
                f"{f['kernel_ns_per_cell']:.0f} | {f['ratio'][0]:.2f} ({f['ratio'][1]:.2f}–{f['ratio'][2]:.2f}) |"
            )
        out += [
            "",
            "Heap: bytes in use (glibc) added by building the scene (bodies, states, shapes with their node arrays, "
            "interactions with their geometry and springs) and by its first step (collider boxes and lists, the "
            "integrator's per-cell contact lists and triangle data). The ratio grows once the heap of a scene "
            "outgrows the L3 cache (machine line above): the kernel's flat arrays of the same scene take a fraction "
            "of it.",
            "",
        ]
    if targets:
        out += ["### Targets", "", "| target | measured | met |", "|---|---|---|"]
        out += [f"| {a} | {b} | {'–' if c is None else ('yes' if c else '**no**')} |" for a, b, c in targets]
        out.append("")
    growth = r["growth"]
    if growth:
        where = (
            f"; measured on {r['growth_machine']}"
            if r["growth_machine"] and r["growth_machine"] != r["machine"]
            else ""
        )
        out += [
            f"### Growth: whole uniaxial test ({growth['model']}, rate {growth['rate']:.4g} m/step, bench/growth.py{where})",
            "",
            "| cells | steps | wall [s] | ms/step | σ_c [MPa] |",
            "|---|---|---|---|---|",
        ]
        for g in growth["rows"]:
            out.append(
                f"| {g['cells']} | {g['steps']} | {g['wall_s']:.1f} | {g['ms_per_step']:.3f} | {g['sigma_c'] / 1e6:.1f} |"
            )
        out += [
            "",
            f"Fit: time ∝ N^{growth['exponent_time']:.2f}, step cost ∝ N^{growth['exponent_step']:.2f}, "
            f"steps ∝ N^{growth['exponent_steps']:.2f}.",
            "",
        ]
    return "\n".join(out)


def _block(text):
    """The measured block of a page (markers included), or None."""
    m = re.search(re.escape(BEGIN) + ".*?" + re.escape(END), text, flags=re.S)
    return m[0] if m else None


def page(block):
    """The template with `block` (the measured block, markers included) in place of its markers."""
    template = _read(TEMPLATE)
    if _block(template) is None:
        raise SystemExit(f"report: {TEMPLATE} lacks the markers {BEGIN} {END}")
    return re.sub(re.escape(BEGIN) + ".*?" + re.escape(END), lambda _: block, template, flags=re.S)


def main(argv):
    if argv[:1] == ["--run-info"]:
        print(
            json.dumps(
                {
                    "machine": machine(),
                    "wait_policy": os.environ.get("OMP_WAIT_POLICY", ""),
                    "kernel_cxx": os.environ.get("VGCM_KERNEL_CXX", ""),
                }
            )
        )
        return
    if len(argv) != 2:
        raise SystemExit(__doc__)
    src, doc = argv
    if src == "--keep":
        block = _block(_read(doc)) if os.path.exists(doc) else None
        if block is None:
            raise SystemExit(f"report: {doc} has no measured block to keep; run bench/run.sh")
    else:
        if not os.path.isdir(src):
            raise SystemExit(f"report: no results folder {src!r}; run bench/run.sh")
        block = f"{BEGIN}\n{tables(src)}\n{END}"
    os.makedirs(os.path.dirname(os.path.abspath(doc)), exist_ok=True)
    with open(doc, "w") as f:
        f.write(page(block))
    print(f"report: {doc}")


if __name__ == "__main__":
    main(sys.argv[1:])
