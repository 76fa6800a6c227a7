# SPDX-License-Identifier: GPL-2.0-or-later
"""At 2 threads: save/load/continue matches the uninterrupted run
to rel. 1e-9 with 2 OpenMP threads (bit for bit is asserted at 1 thread elsewhere);
the launcher's OpenMP wait policy and the same numbers under any policy."""

import os
import re
import subprocess

from conftest import BUILD, ROOT


def run(threads):
    r = subprocess.run(
        [
            str(BUILD / "bin" / "yade"),
            "-j",
            str(threads),
            "-n",
            "-x",
            str(ROOT / "tests" / "scripts" / "save_load_threads.py"),
        ],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=ROOT,
    )
    m = re.search(r"RESULT threads=(\d+) dx=(\S+) df=(\S+) fmax=(\S+)", r.stdout)
    assert m, r.stdout[-2000:] + r.stderr[-2000:]
    return int(m.group(1)), float(m.group(2)), float(m.group(3)), float(m.group(4))


def test_two_threads_save_load_continue():
    threads, dx, df, fmax = run(2)
    assert threads == 2
    assert fmax > 0
    assert dx <= 1e-9 and df <= 1e-9


def run_policy(launcher, policy, threads=2):
    env = {k: v for k, v in os.environ.items() if k != "OMP_WAIT_POLICY"}
    if policy is not None:
        env["OMP_WAIT_POLICY"] = policy
    r = subprocess.run(
        [str(launcher), "-j", str(threads), "-n", "-x", str(ROOT / "tests" / "scripts" / "wait_policy.py")],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=ROOT,
        env=env,
    )
    m = re.search(r"RESULT threads=(\d+) policy=(\S+) warned=(\S+) digest=(\S+) fmax=(\S+)", r.stdout)
    assert m, r.stdout[-2000:] + r.stderr[-2000:]
    assert int(m.group(1)) == threads and float(m.group(5)) > 0
    return m.group(2), m.group(3) == "True", m.group(4)


def test_launcher_wait_policy_and_same_numbers_for_any_thread_count():
    """build/bin/yade starts YADE with OMP_WAIT_POLICY=passive unless the user set one; YADE's own launcher
    without it gets a warning from vgcm.build; the state after 300 cracking two-thread steps is bit-identical
    under passive, active and unset, with the unbalanced force ratio and the dissipated energies (which
    thread computes a cell or a contact changes no number, the law's dissipated energies included), and the
    same as at 1 thread.  Each run generates its specimen: the packing's relaxation steps on
    one thread (vgcm.packing._steps), so the specimen is the same in every process and at any thread count."""
    one = run_policy(BUILD / "bin" / "yade", None, threads=1)
    passive = run_policy(BUILD / "bin" / "yade", None)
    active = run_policy(BUILD / "bin" / "yade", "active")
    bare = run_policy(os.path.realpath(BUILD / "py" / "yadeimport.py"), None)
    assert passive[:2] == ("passive", False)
    assert active[:2] == ("active", False)
    assert bare[:2] == ("(unset)", True)
    assert passive[2] == active[2] == bare[2] == one[2]
