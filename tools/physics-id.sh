#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — the physics id: a hash of the pinned results (tests/reference/*.json).  Results are bit-identical on
# any host and thread count, and a change of behaviour must come with new pins (tests/test_pins.py), so two
# code versions with the same id compute the same numbers on the pinned runs; a reformat or a refactor
# keeps it.  Printed as 12 hex digits.   tools/physics-id.sh [REPO]   (default: this checkout)
set -euo pipefail
root=${1:-$(cd "$(dirname "$0")/.." && pwd)}
cd "$root/tests/reference"
LC_ALL=C ls -- *.json | LC_ALL=C sort | while read -r f; do printf '%s\n' "$f"; cat -- "$f"; done | sha256sum | cut -c1-12
