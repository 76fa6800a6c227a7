# SPDX-License-Identifier: GPL-2.0-or-later
"""(issue 3, test 9 at 2 threads) save/load/continue matches the uninterrupted run
to rel. 1e-9 with 2 OpenMP threads (bit for bit is asserted at 1 thread elsewhere)."""
import re
import subprocess

from conftest import BUILD, ROOT


def run(threads):
    r = subprocess.run([str(BUILD / "bin" / "yade"), "-j", str(threads), "-n", "-x",
                        str(ROOT / "tests" / "scripts" / "save_load_threads.py")],
                       capture_output=True, text=True, timeout=600, cwd=ROOT)
    m = re.search(r"RESULT threads=(\d+) dx=(\S+) df=(\S+) fmax=(\S+)", r.stdout)
    assert m, r.stdout[-2000:] + r.stderr[-2000:]
    return int(m.group(1)), float(m.group(2)), float(m.group(3)), float(m.group(4))


def test_two_threads_save_load_continue():
    threads, dx, df, fmax = run(2)
    assert threads == 2
    assert fmax > 0
    assert dx <= 1e-9 and df <= 1e-9
