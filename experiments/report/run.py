"""``sensorless-push report --run``: rerun the manifest's commands, store their JSON.

Each command runs as its own process (``python -m sensorless_push ...``), several at a time;
its stdout is the JSON document, stored with the command line, the package version, the date
and the provenance of the tree (:mod:`experiments.provenance`: the commit, whether the tree was
dirty, and the package versions). A dirty tree is refused unless ``allow_dirty``; the
provenance is taken once, before the first command, so records written during the run do not
count as changes. A record is written as soon as its command finishes.
"""

from __future__ import annotations

import datetime as _dt
import json
import os
import subprocess
import sys
import time
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from importlib import metadata
from pathlib import Path
from typing import Any

from experiments.provenance import INHERITED, require_clean, stamp
from experiments.report.manifest import ROOT, Result

#: Environment of every command: the shipped calibration only (no user cache), one thread each.
RUN_ENV = {"SENSORLESS_PUSH_CACHE": "off", "OMP_NUM_THREADS": "1", "MPLBACKEND": "Agg"}


def package_version() -> str:
    """The installed version of ``sensorless-push``."""
    try:
        return metadata.version("sensorless-push")
    except metadata.PackageNotFoundError:
        return "unknown"


def run_one(
    result: Result, root: Path = ROOT, found: dict[str, Any] | None = None
) -> dict[str, Any]:
    """Run ``result``'s command and write its record to ``root / result.path``, stamped with
    the provenance ``found`` (default: the tree's now, refused if dirty); the record."""
    found = require_clean(root) if found is None else found
    env = {**os.environ, **RUN_ENV, INHERITED: json.dumps(found)}
    started = _dt.datetime.now(_dt.timezone.utc)
    t0 = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-m", "sensorless_push", *result.args],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
    )
    if proc.returncode != 0:
        tail = "\n".join(proc.stderr.strip().splitlines()[-5:])
        raise RuntimeError(f"{result.command} exited {proc.returncode}:\n{tail}")
    if result.writes:  # the command wrote (and stamped) its own record
        written = json.loads((Path(root) / result.writes).read_text())
        return {**written, "wall_s": round(time.perf_counter() - t0, 1)}
    record = {
        "name": result.name,
        "command": result.command,
        "env": dict(RUN_ENV),
        "version": package_version(),
        "date": started.strftime("%Y-%m-%d"),
        "wall_s": round(time.perf_counter() - t0, 1),
        "output": json.loads(proc.stdout),
    }
    record = stamp(record, found)
    file = Path(root) / result.path
    file.parent.mkdir(parents=True, exist_ok=True)
    file.write_text(json.dumps(record, indent=1) + "\n")
    return record


def run_all(
    results: Sequence[Result],
    workers: int = 2,
    root: Path = ROOT,
    progress: bool = True,
    echo: Callable[[str], None] | None = None,
    allow_dirty: bool = False,
) -> list[str]:
    """Run ``results`` on ``workers`` processes (slow ones are submitted last), then render the
    documents and draw the figures from them; the names that failed (each failure is echoed,
    the others still run; nothing is rendered then). A dirty tree is refused
    (:class:`~experiments.provenance.DirtyTree`) unless ``allow_dirty``."""
    from tqdm.auto import tqdm

    found = require_clean(root, allow_dirty)
    failed = []
    with ThreadPoolExecutor(max_workers=max(workers, 1)) as pool:
        futures = {pool.submit(run_one, r, root, found): r for r in results}
        bar = tqdm(total=len(results), desc="report --run", disable=not progress)
        for future in as_completed(futures):
            r = futures[future]
            try:
                rec = future.result()
                if echo:
                    echo(f"{r.path} ({rec['wall_s']:.0f} s): {r.command}")
            except RuntimeError as exc:
                failed.append(r.name)
                if echo:
                    echo(f"FAILED {r.name}: {exc}")
            bar.update(1)
        bar.close()
    if not failed:  # the documents and figures drawn from what was just written
        from experiments.report.documents import write

        for path in write(root):
            if echo:
                echo(f"rendered {path}")
    return failed
