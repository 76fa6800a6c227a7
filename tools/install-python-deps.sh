#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vgcm — the Python packages of campaigns and calibration (docs/campaigns.md, docs/calibration.md) and ruff:
# the PyPI-only packages, pinned (Debian's python3-dask and python3-distributed 2022.12.1 come
# from tools/install-deps.sh), into a venv with the system site packages outside the repository
# ($VGCM_VENV, default ~/.cache/vgcm/venv).  vgcm.executors and vgcm.calibrate put that venv's
# site-packages on sys.path (after Debian's), so `build/bin/yade -n -x scripts/calibrate.py` finds them.
# Idempotent; a second run only checks (a second or so).
set -euo pipefail
venv=${VGCM_VENV:-$HOME/.cache/vgcm/venv}
# pinned; they work with Debian 12's numpy 1.24 / scipy 1.10 under /usr/bin/python3 (3.11)
# cloudpickle: the version of Debian's python3-cloudpickle, which the driver uses, so that the Slurm workers unpickle alike
# ruff: the linter and formatter of the Python files (pyproject.toml, tools/format.sh, the CI's gate)
PYPI=(dask-jobqueue==0.9.0 scikit-learn==1.6.1 grainlearning==2.0.5 cloudpickle==2.2.0 ruff==0.17.5)
stamp="$venv/.vgcm-pins"
want=$(printf '%s\n' "${PYPI[@]}")
if [ -x "$venv/bin/python" ] && [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$want" ]; then
  echo "install-python-deps: all present ($venv: ${PYPI[*]})"
  exit 0
fi
[ -x "$venv/bin/python" ] || /usr/bin/python3 -m venv --system-site-packages "$venv"
"$venv/bin/python" -m pip install -q --disable-pip-version-check "${PYPI[@]}"
"$venv/bin/python" -c "import dask_jobqueue, sklearn, grainlearning, distributed"
"$venv/bin/ruff" --version >/dev/null
printf '%s\n' "$want" > "$stamp"
echo "install-python-deps: installed ${PYPI[*]} into $venv"
