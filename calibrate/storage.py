"""Stored calibration parameters: the shipped JSON of ``push_env/data`` and its keys."""

from __future__ import annotations

import json
from dataclasses import asdict
from importlib import resources
from typing import Any

from push_env.mechanics.models.disc import CalibrationParams

_DATA_FILE = "calibration.json"


def data_path(name: str) -> Any:
    """A file of the package's ``push_env/data`` folder (a Traversable; may not exist)."""
    return resources.files("push_env").joinpath("data", name)


def task_key(shape: str, world: dict[str, float]) -> str:
    """The key of a task's parameters in the calibration file."""
    parts = [shape] + [f"{k}={world[k]:.6g}" for k in sorted(world)]
    return ";".join(parts)


def load_params(key: str, path: str | None = None) -> CalibrationParams | None:
    """Stored parameters for ``key`` (from :func:`task_key`), or None."""
    try:
        if path is None:
            text = data_path(_DATA_FILE).read_text()
        else:
            with open(path) as fh:
                text = fh.read()
    except (FileNotFoundError, NotADirectoryError):
        return None
    entry = json.loads(text).get(key)
    if entry is None:
        return None
    entry = dict(entry)
    entry.pop("held_out", None)
    return CalibrationParams(**entry)


def save_params(
    key: str, params: CalibrationParams, path: str, extra: dict[str, Any] | None = None
) -> None:
    """Add or replace ``key``'s parameters (and ``extra`` notes) in the JSON file at ``path``."""
    try:
        with open(path) as fh:
            table = json.load(fh)
    except FileNotFoundError:
        table = {}
    entry = asdict(params)
    if extra:
        entry.update(extra)
    table[key] = entry
    with open(path, "w") as fh:
        json.dump(table, fh, indent=1, sort_keys=True)
        fh.write("\n")
