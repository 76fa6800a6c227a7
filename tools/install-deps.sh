#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — install the Debian packages needed to build YADE 2025.2.0 + the vgcm
# plugin and to run the tests. Idempotent; needs root (or sudo) on Debian 12.
set -euo pipefail
SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
PKGS=(
  build-essential cmake ninja-build ccache pkg-config git bzip2 dpkg-dev patch
  libboost-all-dev libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
  libbz2-dev zlib1g-dev libloki-dev libsqlite3-dev
  python3-dev python3-numpy python3-ipython python3-matplotlib
  python3-pygraphviz python3-xlib python3-sphinx python3-tk python3-mpi4py
  python3-mpmath python3-pytest python3-scipy python3-pil
  python3-dask python3-distributed python3-venv    # campaigns (vgcm.executors); the venv of install-python-deps.sh
  munge slurm-wlm                                  # the Slurm tests' single-node cluster (tools/local-slurm.sh)
  python3-vtk9 xvfb    # the VTK time series (vgcm.series: VTK's XML writer) and its off-screen pictures (vgcm.render)
  clang-format         # the C++ formatter (.clang-format, tools/format.sh, the CI's gate)
)
# pinned: Debian 12 ships one version of each (its security updates keep the upstream version); checked below
PINS=(python3-vtk9=9.1.0 clang-format-14=1:14.0.6)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  # no package starts its service (munge, slurmctld, slurmd): tools/local-slurm.sh starts its own and stops them
  policy=/usr/sbin/policy-rc.d
  if [ ! -e "$policy" ]; then
    printf '#!/bin/sh\nexit 101\n' | $SUDO tee "$policy" >/dev/null
    $SUDO chmod 755 "$policy"
    trap "$SUDO rm -f $policy" EXIT
  fi
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "install-deps: all ${#PKGS[@]} packages present"
fi
for pin in "${PINS[@]}"; do       # the versions the code was measured (VTK: docs/lab-tests.md) or formatted with
  p=${pin%%=*} want=${pin#*=}
  have=$(dpkg-query -W -f='${Version}' "$p")
  case "$have" in
    "$want"*|*really"$want"*) ;;
    *) echo "install-deps: $p is $have, the project is pinned to $want (tools/install-deps.sh PINS)" >&2; exit 1 ;;
  esac
done
