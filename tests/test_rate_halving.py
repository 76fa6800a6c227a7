# SPDX-License-Identifier: GPL-2.0-or-later
"""bench/rate_halving.py: the constant-rate strengths a factor 2 apart in rate, each against its case's bracket
(docs/studies/reference.md, "Halving the rate"), on a synthetic case and on the committed reference."""

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "bench"))
import rate_halving  # noqa: E402
import reference  # noqa: E402

R64, R128, R256, R512 = (6.25e-7 / n for n in (64, 128, 256, 512))


def _case(test="uniaxial", **kw):
    c = {
        "case": f"{test}-flexible-brittle-s9",
        "test": test,
        "bracket": {"lower": 98e6, "upper": 100e6},
        "base": {"status": "ok", "rate": R128, "strength": 100e6},
        "runs": [
            {"status": "ok", "control": "constant", "rate": R64, "strength": 103e6},
            {"status": "ok", "control": "constant", "rate": R64, "strength": 999e6},  # a second run of a rate
            {"status": "ok", "control": "adaptive", "rate": R256, "strength": 99e6},  # not constant
            {"status": "failed", "control": "constant", "rate": R256},
            {"status": "ok", "control": "constant", "rate": R512, "strength": 98.5e6},  # 1/128 -> 1/512: no pair
        ],
    }
    c.update(kw)
    return c


def test_pairs_a_factor_two_apart_against_the_bracket():
    (h,) = rate_halving.halvings(_case())
    assert (h["fast"], h["slow"]) == (R64, R128) and (h["s_fast"], h["s_slow"]) == (103e6, 100e6)
    assert h["change"] == pytest.approx(100 / 103 - 1)
    assert h["e_fast"] == pytest.approx(0.03) and h["e_slow"] == 0.0
    assert h["slow_run"] == "base" and h["at_upper"]
    # a slower run below the upper end, and a faster run below the bracket
    c = _case(bracket={"lower": 101e6, "upper": 102e6})
    (h,) = rate_halving.halvings(c)
    assert h["e_fast"] == pytest.approx(1 / 102) and h["e_slow"] == pytest.approx(-1 / 101) and not h["at_upper"]
    c["runs"][0]["strength"] = 95e6
    (h,) = rate_halving.halvings(c)
    assert h["change"] == pytest.approx(100 / 95 - 1) and h["e_fast"] == pytest.approx(95 / 101 - 1)


def test_no_pair_no_bracket_no_row():
    tension = _case("tension", base={"status": "ok", "rate": R512, "strength": 100e6})
    tension["runs"] = tension["runs"][:1]  # 1/64 and the base at 1/512: three halvings apart
    assert rate_halving.halvings(tension) == []
    assert rate_halving.halvings(_case(bracket=None)) == []
    assert rate_halving.halvings(_case(bracket={"lower": None, "upper": 100e6})) == []


def test_tables_of_a_synthetic_case():
    cases = [_case("brazilian"), _case()]
    t = rate_halving.table(cases).splitlines()
    assert len(t) == 4 and t[2].startswith("| uniaxial-") and t[3].startswith("| brazilian-")  # uniaxial first
    assert "| 1/64 → 1/128 | 103.00 → 100.00 | -2.91 % | +3.00 % → +0.00 % | 98.00–100.00 | base, its peak" in t[2]
    s = rate_halving.summary(cases).splitlines()
    assert s[2] == "| uniaxial | 1/64 → 1/128 | 1 | 1 | -2.91 % to -2.91 % | +3.00 % to +3.00 % | +0.00 % to +0.00 % |"


def test_the_committed_reference():
    """The main job's case (uniaxial, flexible brittle, seed 1): 133.09 MPa at 1/64 is +4.34 % above its bracket
    (bench/reference/uniaxial-flexible-brittle-s1.json), 129.27 at 1/128 still +1.34 %, 128.60 at 1/256 +0.82 %."""
    cases = reference.load_cases()
    main = next(c for c in cases if c["case"] == "uniaxial-flexible-brittle-s1")
    const64 = next(r for r in main["runs"] if r["control"] == "constant" and r["rate"] == R64)
    assert round(100 * const64["error_vs_bracket"], 2) == 4.34
    h64, h128 = rate_halving.halvings(main)
    assert round(100 * h64["e_fast"], 2) == 4.34 and round(100 * h64["e_slow"], 2) == 1.34
    assert round(100 * h64["change"], 2) == -2.88 and h64["slow_run"] == "base" and not h64["at_upper"]
    assert (h128["fast"], h128["slow"]) == (R128, R256) and round(100 * h128["e_slow"], 2) == 0.82
    t = rate_halving.table(cases)
    assert (
        "| uniaxial-flexible-brittle-s1 | 1/64 → 1/128 | 133.09 → 129.27 | -2.88 % | +4.34 % → +1.34 % | "
        "126.92–127.56 | base |" in t
    )
    # every uniaxial and Brazilian case of seeds 1-4 and the eight biaxial ones have a pair; direct tension none
    n = {test: sum(c["test"] == test for c, _ in rate_halving.rows(cases)) for test in rate_halving.TESTS}
    assert n["uniaxial"] >= 16 + 4 and n["brazilian"] >= 16 and n["biaxial"] >= 8 and n["tension"] == 0
    # the faster rate can read below the bracket: halving then raises the strength
    rigid = next(h for c, h in rate_halving.rows(cases) if c["case"] == "brazilian-rigid-brittle-s1")
    assert rigid["e_fast"] < -0.04 and rigid["change"] > 0.05


def test_the_page_shows_the_tool_s_tables():
    """docs/studies/reference.md, "Halving the rate": its two tables are those of bench/rate_halving.py over the
    cases it names (a case added to bench/reference/ later needs the page regenerated to appear there)."""
    page = (ROOT / "docs" / "studies" / "reference.md").read_text()
    section = page[page.index("## Halving the rate\n") :]
    lines = [ln for ln in section.splitlines() if ln.startswith("|")]
    cases = reference.load_cases()
    shown = {ln.split("|")[1].strip() for ln in lines} & {c["case"] for c in cases}
    assert "uniaxial-flexible-brittle-s1" in shown and len(shown) >= 40
    mine = [c for c in cases if c["case"] in shown]
    expected = rate_halving.summary(mine).splitlines() + rate_halving.table(mine).splitlines()
    assert lines == expected, "regenerate the section: python3 bench/rate_halving.py"
