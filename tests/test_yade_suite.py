# SPDX-License-Identifier: GPL-2.0-or-later
"""YADE's own regression suite must still pass with the vgcm plugin loaded."""

import re
import subprocess

from conftest import BUILD


def test_yade_regression_suite_passes_with_plugin():
    r = subprocess.run([str(BUILD / "bin" / "yade"), "--test"], capture_output=True, text=True, timeout=1800)
    out = r.stdout + r.stderr
    ran = re.search(r"Ran (\d+) tests?", out)
    assert ran, out[-3000:]
    assert r.returncode == 0, out[-3000:]
    assert int(ran.group(1)) >= 97  # the trimmed build's count without the plugin
    assert re.search(r"^OK\b", out, re.M), out[-3000:]


def test_plugin_classes_are_in_yade_wrapper(tmp_path):
    script = tmp_path / "probe.py"
    script.write_text(
        "import yade.wrapper as w\n"
        "print('DOC', w.VgcmLaguerre.__doc__.split(chr(10))[0])\n"
        "from yade import vgcm\nimport vgcm as v2\nprint('SAME', vgcm is v2)\n"
    )
    r = subprocess.run(
        [str(BUILD / "bin" / "yade"), "-n", "-x", str(script)], capture_output=True, text=True, timeout=300
    )
    assert "DOC Laguerre (power) tessellation" in r.stdout, r.stdout + r.stderr
    assert "SAME True" in r.stdout, r.stdout + r.stderr
