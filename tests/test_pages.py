# SPDX-License-Identifier: GPL-2.0-or-later
"""tools/stale-pages.sh and tools/physics-id.sh: the pages whose runs predate the current physics."""

import shutil
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _run(*args):
    return subprocess.run([str(ROOT / "tools" / "stale-pages.sh"), *args], capture_output=True, text=True)


def _id(root):
    return subprocess.run(
        [str(ROOT / "tools" / "physics-id.sh"), str(root)], capture_output=True, text=True
    ).stdout.strip()


def _tree(tmp_path):
    """A repository of one pin (the main job's) and an empty docs/studies: (its physics id, docs/studies)."""
    (tmp_path / "tests" / "reference").mkdir(parents=True)
    shutil.copy(ROOT / "tests" / "reference" / "main.json", tmp_path / "tests" / "reference")
    studies = tmp_path / "docs" / "studies"
    studies.mkdir(parents=True)
    return _id(tmp_path), studies


def test_the_physics_id_follows_the_pins_only(tmp_path):
    (tmp_path / "tests" / "reference").mkdir(parents=True)
    (tmp_path / "tests" / "reference" / "a.json").write_text('{"E": 1}\n')
    first = _id(tmp_path)
    assert len(first) == 12 and int(first, 16) >= 0
    (tmp_path / "README.md").write_text("anything else\n")
    assert _id(tmp_path) == first
    (tmp_path / "tests" / "reference" / "a.json").write_text('{"E": 2}\n')
    assert _id(tmp_path) != first
    assert _id(ROOT) == _id(ROOT)


def test_pages_are_current_stale_or_unstamped(tmp_path):
    now, studies = _tree(tmp_path)
    (studies / "a.md").write_text(f"# A\n\nRuns: code v1-2-gabc, physics {now}.\n")
    (studies / "b.md").write_text("# B\n\nRuns: code v0-9-gdef, physics 0123456789ab.\n")
    (studies / "c.md").write_text("# C\n\nno stamp\n")
    (tmp_path / "docs" / "user-guide.md").write_text("# a page without runs\n")
    r = _run(str(tmp_path))
    assert r.returncode == 0
    lines = dict(line.split(None, 1)[::-1] for line in r.stdout.splitlines())
    assert lines["docs/studies/a.md  (code v1-2-gabc)"] == "current"
    assert any(k.startswith("docs/studies/b.md") and v == "stale" for k, v in lines.items())
    assert lines["docs/studies/c.md"] == "unstamped" and "user-guide" not in r.stdout
    assert _run("--check", str(tmp_path)).returncode == 1


def test_this_repository_s_reference_page_is_stamped():
    r = _run()
    line = next(ln for ln in r.stdout.splitlines() if ln.split()[1] == "docs/studies/reference.md")
    assert line.startswith(("current", "stale")) and "code 09b6ecc" in line


def test_a_pin_added_since_leaves_a_page_current_a_pin_changed_makes_it_stale(tmp_path):
    """A page stamped with a commit of the repository: stale once a pin of that commit changes, not when a pin is
    added (it covers new behaviour, no result of the page changed)."""
    git = lambda *a: subprocess.run(["git", "-C", str(tmp_path), *a], capture_output=True, text=True, check=True)
    git("init", "-q")
    git("config", "user.email", "t@t")
    git("config", "user.name", "t")
    ref = tmp_path / "tests" / "reference"
    ref.mkdir(parents=True)
    (ref / "a.json").write_text('{"E": 1}\n')
    git("add", ".")
    git("commit", "-qm", "a")
    head = git("rev-parse", "--short=7", "HEAD").stdout.strip()
    studies = tmp_path / "docs" / "studies"
    studies.mkdir(parents=True)
    (studies / "p.md").write_text(f"# P\n\nRuns: code {head}, physics {_id(tmp_path)}.\n")
    (ref / "b.json").write_text('{"E": 5}\n')
    git("add", ".")
    git("commit", "-qm", "b")
    assert _run(str(tmp_path)).stdout.startswith("current    docs/studies/p.md")
    (ref / "a.json").write_text('{"E": 2}\n')
    out = _run(str(tmp_path)).stdout
    assert out.startswith("stale      docs/studies/p.md") and "pins changed since: a" in out


def test_a_page_with_several_stamps_is_current_only_if_each_is(tmp_path):
    """One stamp per section whose runs came from another code; "physics unknown": runs older than the pins."""
    now, studies = _tree(tmp_path)
    (studies / "a.md").write_text(f"# A\n\nRuns: code v1, physics {now}.\n\n## B\n\nRuns: code v2, physics {now}.\n")
    (studies / "b.md").write_text(f"# B\n\nRuns: code v1, physics {now}.\n\n## C\n\nRuns: code v0, physics unknown.\n")
    out = _run(str(tmp_path)).stdout.splitlines()
    assert "current    docs/studies/a.md  (code v1 + v2)" in out
    assert "stale      docs/studies/b.md  (code v0; pins changed since: (runs older than the pins))" in out
