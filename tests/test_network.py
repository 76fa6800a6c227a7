# SPDX-License-Identifier: GPL-2.0-or-later
"""No open doors: the YADE processes the project starts listen on no socket (YADE's remote servers only
behind YADE_REMOTE=1, then on 127.0.0.1 with a 128-bit cookie kept out of the logs), the campaign driver's
Dask cluster listens nowhere, and the job layer's folders and logs are their owner's only
(tools/patches/yade-remote-localhost.patch, docs/design.md)."""

import os
import re
import socket
import stat
import subprocess
import time
from pathlib import Path

from vgcm import executors, jobs

ROOT = Path(__file__).resolve().parents[1]
BUILD = Path(os.environ.get("VGCM_BUILD_DIR", ROOT / "build"))
FAKE = str(Path(__file__).with_name("fake_yade.py"))
# a reduced uniaxial test that runs for several seconds
SCRIPT = [
    str(BUILD / "bin" / "yade"),
    "-n",
    "-x",
    str(ROOT / "scripts" / "uniaxial.py"),
    "width=0.02",
    "height=0.04",
    "progress=0",
    "vtk=False",
    "plots=False",
    "rate=3.90625e-8",
    "ramp_steps=200",
    "sample_every=5",
]


def _hex_address(text):
    """'0100007F:2328' (or the 32-digit IPv6 form) -> (address, port)."""
    host, port = text.split(":")
    raw = bytes.fromhex(host)
    if len(raw) == 4:
        return socket.inet_ntop(socket.AF_INET, raw[::-1]), int(port, 16)
    words = b"".join(raw[i : i + 4][::-1] for i in range(0, 16, 4))
    return socket.inet_ntop(socket.AF_INET6, words), int(port, 16)


def listening(pid):
    """[(address, port)] of the TCP sockets in LISTEN state that process `pid` holds."""
    inodes = set()
    try:
        for fd in os.listdir(f"/proc/{pid}/fd"):
            try:
                m = re.fullmatch(r"socket:\[(\d+)\]", os.readlink(f"/proc/{pid}/fd/{fd}"))
            except OSError:
                continue
            if m:
                inodes.add(m.group(1))
    except FileNotFoundError:
        return []
    out = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        with open(table) as f:
            for line in f.readlines()[1:]:
                cols = line.split()
                if cols[3] == "0A" and cols[9] in inodes:  # 0A: TCP_LISTEN
                    out.append(_hex_address(cols[1]))
    return out


def watch(cmd, env, cwd):
    """Run cmd; while it runs, every listening socket it holds (polled), then its stdout+stderr."""
    proc = subprocess.Popen(cmd, cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    seen, polls, t0 = set(), 0, time.time()
    while proc.poll() is None and time.time() - t0 < 600:
        seen.update(listening(proc.pid))
        polls += 1
        time.sleep(0.05)
    out = proc.communicate()[0]
    assert proc.returncode == 0, out[-3000:]
    assert polls >= 20, "the run ended too soon to be watched"
    return seen, out


def test_a_lab_script_listens_on_no_socket(tmp_path):
    env = {k: v for k, v in os.environ.items() if k != "YADE_REMOTE"}
    seen, out = watch(SCRIPT + [f"OUT={tmp_path}/o"], env, tmp_path)
    assert seen == set()
    assert "cookie" not in out and "XMLRPC" not in out


def test_remote_switch_loopback_only_and_the_cookie_not_printed(tmp_path):
    env = dict(os.environ, YADE_REMOTE="1", XDG_RUNTIME_DIR=str(tmp_path))
    proc = subprocess.Popen(
        SCRIPT + ["max_steps=400000", f"OUT={tmp_path}/o"],
        cwd=tmp_path,
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        t0 = time.time()
        while len(listening(proc.pid)) < 2 and time.time() - t0 < 120 and proc.poll() is None:
            time.sleep(0.05)
        seen = listening(proc.pid)
        cookie_files = list(tmp_path.glob("yade-cookie-*.txt"))
        assert len(cookie_files) == 1
        mode = stat.S_IMODE(cookie_files[0].stat().st_mode)
        cookie = cookie_files[0].read_text().strip()
        # the prompt answers the cookie, and refuses another one
        port = min(p for _, p in seen)
        for guess, welcome in ((cookie[::-1], False), (cookie, True)):
            with socket.create_connection(("127.0.0.1", port), timeout=20) as s:
                assert b"cookie" in s.recv(1024)
                s.sendall(guess.encode() + b"\n")
                s.settimeout(2)
                reply = b""
                try:
                    while True:
                        chunk = s.recv(4096)
                        if not chunk:
                            break
                        reply += chunk
                except socket.timeout:
                    pass
            assert (b">>>" in reply) == welcome, reply
    finally:
        proc.kill()
        out, err = proc.communicate()
    assert len(seen) >= 2 and {a for a, _ in seen} == {"127.0.0.1"}, seen
    assert mode == 0o600
    assert len(cookie) >= 22 and re.fullmatch(r"[A-Za-z0-9_-]+", cookie)
    assert cookie not in out and cookie not in err
    assert str(cookie_files[0]) in out + err


def test_the_campaign_drivers_local_cluster_listens_nowhere(tmp_path):
    before = set(listening(os.getpid()))
    with executors.make("local", 2) as ex:
        ex.start()
        recs = jobs.run_jobs(
            [jobs.Job("uniaxial", {"mu": 0.3}, seed=1)],
            str(tmp_path / "w"),
            ex,
            jobs.Settings(str(ROOT), yade=FAKE),
            write=lambda s: None,
        )
        during = set(listening(os.getpid()))
    assert recs[0]["status"] == "ok"
    assert during - before == set()


def test_slurm_cluster_tls_and_no_http_listening(tmp_path):
    ex = executors.make("slurm", log_directory=str(tmp_path / "logs"))
    before = set(listening(os.getpid()))
    cluster = executors.slurm_cluster(ex.config)
    try:
        during = set(listening(os.getpid())) - before
        script = cluster.job_script()
        address = cluster.scheduler_address
        keys = [stat.S_IMODE(k.stat().st_mode) for k in (tmp_path / "logs").glob(".dask-jobqueue.worker.*")]
    finally:
        cluster.close()
    assert address.startswith("tls://")  # only workers with this campaign's credentials get in
    assert during and {p for _, p in during} == {
        int(address.rsplit(":", 1)[1])
    }  # the scheduler's port (IPv4, IPv6), no HTTP
    assert "--tls-key" in script and "--no-dashboard" in script and "umask 077" in script
    assert keys and set(keys) == {0o600}  # the workers' temporary credentials: owner-only files


def test_job_folders_and_logs_are_private(tmp_path):
    recs = jobs.run_jobs(
        [jobs.Job("uniaxial", {"mu": 0.3}, seed=1)],
        str(tmp_path / "w"),
        executors.Serial(),
        jobs.Settings(str(ROOT), yade=FAKE),
        write=lambda s: None,
    )
    out = Path(recs[0]["out"])
    mode = lambda p: stat.S_IMODE(p.stat().st_mode)
    assert mode(tmp_path / "w") == 0o700 and mode(out) == 0o700
    assert mode(out / "job.log") == 0o600 and mode(tmp_path / "w" / jobs.JOURNAL) == 0o600
    assert mode(out / "uniaxial.json") == 0o600  # written by the job under UMASK


def test_yade_batch_executor_starts_no_status_page(tmp_path):
    with executors.make("batch", 1) as ex:
        recs = jobs.run_jobs(
            [jobs.Job("uniaxial", {"mu": 0.3}, seed=1)],
            str(tmp_path / "w"),
            ex,
            jobs.Settings(str(ROOT), yade=FAKE),
            write=lambda s: None,
        )
    assert recs[0]["status"] == "ok"
    logs = list((tmp_path / "w" / "batch").glob("*.out"))
    assert logs and all("batch summary" not in p.read_text() for p in logs)
    for p in [tmp_path / "w" / "batch", *logs, *(tmp_path / "w" / "batch").glob("*.log")]:
        assert stat.S_IMODE(p.stat().st_mode) in (0o700, 0o600), p
