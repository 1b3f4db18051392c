"""The provenance of every committed record (``docs/provenance.md``): for each JSON record
under docs/ and studies/, the commit it was made at, whether the tree was clean, and the
versions of the main packages. A record made before records held a tree state says so."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

from experiments.provenance import PACKAGES, SIDECAR, record_provenance
from experiments.report.tables import Results, table

FOLDERS = ("docs", "studies")  # where the committed records are
UNRECORDED = "tree state not recorded"


def record_paths(root: Path | str) -> list[str]:
    """Every JSON record under :data:`FOLDERS` (relative paths, sorted), sidecars aside: the
    committed ones in a git checkout (a command's by-products are not records), every one
    found elsewhere."""
    root = Path(root)
    try:
        listed = subprocess.run(
            ["git", "ls-files", "--", *(f"{f}/*.json" for f in FOLDERS)],
            cwd=root,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        listed = []
    if listed and (root / ".git").exists():
        return sorted(p for p in listed if Path(p).name != SIDECAR)
    found = []
    for folder in FOLDERS:
        for path in (root / folder).rglob("*.json"):
            if path.name != SIDECAR:
                found.append(path.relative_to(root).as_posix())
    return sorted(found)


def _commit(path: Path) -> str:
    """The commit a legacy record names, if any (a record of ``report --run`` did)."""
    doc = json.loads(path.read_text())
    commit = doc.get("commit") if isinstance(doc, dict) else None
    return f"`{commit[:8]}`" if isinstance(commit, str) else "–"


def records_section(r: Results) -> str:
    """One row per record: its commit, its tree state and the package versions."""
    rows = []
    for rel in record_paths(r.root):
        found = record_provenance(r.root / rel)
        if found is None:
            rows.append([f"`{rel}`", _commit(r.root / rel), UNRECORDED, "–"])
            continue
        state = "clean"
        if found["dirty"]:
            state = f"dirty (diff sha256 `{found.get('diff_sha256', '?')[:12]}`)"
        versions = ", ".join(f"{k} {v}" for k, v in found["packages"].items() if v)
        rows.append([f"`{rel}`", f"`{found['commit'][:8]}`", state, versions])
    legacy = sum(row[2] == UNRECORDED for row in rows)
    return (
        f"{len(rows)} records; {legacy} made before records held their tree state "
        f"({UNRECORDED}), {len(rows) - legacy} with it. Packages listed: "
        f"{', '.join(PACKAGES)}.\n\n" + table(["record", "commit", "tree", "packages"], rows)
    )
