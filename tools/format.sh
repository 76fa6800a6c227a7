#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — format the tree: ruff (pyproject.toml) over the Python files, clang-format (.clang-format)
# over the C++ of pkg/ and bench/ref/; then `ruff check --fix` for the lint fixes that are safe.
#   tools/format.sh            format and fix in place
#   tools/format.sh --check    change nothing; exit non-zero on an unformatted file or a lint error
# ruff comes from the venv of tools/install-python-deps.sh ($VGCM_VENV, default ~/.cache/vgcm/venv),
# clang-format from Debian (tools/install-deps.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
check=0
case "${1:-}" in
  --check) check=1 ;;
  "") ;;
  *) echo "usage: tools/format.sh [--check]" >&2; exit 2 ;;
esac
ruff=${VGCM_VENV:-$HOME/.cache/vgcm/venv}/bin/ruff
[ -x "$ruff" ] || { echo "format: no $ruff; run tools/install-python-deps.sh" >&2; exit 2; }
command -v clang-format >/dev/null || { echo "format: no clang-format; run tools/install-deps.sh" >&2; exit 2; }
py=(py scripts studies tests bench examples tools cmake)
mapfile -t cxx < <(find pkg bench/ref \( -name '*.hpp' -o -name '*.cpp' \) | sort)
if [ $check = 1 ]; then
  rc=0
  "$ruff" format --check --quiet "${py[@]}" || rc=1
  "$ruff" check --quiet "${py[@]}" || rc=1
  clang-format --dry-run -Werror "${cxx[@]}" || rc=1
  if [ $rc != 0 ]; then
    echo "format: the tree is not formatted or has lint errors; fix with: tools/format.sh" >&2
    echo "        (lint errors it cannot fix are listed above by \`ruff check\`)" >&2
  fi
  exit $rc
fi
"$ruff" format --quiet "${py[@]}"
"$ruff" check --quiet --fix "${py[@]}" || true
"$ruff" format --quiet "${py[@]}"
clang-format -i "${cxx[@]}"
"$ruff" check --quiet "${py[@]}"
