"""Writing a benchmark's JSON record: its command line first, stamped with the tree's
provenance (:mod:`experiments.provenance`; commit the code first: a record from a dirty tree
says so). Imported by the record-writing scripts beside it, which run as
``python benchmarks/<script>.py``."""

from __future__ import annotations

import json
import shlex
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]


def write_record(
    doc: dict[str, Any], out: Path, script: str, argv: Sequence[str] | None = None
) -> None:
    """Write ``doc`` to ``out`` with ``command`` (``python benchmarks/<script>`` and the
    arguments given: ``argv``, or the process's) at its top and the tree's provenance."""
    from experiments.provenance import provenance, stamp

    given = sys.argv[1:] if argv is None else list(argv)
    doc = {"command": shlex.join(["python", f"benchmarks/{script}", *given]), **doc}
    doc = stamp(doc, provenance(REPO))
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(doc, indent=1) + "\n")
    print(f"wrote {out}")
