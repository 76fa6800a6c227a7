#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — the main job: set up, then generate the default specimen
# (80 x 160 mm, D 2-4 mm, seed 1) -> out/specimen.{png,vtk,npz}.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
build=${VGCM_BUILD_DIR:-$root/build}
"$root/tools/setup.sh"
cd "$root"
"$build/bin/yade" -n -x scripts/specimen.py "$@"
