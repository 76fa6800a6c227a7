# SPDX-License-Identifier: GPL-2.0-or-later
"""examples/: each script runs and prints its reference output (its docstring's RESULT line, to the last
digit printed); an edit of one engine attribute in an example changes the result; the yade-batch table
runs its lines."""

import os
import re
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = Path(os.environ.get("VGCM_BUILD_DIR", ROOT / "build"))
EXAMPLES = ROOT / "examples"


def run(script, cwd, env=None):
    r = subprocess.run(
        [str(BUILD / "bin" / "yade"), "-n", "-x", str(script)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=600,
        env=dict(os.environ, **(env or {})),
    )
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    return re.findall(r"^RESULT .*$", r.stdout, re.M)[-1]


def reference(script):
    return re.search(r"^\s+(RESULT .*)$", script.read_text(), re.M).group(1)


@pytest.mark.parametrize("name", ["uniaxial_step_by_step.py", "mixed_band.py", "brazilian.py"])
def test_example_prints_its_reference_output(tmp_path, name):
    text = (EXAMPLES / name).read_text()
    assert "O.engines = [" in text and "VgcmIntegrator(" in text and "InteractionLoop(" in text
    assert run(EXAMPLES / name, tmp_path) == reference(EXAMPLES / name)


def test_an_edited_engine_attribute_changes_the_result(tmp_path):
    text = (EXAMPLES / "uniaxial_step_by_step.py").read_text()
    assert text.count("VgcmIntegrator(damping=0.7,") == 1
    edited = tmp_path / "edited.py"
    edited.write_text(text.replace("VgcmIntegrator(damping=0.7,", "VgcmIntegrator(damping=0.3,"))
    got = dict(kv.split("=") for kv in run(edited, tmp_path).split()[1:])
    want = dict(kv.split("=") for kv in reference(EXAMPLES / "uniaxial_step_by_step.py").split()[1:])
    assert got["cells"] == want["cells"] and got["sigma_c"] != want["sigma_c"]


def test_the_batch_table_runs_each_line(tmp_path):
    log = tmp_path / "job.%.log"
    r = subprocess.run(
        [
            str(BUILD / "bin" / "yade-batch"),
            "-j",
            "2",
            "--no-http",
            f"--log={log}",
            str(EXAMPLES / "batch.txt"),
            str(EXAMPLES / "uniaxial_step_by_step.py"),
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
    logs = sorted(tmp_path.glob("job.*.log"), key=lambda f: int(f.name.split(".")[1]))  # by table line
    results = [re.findall(r"^RESULT .*$", f.read_text(), re.M) for f in logs]
    assert len(results) == 3 and all(len(v) == 1 for v in results)
    assert results[0][0] == reference(EXAMPLES / "uniaxial_step_by_step.py")  # seed 1 at the default rate
    assert len({v[0] for v in results}) == 3
