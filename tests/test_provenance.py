"""Every committed record says where it came from: the commit (an ancestor of the checkout),
a clean tree, and the package versions. Records made before records held a tree state are
named in tests/data/legacy_records.txt, a ratchet: the list may only shrink."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from experiments.provenance import PACKAGES, provenance, record_provenance, stamp
from experiments.report.records import record_paths

ROOT = Path(__file__).resolve().parents[1]
LEGACY_FILE = ROOT / "tests/data/legacy_records.txt"


def _git(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(["git", *args], cwd=ROOT, capture_output=True, text=True)


def _committed() -> list[str]:
    out = _git("ls-files", "--", *(f"{f}/*.json" for f in ("docs", "studies")))
    assert out.returncode == 0, f"the tests need the git checkout: {out.stderr}"
    return sorted(p for p in out.stdout.split() if not p.endswith("/provenance.json"))


def _legacy() -> list[str]:
    return [line.strip() for line in LEGACY_FILE.read_text().splitlines() if line.strip()]


def test_the_provenance_page_lists_every_committed_record() -> None:
    missing = sorted(set(_committed()) - set(record_paths(ROOT)))
    assert not missing, f"not on docs/provenance.md: {missing}"


def test_the_legacy_list_names_committed_records_once() -> None:
    legacy = _legacy()
    assert len(legacy) == len(set(legacy)), "a record is listed twice"
    missing = sorted(set(legacy) - set(_committed()))
    assert not missing, f"listed but not committed (take them off the list): {missing}"


def test_every_record_off_the_list_has_a_clean_provenance_at_an_ancestor() -> None:
    legacy = set(_legacy())
    for rel in _committed():
        if rel in legacy:
            continue
        found = record_provenance(ROOT / rel)
        assert found is not None, f"{rel} records no tree state (commit, dirty, packages)"
        assert found["dirty"] is False, f"{rel} was made from a dirty tree"
        ancestor = _git("merge-base", "--is-ancestor", found["commit"], "HEAD")
        assert ancestor.returncode == 0, f"{rel}: {found['commit']} is not an ancestor of HEAD"
        assert set(found["packages"]) == set(PACKAGES), rel


def test_a_listed_record_regenerated_clean_leaves_the_list() -> None:
    for rel in _legacy():
        found = record_provenance(ROOT / rel)
        assert found is None or found["dirty"], (
            f"{rel} now has a clean provenance: remove it from {LEGACY_FILE.name}"
        )


def test_a_record_made_from_a_dirty_tree_holds_the_diffs_hash(tmp_path: Path) -> None:
    run = ["git", "-c", "user.name=t", "-c", "user.email=t@t"]
    subprocess.run([*run, "init", "-q"], cwd=tmp_path, check=True)
    (tmp_path / "a.txt").write_text("one\n")
    subprocess.run([*run, "add", "a.txt"], cwd=tmp_path, check=True)
    subprocess.run([*run, "commit", "-q", "-m", "a"], cwd=tmp_path, check=True)
    clean = provenance(tmp_path)
    assert clean["dirty"] is False and "diff_sha256" not in clean
    (tmp_path / "a.txt").write_text("two\n")
    first = provenance(tmp_path)
    (tmp_path / "a.txt").write_text("three\n")
    second = provenance(tmp_path)
    assert first["dirty"] and second["dirty"]
    assert first["diff_sha256"] != second["diff_sha256"]  # the hash is of the change
    assert first["commit"] == clean["commit"]
    doc = stamp({"output": 1, "commit": "old"}, first)
    assert doc["commit"] == first["commit"] and doc["output"] == 1


@pytest.mark.parametrize("shape", ["object", "list"])
def test_a_record_without_a_tree_state_has_no_provenance(tmp_path: Path, shape: str) -> None:
    path = tmp_path / "r.json"
    path.write_text('{"commit": "abc"}' if shape == "object" else "[1, 2]")
    assert record_provenance(path) is None


def test_a_command_run_by_report_inherits_its_provenance(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """report --run takes the provenance once, before its first command, and hands it to a
    command that writes its own record (the reproduction), so the records it wrote meanwhile
    do not make that one dirty."""
    import json

    from experiments.provenance import INHERITED
    from experiments.report import documents, figures, manifest

    found = {"commit": "a" * 40, "dirty": False, "packages": dict.fromkeys(PACKAGES, "1")}
    monkeypatch.setenv(INHERITED, json.dumps(found))
    assert provenance(tmp_path) == found  # not a checkout, yet the run's provenance
    monkeypatch.delenv(INHERITED)
    assert provenance(tmp_path)["dirty"] is True  # not a checkout: never clean
    reproduction = manifest.get("reproduction")
    assert reproduction.path.as_posix() in documents.RENDERED.values()
    drawn_by_it = [f for f in figures.FIGURES if f.draw is None]
    assert drawn_by_it and all(f.by.endswith("report --run reproduction") for f in drawn_by_it)


def test_a_record_is_current_until_the_code_it_ran_changes(tmp_path):
    """``report --run --stale`` skips a record made by a clean tree with HEAD's code: a change
    to docs keeps it current, a change to a package does not, nor does a dirty record."""
    import json
    import subprocess

    from experiments.provenance import is_current

    def git(*args: str) -> str:
        out = subprocess.run(["git", *args], cwd=tmp_path, check=True, capture_output=True)
        return out.stdout.decode().strip()

    git("init", "-q")
    git("config", "user.email", "t@example.org")
    git("config", "user.name", "t")
    (tmp_path / "push_env").mkdir()
    (tmp_path / "push_env" / "a.py").write_text("A = 1\n")
    (tmp_path / "docs").mkdir()
    (tmp_path / "docs" / "page.md").write_text("page\n")
    git("add", "-A")
    git("commit", "-qm", "one")
    record = tmp_path / "docs" / "r.json"
    record.write_text(json.dumps({"commit": git("rev-parse", "HEAD"), "dirty": False}))
    assert is_current(record, tmp_path)
    (tmp_path / "docs" / "page.md").write_text("other page\n")
    git("commit", "-qam", "docs")
    assert is_current(record, tmp_path)
    (tmp_path / "push_env" / "a.py").write_text("A = 2\n")
    git("commit", "-qam", "code")
    assert not is_current(record, tmp_path)
    record.write_text(json.dumps({"commit": git("rev-parse", "HEAD"), "dirty": True}))
    assert not is_current(record, tmp_path)
    assert not is_current(tmp_path / "docs" / "missing.json", tmp_path)
