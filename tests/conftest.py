# SPDX-License-Identifier: GPL-2.0-or-later
"""Run the tests inside the built YADE: `import yadeimport` (a link to the
build's yade launcher) boots YADE with the vgcm plugin in this process."""

import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
BUILD = Path(os.environ.get("VGCM_BUILD_DIR", ROOT / "build"))
sys.path.insert(0, str(BUILD / "py"))

# as build/bin/yade does: libgomp reads it once, when the launcher loads YADE (docs/design.md)
os.environ.setdefault("OMP_WAIT_POLICY", "passive")
_argv = sys.argv
sys.argv = [_argv[0]]  # the launcher parses sys.argv: hide pytest's options
try:
    import yadeimport  # noqa: F401
finally:
    sys.argv = _argv

import vgcm  # noqa: E402  (installed next to YADE's own modules)


@pytest.fixture(scope="session")
def rect():
    """The default specimen: 80 x 160 mm, D 2-4 mm, n = 0.10, seed 1."""
    return vgcm.generate()


@pytest.fixture(scope="session")
def disc():
    """The Brazilian disc: D = 80 mm, D 2-4 mm, seed 1."""
    return vgcm.generate(shape="disc", diameter=0.08)


@pytest.fixture(scope="session")
def small():
    """A small specimen for repeated generation (20 x 30 mm)."""
    return vgcm.generate(width=0.02, height=0.03, seed=7)


@pytest.fixture
def no_specimen(monkeypatch):
    """vgcm.config.make_specimen refuses to run: a test that bad input is refused before any work."""
    from vgcm import config

    def forbidden(*a, **k):
        raise AssertionError("the specimen was made before the parameters were checked")

    monkeypatch.setattr(config, "make_specimen", forbidden)


def pytest_configure(config):
    config.addinivalue_line("markers", "slow: a long run (minutes); deselect with -m 'not slow'")
    config.addinivalue_line(
        "markers", "slurm: needs a local Slurm (tools/local-slurm.sh); deselect with -m 'not slurm'"
    )
