"""Where a record came from: the commit, whether the tree had uncommitted changes (and a hash
of them), and the versions of the main packages it ran with.

Every JSON record that the documents render from carries these keys at its top level
(:func:`stamp`); a record shaped as a list (a trials table) carries them in a
``provenance.json`` beside it (:func:`record_provenance` reads either).
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
from importlib import metadata
from pathlib import Path
from typing import Any

__all__ = [
    "KEYS",
    "PACKAGES",
    "SIDECAR",
    "DirtyTree",
    "is_clean",
    "provenance",
    "record_provenance",
    "require_clean",
    "stamp",
]

#: the distributions whose versions a record lists (their names on PyPI)
PACKAGES = ("numpy", "scipy", "pymunk", "gymnasium", "stable-baselines3", "torch")
KEYS = ("commit", "dirty", "diff_sha256", "packages")  # what stamp() writes
SIDECAR = "provenance.json"  # beside a record that is a JSON list
REPO = Path(__file__).resolve().parents[1]  # the checkout this package runs from
#: set by ``report --run`` for a command that writes its own record: the provenance taken
#: before the run's first command (JSON), so records written meanwhile do not count as changes
INHERITED = "SENSORLESS_PUSH_PROVENANCE"


class DirtyTree(RuntimeError):
    """The working tree has uncommitted changes and the caller did not allow it."""


def _git(root: Path, *args: str) -> str | None:
    try:
        out = subprocess.run(["git", *args], cwd=root, capture_output=True, text=True, check=True)
    except (OSError, subprocess.CalledProcessError):
        return None
    return out.stdout


def package_versions() -> dict[str, str | None]:
    """The installed version of each of :data:`PACKAGES` (None: not installed)."""
    versions: dict[str, str | None] = {}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = None
    return versions


def provenance(root: Path | str = REPO) -> dict[str, Any]:
    """The provenance of a record made now from the checkout at ``root`` (default: this
    package's, or what ``report --run`` handed down in :data:`INHERITED`): ``commit``
    (``unknown`` outside git), ``dirty`` (tracked or untracked changes, ignored files aside),
    ``diff_sha256`` when dirty (of ``git diff HEAD`` plus the untracked files' names and
    contents) and ``packages``."""
    if os.environ.get(INHERITED):
        return json.loads(os.environ[INHERITED])
    root = Path(root)
    commit = (_git(root, "rev-parse", "HEAD") or "unknown").strip()
    status = _git(root, "status", "--porcelain", "--untracked-files=all")
    dirty = status is None or bool(status.strip())
    out: dict[str, Any] = {"commit": commit, "dirty": dirty}
    if dirty:
        h = hashlib.sha256((_git(root, "diff", "HEAD", "--binary") or "").encode())
        for line in (status or "").splitlines():
            if line.startswith("?? "):
                path = root / line[3:]
                h.update(line[3:].encode())
                if path.is_file():
                    h.update(path.read_bytes())
        out["diff_sha256"] = h.hexdigest()
    out["packages"] = package_versions()
    return out


def is_clean(root: Path | str) -> bool:
    """Whether the checkout at ``root`` is a git tree without uncommitted changes."""
    return not provenance(root)["dirty"]


def require_clean(root: Path | str, allow_dirty: bool = False) -> dict[str, Any]:
    """:func:`provenance` of ``root``; :class:`DirtyTree` if the tree is dirty and
    ``allow_dirty`` is false (a dirty record then holds the diff's hash)."""
    found = provenance(root)
    if found["dirty"] and not allow_dirty:
        raise DirtyTree(
            f"the tree at {root} has uncommitted changes: commit them, or pass --allow-dirty "
            "(the records then say dirty and hold a hash of the diff)"
        )
    return found


def stamp(doc: dict[str, Any], found: dict[str, Any]) -> dict[str, Any]:
    """``doc`` with the provenance ``found`` (from :func:`provenance`) at its top level."""
    return {**{k: v for k, v in doc.items() if k not in KEYS}, **found}


def record_provenance(path: Path | str) -> dict[str, Any] | None:
    """The provenance a committed record holds (its top-level keys, or its folder's
    :data:`SIDECAR` for a record that is a list); None when it records no tree state."""
    path = Path(path)
    doc = json.loads(path.read_text())
    if isinstance(doc, list):
        side = path.parent / SIDECAR
        doc = json.loads(side.read_text()) if side.is_file() else {}
    if not isinstance(doc, dict) or "dirty" not in doc or "commit" not in doc:
        return None
    return {k: doc[k] for k in KEYS if k in doc}


#: What a record's numbers can depend on: the packages (shipped models and calibration
#: included), the training script and the pinned versions. Docs, tests, studies and
#: benchmarks cannot change a record.
RESULT_INPUTS = (
    "push_env",
    "baselines",
    "calibrate",
    "agents",
    "experiments",
    "sensorless_push",
    "train.py",
    "pyproject.toml",
    "constraints.txt",
)


def is_current(path: Path | str, root: Path | str = REPO) -> bool:
    """Whether the record at ``path`` was made by a clean tree whose :data:`RESULT_INPUTS`
    equal HEAD's (so running its command again at HEAD would only restate it)."""
    path = Path(path)
    found = record_provenance(path) if path.is_file() else None
    if not found or found.get("dirty") is not False or not found.get("commit"):
        return False
    args = ["git", "diff", "--quiet", found["commit"], "HEAD", "--", *RESULT_INPUTS]
    return subprocess.run(args, cwd=root, capture_output=True).returncode == 0
