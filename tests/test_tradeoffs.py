# SPDX-License-Identifier: GPL-2.0-or-later
"""The speed/accuracy study (the studies package; docs/studies/tradeoffs-*.md): the analysis and its pages on synthetic
results, the tables, the committed pages against their templates, the scripts under a plain interpreter, and the
mixed scene of the `flexible_band` parameter (validation; the command-line path on small specimens)."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import vgcm
from vgcm import config, lab
from vgcm.material import FE_DEFAULTS

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # the studies package
from studies import sweeps  # noqa: E402
from studies import tradeoffs as T  # noqa: E402
from studies import tradeoffs_check as Check  # noqa: E402
from studies import tradeoffs_page as Doc  # noqa: E402
from studies.templates import fill  # noqa: E402

BUILD = Path(os.environ.get("VGCM_BUILD_DIR", ROOT / "build"))
YADE = BUILD / "bin" / "yade"
SMALL = [
    "width=0.02",
    "height=0.04",
    "diameter=0.03",
    "progress=0",
    "vtk=False",
    "plots=False",
    "rate=3.90625e-8",
    "ramp_steps=200",
    "sample_every=5",
    "max_steps=1500",
]
BASE = dict(
    T.SETUPS["reduced"]["base"],
    law="brittle",
    porosity=0.1,
    modulus_range=[0.05, 0.25],
    ramp_steps=1000,
    peak_drop=0.05,
    stop_fraction=0.7,
    post_peak_strain=1.5,
    max_strain=0.02,
    sample_every=20,
    plots=False,
    vtk=False,
)


def _write(folder, name, seed, params, uni, bra, spec_time=1.0):
    """Synthetic OUT folder: uniaxial.json (E, nu, sigma_c, run time) and brazilian.json (sigma_t,ind, run time);
    params['rate'] is the factor on each test's default rate."""
    d = folder / name
    d.mkdir(parents=True)
    f = params.pop("rate", 1.0)
    p = dict(BASE, **params, seed=seed, OUT=str(d))
    pu, pb = (dict(p, rate=f * T.RATES[t]) for t in ("uniaxial", "brazilian"))
    E, nu, sc, tu = uni
    st, tb = bra
    (d / "uniaxial.json").write_text(
        json.dumps(
            dict(
                test="uniaxial",
                params=pu,
                E=E,
                nu=nu,
                peak_stress=sc,
                steps=1000,
                cells=400,
                flexible_cells=400,
                wall_time_s=tu + spec_time,
                specimen_time_s=spec_time,
            )
        )
    )
    (d / "brazilian.json").write_text(
        json.dumps(
            dict(
                test="brazilian",
                params=pb,
                tensile_strength_indirect=st,
                peak_stress=st,
                steps=500,
                cells=160,
                flexible_cells=160,
                wall_time_s=tb + spec_time,
                specimen_time_s=spec_time,
            )
        )
    )


@pytest.fixture
def batch(tmp_path):
    """Baseline (seeds 1-3), damping 0.9 (seeds 1-3, stronger), rate x1/4 (seed 1 only), a folder misnamed."""
    f = tmp_path / "runs"
    for s, (E, nu, sc, st) in zip(
        (1, 2, 3), ((24e9, 0.22, 100e6, 8e6), (25e9, 0.24, 110e6, 9e6), (26e9, 0.26, 120e6, 10e6))
    ):
        _write(f, f"baseline-s{s}", s, {}, (E, nu, sc, 10.0 + s), (st, 2.0))
        _write(f, f"damping-0.9-s{s}", s, {"damping": 0.9}, (E, nu, sc * 1.5, 10.0 + s), (st * 1.5, 2.0))
    _write(f, "rate-x0.25-s1", 1, {"rate": 0.25}, (24e9, 0.22, 90e6, 160.0), (7e6, 32.0))
    _write(f, "whatever-s2", 2, {"points": 5}, (30e9, 0.2, 100e6, 20.0), (9e6, 4.0))  # classified by params
    return f


def test_means_spreads_and_changes(batch):
    a = T.Analysis(T.load(batch))
    assert a.setup == "reduced"
    b = a.base
    assert b["E"][0] == pytest.approx(25e9) and b["E"][1] == pytest.approx(1e9) and b["E"][2] == 3  # sample std, ddof 1
    assert b["nu"][1] == pytest.approx(0.02)
    assert b["uniaxial"]["time"][0] == pytest.approx(12.0)  # wall - specimen time, mean of 11, 12, 13
    damp = {r["value"]: r for r in a.knobs["damping"]}
    assert set(damp) == {(0.3,), (0.5,), (0.7,), (0.9,)} and damp[(0.7,)]["baseline"]
    s = damp[(0.9,)]["stats"]
    assert s["peak_stress"][0] == pytest.approx(165e6) and s["peak_stress"][1] == pytest.approx(15e6)
    pct, resolved = T.change(s["peak_stress"], b["peak_stress"])
    assert pct == pytest.approx(50.0) and resolved  # 55 MPa > 2 sqrt((15^2 + 10^2)/3) = 20.8 MPa
    assert T.change(s["E"], b["E"]) == (pytest.approx(0.0), False)
    assert T.cost(s) / T.cost(b) == pytest.approx(1.0)
    rate = {r["value"]: r for r in a.knobs["rate"]}
    slow = rate[(0.25,)]["stats"]  # U 1/256, B 1/1024: one factor for both tests
    assert slow["uniaxial"]["n"] == 1 and slow["E"][1] is None
    assert T.cost(slow) / T.cost(b) == pytest.approx(192.0 / 14.0)
    assert T.change(slow["tensile_strength_indirect"], b["tensile_strength_indirect"])[0] == pytest.approx(
        -22.2222, rel=1e-4
    )
    pts = {r["value"]: r for r in a.knobs["points"]}
    assert pts[(5,)]["stats"]["E"][0] == pytest.approx(30e9)  # the misnamed folder: its params say points 5
    assert [r["value"][0] for r in a.knobs["rate"]] == [4.0, 1.0, 0.5, 0.25]
    assert a.rates == {"uniaxial": T.SOURCE_RATE / 64, "brazilian": T.SOURCE_RATE / 256}


def test_recommendations_from_the_numbers(batch):
    a = T.Analysis(T.load(batch))
    # damping: reference = the slowest rate (sigma_c 90, sigma_t 7 MPa, E 24 GPa, nu 0.22, one seed);
    # baseline: largest change sigma_t,ind 9 vs 7 (+28.6 %); damping 0.9: 13.5 vs 7 (+92.9 %)
    r, e, ratio, ok = a.pick("damping", 50.0)
    assert r["value"] == (0.7,) and e == pytest.approx(100 * 2 / 7) and ok and ratio == pytest.approx(1.0)
    r, e, ratio, ok = a.pick("damping", 2.0)
    assert r["value"] == (0.7,) and not ok  # none within 2 %: the closest
    # rate: the cheaper baseline (x1) is within 30 % of the slowest rate, the x1/4 run itself is exact
    assert a.pick("rate", 30.0)[0]["value"] == (1.0,)
    r, e, ratio, ok = a.pick("rate", 2.0)
    assert r["value"] == (0.25,) and e == 0 and ok and ratio == pytest.approx(192 / 14)
    # time integration, jointly: baseline (28.6 %, 14 s), damping 0.9 (92.9 %, 14 s), rate 1/256 (0 %, 192 s)
    r, e, ratio, ok = a.pick_time(30.0)
    assert r["setting"] == {"rate": 1.0, "damping": 0.7, "mass_scaling": True} and ok
    r, e, ratio, ok = a.pick_time(2.0)
    assert r["setting"]["rate"] == 0.25 and e == 0 and ok and ratio == pytest.approx(192 / 14)
    text = Doc.document(a, "runs/x")
    assert "rate ×1/4 the default (U 1/256, B 1/1024), α = 0.7, mass scaling on" in text
    assert "25.00 ± 1.00" in text and "165.0 ± 15.0 (+50.0 %†)" in text
    assert "**missing**" in text and "**incomplete**" in text  # damping 0.3; rate 1/256 with one seed
    assert "quick screening" in text and "publication" in text


def test_missing_lines_of_the_table(batch, tmp_path):
    a = T.Analysis(T.load(batch))
    table = tmp_path / "t.txt"
    table.write_text(
        "# c\n!SCRIPT seed OUT\nscripts/uniaxial.py 1 '%s'\nscripts/brazilian.py 1 '%s'\n"
        % (batch / "baseline-s1", batch / "damping-0.3-s1")
    )
    assert Doc.missing(a, str(table)) == [f"{batch / 'damping-0.3-s1'} (brazilian)"]


def test_tables_are_generated_and_parse():
    """The committed tables are those the knob definitions give; YADE reads them: one line per (value, seed, test)."""
    from yade.utils import TableParamReader

    assert T.SOURCE_RATE == vgcm.loading.SOURCE_RATE and T.RATE == vgcm.loading.RATE
    assert T.BRAZILIAN_RATE == vgcm.loading.BRAZILIAN_RATE
    assert T.RATES == {"uniaxial": vgcm.loading.RATE, "brazilian": vgcm.loading.BRAZILIAN_RATE}
    for setup, s in T.SETUPS.items():
        path = ROOT / s["table"]
        assert path.read_text() == T.table_text(setup), (
            f"regenerate {s['table']}: python3 studies/scripts/tradeoffs.py --tables"
        )
        rows = TableParamReader(str(path)).paramDict()
        n_values = sum(len(T.knob_values(k)) - 1 for k in T.KNOBS) + 1  # the baseline once
        assert len(rows) == n_values * len(T.SEEDS) * len(T.TESTS) == 102
        outs = [(r["!SCRIPT"], r["OUT"]) for r in rows.values()]
        assert len(set(outs)) == len(outs)
        rate = {(os.path.basename(r["!SCRIPT"]), eval(r["OUT"])): eval(r["rate"]) for r in rows.values()}
        for (script, out), v in rate.items():  # each test at its default rate times the run's factor
            if script == "brazilian.py":
                assert v == pytest.approx(rate[("uniaxial.py", out)] * T.BRAZILIAN_RATE / T.RATE, rel=1e-12)
        assert rate[("uniaxial.py", s["out"] + "/baseline-s1")] == T.RATE
        for r in rows.values():
            p = {k: eval(v) for k, v in r.items() if k not in ("!SCRIPT", "description")}
            assert set(p) <= set(config.PARAMETERS)
            assert p["OUT"].startswith(s["out"] + "/")
            config.check(dict(config.PARAMETERS, **p))


@pytest.mark.parametrize("value", [0, 0.0, -0.2, 1.5, True, "0.3", float("nan"), (0.3,)])
def test_flexible_band_refused_before_any_work(monkeypatch, tmp_path, value):
    def forbidden(*a, **k):
        raise AssertionError("the specimen was generated before the input was checked")

    monkeypatch.setattr(config, "make_specimen", forbidden)
    p = dict(config.PARAMETERS, flexible_band=value, OUT=str(tmp_path / "o"))
    with pytest.raises(ValueError, match=r"flexible_band must be None .* in \(0, 1\]"):
        lab.run("uniaxial", p)


@pytest.mark.parametrize("model", ["rigid", "pcm-rigid"])
def test_flexible_band_needs_a_flexible_model(model):
    with pytest.raises(ValueError, match="flexible_band needs model='flexible'"):
        config.check(dict(config.PARAMETERS, flexible_band=0.3, model=model))


def test_flexible_mask_is_the_central_band(small):
    m = config.flexible_mask(small, dict(flexible_band=0.5, model="flexible"))
    y = small.cells["centroid"][:, 1]
    lo, hi = small.outline[:, 1].min(), small.outline[:, 1].max()
    assert m.dtype == bool and m.sum() == np.sum(np.abs(y - (lo + hi) / 2) <= 0.25 * (hi - lo))
    assert 0 < m.sum() < len(m)
    assert config.flexible_mask(small, dict(flexible_band=1.0, model="flexible")).all()
    assert config.flexible_mask(small, dict(flexible_band=None, model="flexible")) is None


@pytest.mark.parametrize("test", ["uniaxial", "brazilian"])
def test_mixed_scene_from_the_command_line(tmp_path, test):
    """`scripts/<test>.py flexible_band=0.4`: the scene has the band's flexible cells and rigid ones elsewhere."""
    cache = tmp_path / "cache"
    r = subprocess.run(
        [str(YADE), "-n", "-x", str(ROOT / "scripts" / f"{test}.py")]
        + SMALL
        + ["flexible_band=0.4", f"OUT={tmp_path}/o", f"assembly_cache={cache}", "seed=2"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    d = json.loads((tmp_path / "o" / f"{test}.json").read_text())
    (npz,) = cache.glob("*.npz")
    asm = vgcm.Assembly.load(str(npz))
    y = asm.cells["centroid"][:, 1]
    lo, hi = asm.outline[:, 1].min(), asm.outline[:, 1].max()
    expected = int(np.sum(np.abs(y - (lo + hi) / 2) <= 0.2 * (hi - lo)))
    assert d["cells"] == len(asm.cells) and d["params"]["flexible_band"] == 0.4
    assert d["flexible_cells"] == expected and 0 < expected < d["cells"]
    assert d["material"]["kn"] == pytest.approx(211.56e11)  # the flexible Table-1 set for all
    assert f"mixed scene: {expected} flexible cells" in r.stdout
    assert d["loading_time_s"] > 0 and 0 <= d["specimen_time_s"] < d["wall_time_s"]
    assert 0 <= d["specimen_cpu_s"] < d["cpu_time_s"]


def test_run_time_prefers_cpu_seconds():
    d = dict(wall_time_s=30.0, specimen_time_s=5.0)
    assert T.run_time(d) == 25.0 and T.wall_only([d])
    d.update(cpu_time_s=12.0, specimen_cpu_s=2.0)
    assert T.run_time(d) == 10.0 and not T.wall_only([d])


# ---- the recommendations checked as combined settings (studies.tradeoffs_check)

FULL = {k: T.SETUPS["full"]["base"][k] for k in ("width", "height", "diameter")}


@pytest.fixture
def one_knob(tmp_path):
    """Baseline; rigid: E +10 %, 0.4 x the time; rate x4: sigma_c +4 %, 1/4 of the time; rate x1/4 = the baseline's
    numbers (the reference of the time knobs), 4 x the time.  So: screening (15 %) = rigid at x4, calibration (5 %) =
    flexible at x4, publication (2 %) = the baseline."""
    f = tmp_path / "one-knob"
    for s in (1, 2, 3):
        E, nu, sc, st = 24e9 + 1e9 * (s - 1), 0.22 + 0.02 * (s - 1), 100e6 + 10e6 * (s - 1), 8e6 + 1e6 * (s - 1)
        _write(f, f"baseline-s{s}", s, {}, (E, nu, sc, 10.0 + s), (st, 2.0))
        _write(f, f"model-rigid-s{s}", s, {"model": "rigid"}, (E * 1.1, nu, sc, 0.4 * (10.0 + s)), (st, 0.8))
        _write(f, f"rate-x4-s{s}", s, {"rate": 4.0}, (E, nu, sc * 1.04, (10.0 + s) / 4), (st, 0.5))
        _write(f, f"rate-x0.25-s{s}", s, {"rate": 0.25}, (E, nu, sc, 4 * (10.0 + s)), (st, 8.0))
    return f


def test_combined_settings_and_their_estimates(one_knob):
    settings = Check.profile_settings(T.Analysis(T.load(one_knob)))
    names = [n for n, _, _ in settings]
    assert names == [["baseline", "publication"], ["quick screening"], ["calibration"]]
    (_, base, none), (_, scr, est_s), (_, cal, est_c) = settings
    assert none is None and base["model"] == "flexible" and base["rate"] == 1.0
    assert (scr["model"], scr["rate"], scr["points"], scr["damping"]) == ("rigid", 4.0, 3, 0.7)
    assert (cal["model"], cal["rate"]) == ("flexible", 4.0)
    assert (
        est_s["time"] == pytest.approx(0.1)
        and est_s["E"] == pytest.approx(10.0)
        and est_s["peak_stress"] == pytest.approx(4.0)
    )
    assert est_c["time"] == pytest.approx(0.25) and est_c["E"] == pytest.approx(0.0)
    text = Check.table_text(settings)
    from yade.utils import TableParamReader

    path = one_knob.parent / "check.txt"
    path.write_text(text)
    rows = TableParamReader(str(path)).paramDict()
    assert len(rows) == 3 * 2 * len(T.SEEDS) * len(T.TESTS)  # settings x sizes x seeds x tests
    for r in rows.values():
        p = {k: eval(v) for k, v in r.items() if k not in ("!SCRIPT", "description")}
        config.check(dict(config.PARAMETERS, **p))
        size, _, rest = os.path.basename(p["OUT"]).partition("-")
        assert p["width"] == T.SETUPS[size]["base"]["width"]
        if rest.startswith("screening"):
            assert p["model"] == "rigid" and p["rate"] == pytest.approx(
                4 * T.RATES[os.path.basename(r["!SCRIPT"])[:-3]]
            )


def test_combined_settings_measured_against_the_estimate(one_knob, tmp_path):
    c = tmp_path / "check"
    for s in (1, 2, 3):
        E, nu, sc, st = 24e9 + 1e9 * (s - 1), 0.22 + 0.02 * (s - 1), 100e6 + 10e6 * (s - 1), 8e6 + 1e6 * (s - 1)
        for size, extra in (("full", FULL), ("reduced", {})):
            _write(c, f"{size}-baseline-s{s}", s, dict(extra), (E, nu, sc, 10.0 + s), (st, 2.0))
            _write(
                c,
                f"{size}-screening-s{s}",
                s,
                dict(extra, model="rigid", rate=4.0),
                (E * 1.2, nu, sc, 0.15 * (10.0 + s)),
                (st, 0.3),
            )
        _write(c, f"full-calibration-s{s}", s, dict(FULL, rate=4.0), (E, nu, sc * 1.06, (10.0 + s) / 4), (st, 0.5))
        _write(c, f"reduced-calibration-s{s}", s, dict(rate=4.0, damping=0.5), (E, nu, sc, 3.0), (st, 0.5))  # stale
    text = Check.document(str(c), str(one_knob))
    full_scr = next(ln for ln in text.splitlines() if ln.startswith("| full | quick screening |"))
    assert "| 3/3 | 0.15 (0.10) |" in full_scr  # measured time ratio (one-knob estimate)
    assert "(+20.0 %†; est. +10.0 %)" in full_scr and "(+0.0 %; est. +4.0 %)" in full_scr
    full_cal = next(ln for ln in text.splitlines() if ln.startswith("| full | calibration |"))
    assert "0.25 (0.25)" in full_cal and "(+6.0 %; est. +4.0 %)" in full_cal
    stale = text.split("not their setting's")[1]
    assert "reduced-calibration-s1/" in stale and "has damping = 0.5, expected 0.7" in stale
    assert "| full | baseline / publication | 3/3 | 1 |" in text
    assert (
        "* **quick screening**, full: 0.15 × the baseline's time (estimate 0.10 ×); largest change E [GPa] +20.0 %† "
        "(estimate +10.0 %); the estimate misses most on E [GPa]: +20.0 % measured, +10.0 % estimated."
    ) in text
    # the tolerances are on the distance from the publication setting (here the baseline's)
    assert (
        "* against the publication setting, **quick screening**, full: largest change E [GPa] +20.0 %† (ν +0.0 %, "
        "σ_c [MPa] +0.0 %, σ_t,ind [MPa] +0.0 %): **outside** the 15 % of quick screening."
    ) in text
    assert (
        "**calibration**, full: largest change σ_c [MPa] +6.0 %" in text
        and "**outside** the 5 % of calibration" in text
    )
    assert "**quick screening**, reduced: largest change E [GPa] +20.0 %†" in text
    assert Check.page_of("runs/tradeoffs/") == "docs/studies/tradeoffs-full.md" and Check.page_of(str(one_knob)) == str(
        one_knob
    )


# ---- the committed pages, the scripts, the sweeps


def _block(text, start):
    b = text[text.index(start) :]
    return b[: b.index("\n\n")]


def _page_fields(text):
    """The measured parts of a committed trade-off page: what Doc.measured makes from the runs."""
    m = re.search(r"This page: \*\*(.*?)\*\* \((the (\w+) table)\), (.*)\.\n", text)
    base = re.search(
        r"Baseline \(the Table-1 default\): (.*), flexible cells everywhere, each test .* specimen (.*)\.\n", text
    )
    rec = text[text.index("## Recommendations") :]
    return dict(
        folder=m[1],
        setup_text=m[2],
        runs_text=m[4],
        page_cmd=Doc.regenerate_cmd(m[3]),
        wall_note=re.search(r"\(from the repository root(.*)\):\n", text)[1],
        baseline=base[1],
        specimen=base[2],
        results=text[text.index("## Baseline\n") : text.index("## What the numbers say") - 1],
        findings=text[text.index("## What the numbers say\n\n") + 25 : text.index("\n\n## Recommendations")],
        in_short=re.search(r"^\*\*In short\*\*.*$", rec, re.M)[0],
        per_knob=_block(rec, "| knob | reference |"),
        combined=_block(rec, "| profile |"),
        flagged="\n(!) no measured value within the tolerance: the closest one." if "\n(!) no measured" in rec else "",
        appendix=text[text.index("(no †).\n\n") + 9 : text.index("_Generated by")],
    )


@pytest.mark.parametrize("setup", sorted(T.SETUPS))
def test_committed_pages_follow_the_template(setup):
    """The committed trade-off pages are the template filled with their measured parts (the runs are not in the
    repository: the measured parts are read back from the page)."""
    text = (ROOT / T.SETUPS[setup]["page"]).read_text()
    assert f"the {setup} table" in text
    assert Doc.render(_page_fields(text)) == text, (
        "regenerate the page: python3 studies/scripts/tradeoffs.py ... (its docstring)"
    )


def test_committed_check_page_follows_the_template():
    text = (ROOT / Check.PAGE).read_text()
    check, source = re.search(rf"python3 studies/scripts/tradeoffs_check.py (\S+) {Check.PAGE} (\S+)\n", text).groups()
    fields = dict(
        source=source,
        check=check,
        batch_table=Check.TABLE,
        page=Check.PAGE,
        source_page=Check.page_of(source),
        reduced=Check.specimen("reduced"),
        full=Check.specimen("full"),
        seeds=", ".join(map(str, T.SEEDS)),
        settings="\n".join(ln for ln in text.splitlines() if re.match(r"\* \*\*[^*]+\*\*: ", ln)),
        results=_block(text, "| size | setting |"),
        problems="",
        reading=text[text.index("## What the check says\n\n") + 24 : text.index("\n\n_Generated")],
    )
    assert fill("tradeoffs-check.md", fields) == text


def test_studies_need_neither_numpy_nor_yade():
    code = (
        "import sys; sys.path[:0] = ['.', 'py']; import studies.tradeoffs_page, studies.tradeoffs_check, "
        "studies.tables, studies.sweeps, vgcm.results; "
        "bad = [m for m in ('numpy', 'yade', 'matplotlib') if m in sys.modules]; assert not bad, bad"
    )
    r = subprocess.run([sys.executable, "-S", "-c", code], cwd=ROOT, capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr


def _plain(script, *args, cwd, folder="studies/scripts"):
    """Run a script of `folder` under python3 -S: the standard library only (no site-packages, so no numpy, no
    YADE)."""
    r = subprocess.run(
        [sys.executable, "-S", str(ROOT / folder / script), *map(str, args)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    return r.stdout


def test_study_scripts_write_the_tables_and_pages(batch, one_knob, tmp_path):
    """The tables, the check table, the rate table and the summary under python3 -S (the standard library only);
    the trade-off page under YADE."""
    (tmp_path / "scripts" / "tables").mkdir(parents=True)
    out = _plain("tradeoffs.py", "--tables", cwd=tmp_path)
    for s in T.SETUPS.values():
        assert f"wrote {s['table']} (102 lines)" in out
        assert (tmp_path / s["table"]).read_text() == (ROOT / s["table"]).read_text()
    table = ROOT / T.SETUPS["reduced"]["table"]
    r = subprocess.run(  # the page quotes the Table-1 K_n, the plugin's: under YADE
        [str(YADE), "-n", "-x", str(ROOT / "studies" / "scripts" / "tradeoffs.py"), batch, tmp_path / "page.md"]
        + ["--table", table],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    assert (tmp_path / "page.md").read_text() == Doc.document(T.Analysis(T.load(batch)), str(batch), str(table))
    _plain("tradeoffs_check.py", "--table", one_knob, cwd=tmp_path)
    settings = Check.profile_settings(T.Analysis(T.load(one_knob)))
    assert (tmp_path / Check.TABLE).read_text() == Check.table_text(settings, str(one_knob))
    assert "| brazilian | 1/256 | 3 |" in _plain("rate_table.py", batch, cwd=tmp_path)
    assert (batch / "rates.md").exists()
    _plain("summarize.py", batch, cwd=tmp_path, folder="scripts")
    assert len((batch / "summary.md").read_text().splitlines()) == 2 + 16  # 8 folders, two tests each


def test_sweeps_take_the_table1_defaults(tmp_path):
    """A sweep series holds the runs of a model whose other two micro-parameters are the defaults."""
    kn, eta = (vgcm.TABLE1["rigid-brittle"][k] for k in ("kn", "eta"))
    nu_fe = FE_DEFAULTS["fe_poisson"]
    runs = [
        dict(params=dict(model="rigid", OUT=f"r{i}"), material=dict(kn=k, eta=e, fe_poisson=nu_fe), E=20e9 + i, nu=0.2)
        for i, (k, e) in enumerate([(kn, eta), (2 * kn, eta), (kn, 0.5), (2 * kn, 0.5)])
    ]
    assert [x for x, _, _ in sweeps.series(runs, "rigid", "kn")] == [kn, 2 * kn]
    assert [x for x, _, _ in sweeps.series(runs, "rigid", "eta")] == [eta, 0.5]
    assert sweeps.series(runs, "flexible", "kn") == []
    for i, d in enumerate(runs):
        (tmp_path / f"r{i}").mkdir()
        (tmp_path / f"r{i}" / "uniaxial.json").write_text(json.dumps(d))
    pngs, table = sweeps.write(str(tmp_path))
    assert [os.path.basename(p) for p in pngs] == ["sweep_kn.png", "sweep_eta.png", "sweep_nufe.png"]
    assert all(os.path.getsize(p) > 0 for p in pngs) and len(table.splitlines()) == 2 + len(runs)
