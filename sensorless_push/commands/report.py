"""``sensorless-push report``: render every generated section from ``docs/results``; ``--run``
reruns the commands that produce the results, ``--check`` says which documents are stale."""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path
from typing import Any

from sensorless_push.commands._common import new_parser, positive_int

NAME = "report"
HELP = "render the documents' result tables from docs/results (--run, --check)"


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    """Register ``report``."""
    p = new_parser(subparsers, NAME, HELP)
    mode = p.add_mutually_exclusive_group()
    mode.add_argument(
        "--run",
        nargs="*",
        metavar="NAME",
        default=None,
        help="rerun the commands of these results (names or globs, e.g. 'evaluate/robust*'; "
        "none: all) and write their JSON (default: render only)",
    )
    mode.add_argument(
        "--check",
        action="store_true",
        help="exit 1, naming them, if documents differ from what the JSON renders to",
    )
    mode.add_argument("--list", action="store_true", help="every result and its command")
    p.add_argument(
        "--workers",
        type=positive_int,
        default=min(2, os.cpu_count() or 1),
        help="processes for --run",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.add_argument(
        "--allow-dirty",
        action="store_true",
        help="--run on a tree with uncommitted changes (the records say so, with the diff's hash)",
    )
    p.add_argument(
        "--stale",
        action="store_true",
        help="with --run: skip the results whose record a clean tree made from the code HEAD "
        "has (so an interrupted regeneration continues where it stopped)",
    )
    p.add_argument(
        "--root", default=None, help="the repository whose documents to render (default: this one)"
    )
    p.set_defaults(func=run)
    return p


def run(args: argparse.Namespace) -> int:
    """Run, check, list or render."""
    from experiments.report import manifest

    root = manifest.ROOT if args.root is None else Path(args.root)
    if args.list:
        for r in manifest.MANIFEST:
            print(f"{r.name}: {r.command}")
        return 0
    if args.stale and args.run is None:
        print("sensorless-push report: error: --stale selects among --run's results: give --run",
              file=sys.stderr)  # fmt: skip
        return 2
    if args.run is not None:
        from experiments.provenance import DirtyTree
        from experiments.report.run import run_all

        chosen = manifest.select(args.run)
        if args.stale:
            from experiments.provenance import is_current

            kept = [r for r in chosen if not is_current(root / r.path, root)]
            print(f"{len(chosen) - len(kept)} of {len(chosen)} records are current: running "
                  f"{len(kept)}", file=sys.stderr)  # fmt: skip
            chosen = kept
        try:
            failed = run_all(
                chosen,
                workers=args.workers,
                progress=not args.no_progress,
                root=root,
                echo=lambda s: print(s, file=sys.stderr, flush=True),
                allow_dirty=args.allow_dirty,
            )
        except DirtyTree as exc:
            print(f"sensorless-push report: error: {exc}", file=sys.stderr)
            return 2
        if failed:
            print(f"sensorless-push report: failed: {', '.join(failed)}", file=sys.stderr)
            return 1
        return 0
    from experiments.report.documents import checked, write

    if args.check:
        problems, summary = checked(root)
        for line in problems:
            print(line, file=sys.stderr)
        print(summary)
        return 1 if problems else 0
    for path in write(root):
        print(f"wrote {path}")
    return 0
