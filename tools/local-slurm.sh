#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — a single-node Slurm cluster of this host, for the Slurm path of the campaigns
# (docs/campaigns.md, tests/test_slurm.py).  Installs nothing: munge and slurm-wlm come with
# tools/install-deps.sh.  Root only (SlurmUser=root, jobs run as the submitting user).
#
#   tools/local-slurm.sh start [DIR]   munged, slurmctld, slurmd with their state, logs, pid files and a new
#                                      munge key in DIR (default: a new /tmp/vgcm-slurm.XXXXXX); waits until
#                                      `sinfo` shows the node idle; prints `export SLURM_CONF=DIR/slurm.conf`
#   tools/local-slurm.sh stop DIR      cancels the cluster's jobs, kills their leftover processes and stops
#                                      the three daemons it started, by PID (DIR/*.pid); DIR is kept (logs)
#   tools/local-slurm.sh status DIR    the daemons' PIDs and `sinfo`
#
# One partition, `debug`, holds the node (`hostname -s`, its CPUs and memory from `slurmd -C`);
# proctrack/linuxproc, task/none, no accounting, select/cons_tres.  slurmctld and slurmd listen on two
# free TCP ports of the loopback address the host name resolves to (else on every address, reached
# over 127.0.0.1) and take only requests signed with this cluster's munge key (DIR/key/munge.key,
# 0600).  A start that fails stops what it started.  Nothing is written outside DIR.  Exit status: 0 ok, 1 a daemon
# failed (its log's tail is printed), 2 usage, 3 this machine cannot run it (not root, not installed).
set -euo pipefail
umask 077

usage() { echo "usage: $0 start [DIR] | stop DIR | status DIR" >&2; exit 2; }
die() { echo "local-slurm: $1" >&2; exit "${2:-1}"; }
[ $# -ge 1 ] || usage
cmd=$1; dir=${2:-}

alive() { [ -n "${1:-}" ] && kill -0 "$1" 2>/dev/null; }
pid_of() { [ -s "$dir/$1.pid" ] && cat "$dir/$1.pid" || true; }

# the PIDs of this cluster's job processes: their environment holds SLURM_CONF=DIR/slurm.conf and SLURM_JOB_ID
# (the jobs), or they are slurmstepd (the job steps' daemons, started by slurmd with its SLURM_CONF)
job_pids() {
  /usr/bin/python3 - "$dir/slurm.conf" <<'PY'
import os, sys
want = b"SLURM_CONF=" + sys.argv[1].encode()
for p in filter(str.isdigit, os.listdir("/proc")):
    try:
        env = open(f"/proc/{p}/environ", "rb").read().split(b"\0")
        comm = open(f"/proc/{p}/comm").read().strip()
    except OSError:
        continue
    if want in env and (comm == "slurmstepd" or any(e.startswith(b"SLURM_JOB_ID=") for e in env)):
        print(p)
PY
}

# stop_pid NAME: SIGTERM the daemon of DIR/NAME.pid, SIGKILL after 15 s
stop_pid() {
  local pid i
  pid=$(pid_of "$1")
  alive "$pid" || { rm -f "$dir/$1.pid"; return 0; }
  kill -TERM "$pid" 2>/dev/null || true
  for i in $(seq 150); do alive "$pid" || break; sleep 0.1; done
  if alive "$pid"; then
    echo "local-slurm: $1 ($pid) ignored SIGTERM: SIGKILL" >&2
    kill -KILL "$pid" 2>/dev/null || true
  fi
  for i in $(seq 50); do alive "$pid" || break; sleep 0.1; done
  alive "$pid" && die "$1 ($pid) is still running"
  rm -f "$dir/$1.pid"
  echo "local-slurm: stopped $1 ($pid)"
}

stop() {
  [ -n "$dir" ] || usage
  [ -d "$dir" ] || die "no such cluster folder: $dir" 2
  dir=$(cd "$dir" && pwd)
  export SLURM_CONF=$dir/slurm.conf
  local ids i p
  if alive "$(pid_of slurmctld)"; then       # cancel the jobs; wait until they are gone (30 s at most)
    ids=$(squeue -h -o %i 2>/dev/null || true)
    if [ -n "$ids" ]; then
      # shellcheck disable=SC2086
      scancel --full $ids 2>/dev/null || true
      for i in $(seq 150); do [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break; sleep 0.2; done
      for i in $(seq 25); do [ -z "$(job_pids)" ] && break; sleep 0.2; done
    fi
  fi
  for p in $(job_pids); do echo "local-slurm: killing job process $p" >&2; kill -KILL "$p" 2>/dev/null || true; done
  stop_pid slurmd
  stop_pid slurmctld
  stop_pid munged
  # slurmstepd processes left by a killed slurmd hold the spool folder's sockets
  for p in $(job_pids); do kill -KILL "$p" 2>/dev/null || true; done
}

status() {
  [ -n "$dir" ] && [ -d "$dir" ] || usage
  dir=$(cd "$dir" && pwd)
  local n
  for n in munged slurmctld slurmd; do
    if alive "$(pid_of $n)"; then echo "$n: running ($(pid_of $n))"; else echo "$n: not running"; fi
  done
  SLURM_CONF=$dir/slurm.conf sinfo -N -h -o '%N %P %T' 2>/dev/null || true
}

# wait_for NAME SECONDS TEST...: run TEST until it succeeds; fail with NAME's log if NAME dies or time runs out
wait_for() {
  local name=$1 secs=$2 i; shift 2
  for i in $(seq $((secs * 10))); do
    "$@" >/dev/null 2>&1 && return 0
    alive "$(pid_of "$name")" || break
    sleep 0.1
  done
  echo "local-slurm: $name did not come up; the end of its log:" >&2
  tail -n 30 "$dir/$name.log" "$dir/$name.out" >&2 2>/dev/null || true
  exit 1
}

# adopt NAME FILE: the daemon's own pid file, where it names another process than the one started (setsid forks
# when it is started as a process-group leader)
adopt() { if [ -s "$2" ] && alive "$(cat "$2")"; then cp "$2" "$dir/$1.pid"; fi; }

# a failed start stops what it started
started=0; ok=0
cleanup() { if [ "$started" = 1 ] && [ "$ok" = 0 ]; then stop >&2 || true; fi; }

# two free TCP ports
free_ports() {
  /usr/bin/python3 - <<'PY'
import socket
s = [socket.socket() for _ in range(2)]
for x in s:
    x.bind(("127.0.0.1", 0))
print(*(x.getsockname()[1] for x in s))
PY
}

node_idle() { [ "$(sinfo -h -n "$node" -o %T 2>/dev/null)" = idle ]; }

start() {
  [ "$(id -u)" = 0 ] || die "needs root (the daemons run as SlurmUser=root)" 3
  local b missing=()
  for b in munged mungekey munge slurmctld slurmd sinfo squeue scancel sbatch; do
    command -v "$b" >/dev/null || missing+=("$b")
  done
  [ ${#missing[@]} -eq 0 ] || die "not installed: ${missing[*]} (Debian packages munge, slurm-wlm: tools/install-deps.sh)" 3
  if [ -z "$dir" ]; then dir=$(mktemp -d /tmp/vgcm-slurm.XXXXXX); fi
  dir=$(realpath -m "$dir")
  # unix sockets (munge's, slurmd's per job step) have paths of at most 107 bytes
  [ ${#dir} -le 60 ] || die "the folder's path is too long for its sockets (${#dir} > 60 characters): $dir" 2
  mkdir -p "$dir"
  for b in munged slurmctld slurmd; do alive "$(pid_of $b)" && die "$b of $dir is already running ($(pid_of $b))" 2; done
  trap cleanup EXIT
  trap 'exit 130' INT TERM HUP
  # munged wants its socket's folders searchable by all (0711); the key, state and spool folders are root's only
  chmod 711 "$dir"
  mkdir -p "$dir/munge" "$dir/key" "$dir/state" "$dir/spool"
  chmod 711 "$dir/munge"
  chmod 700 "$dir/key" "$dir/state" "$dir/spool"
  export SLURM_CONF=$dir/slurm.conf

  # munge: a new key of this cluster, the daemon in the foreground of its own session
  [ -f "$dir/key/munge.key" ] || mungekey --create --keyfile="$dir/key/munge.key"
  chmod 600 "$dir/key/munge.key"
  local sock=$dir/munge/munge.socket
  started=1
  setsid munged --foreground --key-file="$dir/key/munge.key" --socket="$sock" --pid-file="$dir/key/munged.pid" \
    --log-file="$dir/munged.log" --seed-file="$dir/key/munged.seed" </dev/null >>"$dir/munged.out" 2>&1 &
  echo $! > "$dir/munged.pid"
  wait_for munged 20 bash -c "munge -n -S '$sock' | unmunge -S '$sock'"
  adopt munged "$dir/key/munged.pid"

  node=$(hostname -s)
  local hw addr comm ports
  hw=$(slurmd -C | head -n 1)          # NodeName=<host> CPUs=... RealMemory=...
  [[ $hw == NodeName=* ]] || die "slurmd -C printed no node line: $hw"
  # where the host name resolves to a loopback address, the daemons listen on it only (NoInAddrAny);
  # elsewhere they listen on all addresses, talk over 127.0.0.1 and take only requests signed with the key
  addr=$(getent ahostsv4 "$node" | awk 'NR == 1 { print $1 }')
  if [[ $addr == 127.* ]]; then
    comm="CommunicationParameters=NoCtldInAddrAny,NoInAddrAny"
  else
    addr=127.0.0.1; comm="# $node does not resolve to a loopback address: the daemons listen on every address"
  fi
  read -r -a ports <<< "$(free_ports)"
  cat > "$dir/slurm.conf" <<EOF
# a single-node cluster of this host (tools/local-slurm.sh)
ClusterName=vgcm-local
SlurmctldHost=$node($addr)
SlurmctldPort=${ports[0]}
SlurmdPort=${ports[1]}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.daemon.pid
SlurmdPidFile=$dir/slurmd.daemon.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
PlugStackConfig=$dir/plugstack.conf
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SwitchType=switch/none
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
KillWait=5
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
$comm
$hw NodeAddr=$addr State=UNKNOWN
PartitionName=debug Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  : > "$dir/plugstack.conf"

  setsid slurmctld -D -c -f "$dir/slurm.conf" </dev/null >>"$dir/slurmctld.out" 2>&1 &
  echo $! > "$dir/slurmctld.pid"
  wait_for slurmctld 30 scontrol ping
  adopt slurmctld "$dir/slurmctld.daemon.pid"
  setsid slurmd -D -N "$node" -f "$dir/slurm.conf" </dev/null >>"$dir/slurmd.out" 2>&1 &
  echo $! > "$dir/slurmd.pid"
  wait_for slurmd 60 node_idle
  adopt slurmd "$dir/slurmd.daemon.pid"
  ok=1
  echo "local-slurm: node $node idle in partition debug (munged $(pid_of munged), slurmctld $(pid_of slurmctld)," \
       "slurmd $(pid_of slurmd); $dir)" >&2
  echo "export SLURM_CONF=$dir/slurm.conf"
}

case $cmd in
  start) start ;;
  stop) stop ;;
  status) status ;;
  *) usage ;;
esac
