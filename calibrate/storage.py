"""Where calibrations live: the user's cache (first) and the package's shipped data (then).

- **Shipped data** (``push_env/data``: ``calibration.json`` and ``residual_<shape>_<digest>.npz``)
  is produced by one maintainer script, :mod:`calibrate.ship`, and committed; nothing writes
  into an installed package at run time.
- **The user cache** (``$SENSORLESS_PUSH_CACHE``, default ``$XDG_CACHE_HOME/sensorless-push``
  or ``~/.cache/sensorless-push``; ``off``: none) holds what ``sensorless-push calibrate
  --save`` identifies and the residual tables built on first use, in the same layout.

Loaders look in the cache first, then in the shipped data. A cached parameter entry records
the digest of the whole world it was identified in (:func:`world_digest`) and is ignored in
another world; residual tables are named by the digest of everything they depend on (see
:class:`calibrate.task_models.TaskModels`).
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import asdict, fields
from importlib import resources
from pathlib import Path
from typing import Any

import numpy as np

from push_env.mechanics.models.disc import CalibrationParams
from push_env.mechanics.models.table import TabulatedModel
from push_env.world_params import WorldParams

CACHE_ENV = "SENSORLESS_PUSH_CACHE"  # folder of the user cache; "off" disables it
CACHE_FOLDER = "sensorless-push"  # the cache's name under $XDG_CACHE_HOME or ~/.cache
PARAMS_FILE = "calibration.json"  # fitted parameters, one entry per world key
# bump when PushWorld.push or the residual table layout changes: every cached table and
# cached parameter entry of an older version is then ignored (and rebuilt)
# 4: the Coulomb floor is the default world; 5: the pusher holds on after a late
# contact (constants.PUSHER_RELAX_DEPTH)
CALIBRATION_VERSION = "5"
# the world parameters a calibration key names (the others enter the world digest only)
KEY_FIELDS = ("floor_friction", "contact_friction", "mass", "pusher_radius", "push_speed")
_PARAM_FIELDS = tuple(f.name for f in fields(CalibrationParams))
_DEFAULT_FLOOR = WorldParams().floor_model  # digests and keys name only other floor models


def shipped_dir() -> Any:
    """The package's ``push_env/data`` folder (a Traversable; read it, never write it)."""
    return resources.files("push_env").joinpath("data")


def cache_dir() -> Path | None:
    """The user cache folder (may not exist yet), or None when ``$SENSORLESS_PUSH_CACHE=off``."""
    value = os.environ.get(CACHE_ENV)
    if value == "off":
        return None
    if value:
        return Path(value)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / CACHE_FOLDER


def task_key(shape: str, world: dict[str, float]) -> str:
    """The key of a task's parameters in a calibration file: shape and world settings."""
    parts = [shape] + [f"{k}={world[k]:.6g}" for k in sorted(world)]
    return ";".join(parts)


def world_key(shape: Any, params: WorldParams) -> str:
    """Calibration-file key of a task: shape name (``custom`` if not a name) and ``KEY_FIELDS``,
    and the floor model unless it is the default (so the default world's keys stay as shipped)."""
    name = shape if isinstance(shape, str) else "custom"
    key = task_key(name, {k: getattr(params, k) for k in KEY_FIELDS})
    return (
        key if params.floor_model == _DEFAULT_FLOOR else f"{key};floor_model={params.floor_model}"
    )


def world_repr(params: WorldParams) -> str:
    """What digests hash: ``repr(params)``, every world parameter (the floor model included)."""
    return repr(params)


def world_digest(params: WorldParams) -> str:
    """Hash of every world parameter and :data:`CALIBRATION_VERSION` (for cached entries)."""
    text = f"({CALIBRATION_VERSION!r}, {world_repr(params)})"  # repr((version, params))
    return hashlib.sha1(text.encode()).hexdigest()[:12]


def residual_file(shape_name: str | None, digest: str) -> str:
    """File name of a residual table (in the cache or the shipped data)."""
    return f"residual_{shape_name or 'custom'}_{digest}.npz"


def _entry_params(entry: dict[str, Any]) -> CalibrationParams:
    return CalibrationParams(**{k: entry[k] for k in _PARAM_FIELDS if k in entry})


def load_params(
    key: str, world: WorldParams | None = None, path: str | None = None
) -> CalibrationParams | None:
    """Stored parameters for ``key`` (from :func:`world_key`), or None.

    With ``path``: that JSON file only. Otherwise the user cache's entry if it was identified
    in ``world`` (its :func:`world_digest` matches; skipped when ``world`` is None), else the
    shipped one.
    """
    if path is not None:
        entry = _read_json(Path(path)).get(key)
        return None if entry is None else _entry_params(entry)
    folder = cache_dir()
    if folder is not None and world is not None:
        entry = _read_json(folder / PARAMS_FILE).get(key)
        if entry is not None and entry.get("world") == world_digest(world):
            return _entry_params(entry)
    entry = _read_json(shipped_dir().joinpath(PARAMS_FILE)).get(key)
    return None if entry is None else _entry_params(entry)


def _read_json(path: Any) -> dict[str, Any]:
    try:
        table = json.loads(path.read_text())
    except (FileNotFoundError, NotADirectoryError, json.JSONDecodeError):
        return {}
    return table if isinstance(table, dict) else {}


def save_params(
    key: str, params: CalibrationParams, path: str, extra: dict[str, Any] | None = None
) -> None:
    """Add or replace ``key``'s parameters (and ``extra`` notes) in the JSON file at ``path``."""
    table = _read_json(Path(path))
    entry = asdict(params)
    if extra:
        entry.update(extra)
    table[key] = entry
    _atomic_write(Path(path), json.dumps(table, indent=1, sort_keys=True) + "\n")


def _atomic_write(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + f".{os.getpid()}.tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def residual_places(name: str) -> list[Any]:
    """Where a residual table file named ``name`` may be, in the order to try."""
    folder = cache_dir()
    return ([folder / name] if folder is not None else []) + [shipped_dir().joinpath(name)]


def save_table(table: TabulatedModel, folder: Path, name: str, **meta: Any) -> Path:
    """Write a residual table (float16: it holds millimetres) to ``folder/name`` atomically."""
    folder.mkdir(parents=True, exist_ok=True)
    tmp = folder / (name + f".{os.getpid()}.tmp.npz")
    table.save(str(tmp), dtype=np.float16, **meta)
    os.replace(tmp, folder / name)
    return folder / name


def save_calibration(
    folder: Path,
    shape: str,
    world: WorldParams,
    params: CalibrationParams,
    residual: TabulatedModel | None = None,
    digest: str | None = None,
    notes: dict[str, Any] | None = None,
) -> list[Path]:
    """Store a task's fitted ``params`` (and its ``residual`` table, named by ``digest``) in
    ``folder``, replacing that shape's older tables there; returns the files written.

    The one writer of calibrations: ``calibrate --save`` calls it with the user cache,
    :mod:`calibrate.ship` with the source tree's ``push_env/data``.
    """
    folder.mkdir(parents=True, exist_ok=True)
    key = world_key(shape, world)
    extra = {"world": world_digest(world), **(notes or {})}
    save_params(key, params, str(folder / PARAMS_FILE), extra)
    written = [folder / PARAMS_FILE]
    if residual is not None:
        if digest is None:
            raise ValueError("a residual table needs the digest it is named by")
        name = residual_file(shape, digest)
        for old in folder.glob(f"residual_{shape}_*.npz"):
            if old.name != name:
                old.unlink()
        written.append(save_table(residual, folder, name, key=key, digest=digest))
    return written
