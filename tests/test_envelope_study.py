# SPDX-License-Identifier: GPL-2.0-or-later
"""The envelope-shape table (studies.envelope_study) on synthetic biaxial runs: the peak read from the JSON,
the cracks and circle contacts in the peak's row, the cracking onset, the slopes between confinements."""

import csv
import json
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # the studies package
from studies import envelope_study as S  # noqa: E402

LOADING = dict(peak_drop=0.05, ramp_steps=100, sample_every=20)


def write_run(folder, s3, q_peak, e_peak, cracks_peak, circles=None):
    """A biaxial run: q = E eps up to the peak (E = q_peak/e_peak), then down to 0.6 q_peak at 1.2 e_peak;
    cracks grow as (eps/e_peak)^4 x cracks_peak (tensile 3/4, shear 1/4)."""
    folder.mkdir(parents=True)
    eps = np.r_[np.linspace(0, e_peak, 101), np.linspace(e_peak, 1.2 * e_peak, 21)[1:]]
    q = np.where(eps <= e_peak, q_peak * eps / e_peak, q_peak * (1 - 0.4 * (eps - e_peak) / (0.2 * e_peak)))
    n = np.round(cracks_peak * np.minimum(eps / e_peak, 1.2) ** 4)
    cols = {
        "eps_a": eps,
        "load": q,
        "sigma_a": q + s3,
        "cracks_tensile": np.round(0.75 * n),
        "cracks_shear": n - np.round(0.75 * n),
    }
    if circles is not None:
        cols["circle_contacts"] = np.full(len(eps), circles)
    with open(folder / "biaxial.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        w.writerows(zip(*cols.values()))
    (folder / "biaxial.json").write_text(
        json.dumps(
            {
                "confinement": s3,
                "peak_deviator": q_peak,
                "peak_strain": e_peak,
                "loading": LOADING,
                "steps": 1000,
                "stop": "load below 0.7 x peak",
                "params": {"confinement": s3},
            }
        )
    )


def test_rows_and_slopes(tmp_path):
    for s3, q, e in ((0, 130e6, 5e-3), (10e6, 170e6, 7e-3), (30e6, 290e6, 12e-3)):
        write_run(tmp_path / "default" / f"biaxial-{s3 / 1e6:g}", s3, q, e, 4000, circles=3)
    g = S.collect(str(tmp_path))
    rows = g["default"]
    assert [r["sigma3"] for r in rows] == [0, 10e6, 30e6]
    r = rows[1]
    assert r["sigma1"] == pytest.approx(180e6) and r["peak_strain"] == 7e-3
    assert (r["cracks_tensile"], r["cracks_shear"]) == (3000, 1000) and r["circle_contacts"] == 3
    # onset: cracks reach 10 % of 4000 where (eps/e_p)^4 >= 0.1, eps >= 0.1^0.25 e_p = 0.5623 e_p -> sample 57 of 100
    assert r["onset_sigma1"] == pytest.approx(10e6 + 170e6 * 0.57, rel=1e-9)
    # post-peak: 0.7 q_p at eps = e_p (1 + 0.3 * 0.2 / 0.4)
    assert r["post_peak"] == pytest.approx(0.15, rel=1e-6)
    sl = S.slopes(rows)
    assert [k for _, _, k in sl] == pytest.approx([(180 - 130) / 10, (320 - 180) / 20])
    text = S.table(g)
    assert "| default | 10 | 180.0 | 7.00 | 0.150 | 3000/1000 |" in text and "| default | 10–30 | 7.00 |" in text


def test_missing_circle_column_reads_none(tmp_path):
    write_run(tmp_path / "v" / "biaxial-20", 20e6, 200e6, 1e-2, 100)
    (r,) = S.collect(str(tmp_path))["v"]
    assert r["circle_contacts"] is None and "| – |" in S.table({"v": [r]})
