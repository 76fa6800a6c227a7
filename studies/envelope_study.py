# SPDX-License-Identifier: GPL-2.0-or-later
"""The shape of a strength envelope from a folder of biaxial runs (docs/studies/envelope-convexity.md):
per run the peak, its strain, the cracks and circle contacts at the peak, and the stress at which
the cracking starts; per pair of neighbouring confinements the slope of the envelope.

    yade -n -x studies/scripts/envelope_study.py runs/envelope-convexity     -> runs/envelope-convexity/envelope.md

A run is OUT/biaxial.json with OUT/biaxial.csv (columns eps_a, load = sigma_a - p, sigma_a,
cracks_tensile, cracks_shear, optionally circle_contacts); runs are grouped by the folder that
holds their OUT folders (one variant per group)."""

import glob
import json
import os
from types import SimpleNamespace

from vgcm.loading import peak_skip
from vgcm.macro import post_peak_ratio
from vgcm.results import read_curves

#: the cracking onset: the first sample whose crack count reaches this fraction of the count at the peak
ONSET_FRACTION = 0.1


def run_row(json_path, onset_fraction=ONSET_FRACTION):
    """The measures of one biaxial run (a dict; sigma in Pa): sigma3, sigma1 (peak), peak_strain,
    post_peak (vgcm.macro.post_peak_ratio), cracks_tensile/cracks_shear at the peak, onset_sigma1 (the
    axial stress where the cracks first reach onset_fraction of their number at the peak), onset_ratio
    (onset_sigma1 / sigma1), circle_contacts at the peak (None if not recorded), steps, stop."""
    with open(json_path) as f:
        d = json.load(f)
    c = read_curves(os.path.splitext(json_path)[0] + ".csv")
    lo = d["loading"]  # the run's Loading: its peak rule
    s3 = float(d.get("confinement", d["params"].get("confinement", 0.0)))
    q, e = d["peak_deviator"], d["peak_strain"]  # the lab test's first peak (vgcm.macro.peak)
    i = min(range(len(c["load"])), key=lambda k: abs(c["eps_a"][k] - e) + abs(c["load"][k] - q) / max(abs(q), 1.0))
    cracks = [a + b for a, b in zip(c["cracks_tensile"], c["cracks_shear"])]
    target = onset_fraction * cracks[i]
    j = next(k for k in range(i + 1) if cracks[k] >= target) if cracks[i] > 0 else i
    return {
        "path": json_path,
        "sigma3": s3,
        "sigma1": q + s3,
        "peak_strain": e,
        "post_peak": post_peak_ratio(
            c["eps_a"], c["load"], peak_drop=lo["peak_drop"], skip=peak_skip(SimpleNamespace(**lo))
        ),
        "cracks_tensile": int(c["cracks_tensile"][i]),
        "cracks_shear": int(c["cracks_shear"][i]),
        "onset_sigma1": c["load"][j] + s3,
        "onset_ratio": (c["load"][j] + s3) / (q + s3),
        "circle_contacts": int(c["circle_contacts"][i]) if "circle_contacts" in c else None,
        "steps": d.get("steps"),
        "stop": d.get("stop", ""),
    }


def collect(folder):
    """{variant: [run rows sorted by sigma3]}: every */biaxial.json two levels below folder."""
    groups = {}
    for path in sorted(glob.glob(os.path.join(folder, "*", "*", "biaxial.json"))):
        variant = os.path.basename(os.path.dirname(os.path.dirname(path)))
        groups.setdefault(variant, []).append(run_row(path))
    return {k: sorted(v, key=lambda r: r["sigma3"]) for k, v in groups.items()}


def slopes(rows, key="sigma1"):
    """[(sigma3 from, sigma3 to, d key / d sigma3)] between neighbouring confinements."""
    return [
        (a["sigma3"], b["sigma3"], (b[key] - a[key]) / (b["sigma3"] - a["sigma3"]))
        for a, b in zip(rows, rows[1:])
        if b["sigma3"] > a["sigma3"]
    ]


def table(groups):
    """Markdown: one line per run, then the slopes of the peak and of the onset envelopes."""
    out = [
        "| variant | σ_3 [MPa] | σ_1 [MPa] | ε at peak [1e-3] | post-peak ratio | cracks at peak (tensile/shear) | "
        "onset σ_1 [MPa] | onset / peak | circle contacts at peak | steps |",
        "|---|---|---|---|---|---|---|---|---|---|",
    ]
    for variant, rows in groups.items():
        for r in rows:
            pp = "–" if r["post_peak"] is None else f"{r['post_peak']:.3f}"
            cc = "–" if r["circle_contacts"] is None else str(r["circle_contacts"])
            out.append(
                f"| {variant} | {r['sigma3'] / 1e6:g} | {r['sigma1'] / 1e6:.1f} | {1e3 * r['peak_strain']:.2f} | {pp} | "
                f"{r['cracks_tensile']}/{r['cracks_shear']} | {r['onset_sigma1'] / 1e6:.1f} | {r['onset_ratio']:.2f} | "
                f"{cc} | {r['steps']} |"
            )
    out += ["", "| variant | σ_3 range [MPa] | slope of the peaks | slope of the onsets |", "|---|---|---|---|"]
    for variant, rows in groups.items():
        for (a, b, k), (_, _, ko) in zip(slopes(rows), slopes(rows, "onset_sigma1")):
            out.append(f"| {variant} | {a / 1e6:g}–{b / 1e6:g} | {k:.2f} | {ko:.2f} |")
    return "\n".join(out) + "\n"


def write_table(folder):
    """FOLDER/envelope.md: the table of the runs below folder; returns it."""
    text = table(collect(folder))
    with open(os.path.join(folder, "envelope.md"), "w") as f:
        f.write(text)
    return text
