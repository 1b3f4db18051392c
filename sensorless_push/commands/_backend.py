"""The sweep options of evaluate, compare, reproduce and robustness: ``--backend --workers
--address``."""

from __future__ import annotations

import argparse
from typing import Any

from sensorless_push.commands._common import MissingExtra, positive_int


def add_backend_options(p: argparse.ArgumentParser, workers: int = 1) -> None:
    """``--backend {local,ray} --workers N --address ADDR`` (the results do not depend on them)."""
    from experiments.sweep import BACKENDS

    p.add_argument(
        "--backend",
        choices=BACKENDS,
        default=BACKENDS[0],
        help="local: worker processes; ray: Ray tasks (the ray extra). Same results either way",
    )
    p.add_argument(
        "--workers",
        type=positive_int,
        default=workers,
        help="worker processes, or CPUs of a local Ray (1: in this process)",
    )
    p.add_argument(
        "--address",
        default=None,
        help="an existing Ray cluster (e.g. HEAD:6379, or auto), with --backend ray "
        "(default: none, a local Ray)",
    )


def ray_installed() -> bool:
    """Whether Ray can be imported here (:func:`experiments.sweep.ray_installed`)."""
    from experiments import sweep

    return sweep.ray_installed()


def backend_kwargs(args: argparse.Namespace, command: str) -> dict[str, Any]:
    """``backend``, ``workers``, ``address`` of the parsed options; :class:`MissingExtra` for
    ``--backend ray`` without Ray, ValueError for ``--address`` without it."""
    from experiments.sweep import RAY_EXTRA

    if args.backend == "ray" and not ray_installed():
        raise MissingExtra(f"sensorless-push {command} --backend ray", RAY_EXTRA)
    if args.address is not None and args.backend != "ray":
        raise ValueError("--address needs --backend ray")
    return {"backend": args.backend, "workers": args.workers, "address": args.address}
