#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — the test suite: set up, then pytest inside the built YADE.
# Ends with pytest's summary line; exit status non-zero on any failure.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/tools/setup.sh"
cd "$root"
exec /usr/bin/python3 -m pytest -p no:cacheprovider tests "$@"
