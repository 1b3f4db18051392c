"""The sweep options of evaluate, compare and reproduce: ``--backend --workers --address``."""

from __future__ import annotations

import argparse
from typing import Any

from experiments.sweep import BACKENDS, RAY_EXTRA, ray_installed
from sensorless_push.commands._common import MissingExtra


def add_backend_options(p: argparse.ArgumentParser, workers: int = 1) -> None:
    """``--backend {local,ray} --workers N --address ADDR`` (the results do not depend on them)."""
    p.add_argument(
        "--backend",
        choices=BACKENDS,
        default="local",
        help="local: worker processes; ray: Ray tasks (the ray extra). Same results either way",
    )
    p.add_argument(
        "--workers",
        type=int,
        default=workers,
        help=f"worker processes, or CPUs of a local Ray (default {workers}; 1: in this process)",
    )
    p.add_argument(
        "--address",
        default=None,
        help="an existing Ray cluster (e.g. HEAD:6379, or auto), with --backend ray",
    )


def backend_kwargs(args: argparse.Namespace, command: str) -> dict[str, Any]:
    """``backend``, ``workers``, ``address`` of the parsed options; :class:`MissingExtra` for
    ``--backend ray`` without Ray, ValueError for ``--address`` without it."""
    if args.backend == "ray" and not ray_installed():
        raise MissingExtra(f"sensorless-push {command} --backend ray", RAY_EXTRA)
    if args.address is not None and args.backend != "ray":
        raise ValueError("--address needs --backend ray")
    if args.workers < 1:
        raise ValueError(f"--workers must be at least 1, got {args.workers}")
    return {"backend": args.backend, "workers": args.workers, "address": args.address}
