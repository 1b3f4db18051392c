"""Search ranges as data: one YAML per algorithm (``agents/hyperparams/search/<algo>.yml``),
checked, handed to an Optuna trial (:func:`define`) and read back (:func:`decode`)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import yaml

__all__ = [
    "KINDS",
    "check_keys",
    "check_range",
    "check_ranges",
    "contains",
    "decode",
    "default_file",
    "define",
    "load_ranges",
    "param_text",
]

KINDS = ("uniform", "loguniform", "int", "logint", "choice")
SCALARS = (type(None), bool, int, float, str)  # what Optuna stores as a categorical choice
#: the SB3 constructor's own arguments, which a search may not set
RESERVED = ("self", "env", "seed", "tensorboard_log", "verbose", "device", "_init_setup_model")


def default_file(algo: str) -> Path:
    """``agents/hyperparams/search/<algo>.yml``."""
    from agents.models import HYPERPARAMS_DIR, check_algo

    return HYPERPARAMS_DIR / "search" / f"{check_algo(algo)}.yml"


def _number(key: str, value: Any, integer: bool) -> float | int:
    """A bound as a number (``1e-5``, which YAML reads as a string, included)."""
    if isinstance(value, bool):
        raise ValueError(f"{key}: a bound must be a number, got {value!r}")
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            raise ValueError(f"{key}: a bound must be a number, got {value!r}") from None
    if not isinstance(value, int | float) or not math.isfinite(value):
        raise ValueError(f"{key}: a bound must be a finite number, got {value!r}")
    if integer:
        if value != int(value):
            raise ValueError(f"{key}: an int range takes integer bounds, got {value!r}")
        return int(value)
    return float(value)


def check_range(key: str, spec: Any) -> dict[str, Any]:
    """One range, checked: ``{kind: [low, high]}`` or ``{choice: [values]}`` (bounds as
    numbers); a ValueError names the key and the bad value."""
    if not isinstance(spec, dict) or len(spec) != 1:
        raise ValueError(f"{key}: a range is one of {{{'|'.join(KINDS)}: ...}}, got {spec!r}")
    ((kind, value),) = spec.items()
    if kind not in KINDS:
        raise ValueError(f"{key}: unknown range {kind!r}, expected one of {', '.join(KINDS)}")
    if kind == "choice":
        if not isinstance(value, list) or not value:
            raise ValueError(f"{key}: choice takes a non-empty list, got {value!r}")
        codes = [param_text(v) for v in value]
        if len(set(codes)) != len(codes):
            raise ValueError(f"{key}: choice lists a value twice: {value!r}")
        return {"choice": list(value)}
    if not isinstance(value, list) or len(value) != 2:
        raise ValueError(f"{key}: {kind} takes [low, high], got {value!r}")
    integer = kind in ("int", "logint")
    low, high = (_number(key, v, integer) for v in value)
    if not low < high:
        raise ValueError(f"{key}: {kind} needs low < high, got {value!r}")
    if kind in ("loguniform", "logint") and low <= 0:
        raise ValueError(f"{key}: {kind} needs low > 0, got {value!r}")
    return {kind: [low, high]}


def check_ranges(table: Any, source: str = "ranges") -> dict[str, dict[str, Any]]:
    """A whole range table (hyperparameter -> range), checked."""
    if not isinstance(table, dict) or not table:
        raise ValueError(f"{source}: expected a mapping of hyperparameter to range, got {table!r}")
    for key in table:
        if not isinstance(key, str) or not key:
            raise ValueError(f"{source}: a hyperparameter name must be a string, got {key!r}")
    return {k: check_range(k, v) for k, v in table.items()}


def load_ranges(path: str | Path) -> dict[str, dict[str, Any]]:
    """The range table of a search YAML, checked."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"no search range file {str(path)!r}")
    return check_ranges(yaml.safe_load(path.read_text()), str(path))


def check_keys(ranges: dict[str, Any], algo: str, hyperparams: str | None = None) -> None:
    """Every searched key is a hyperparameter of ``algo``: in its hyperparameter YAML or an
    argument of its SB3 class (imports torch)."""
    import inspect

    from agents.models import SPECIAL_KEYS, algo_class, load_hyperparams

    known = set(load_hyperparams(algo, path=hyperparams)) | set(SPECIAL_KEYS)
    known |= set(inspect.signature(algo_class(algo).__init__).parameters) - set(RESERVED)
    bad = sorted(set(ranges) - known)
    if bad:
        raise ValueError(f"not {algo} hyperparameters: {', '.join(bad)}")


# ------------------------------------------------------------------------------ suggestions
def param_text(value: Any) -> str:
    """``value`` as the YAML text ``-params key:VALUE`` takes (exact for floats)."""
    text = yaml.safe_dump(value, default_flow_style=True, width=math.inf).strip()
    return text.removesuffix("...").strip()


def _encoded(choices: list[Any]) -> bool:
    """Whether a choice list goes to Optuna as YAML strings (it has non-scalar values)."""
    return not all(isinstance(v, SCALARS) for v in choices)


def define(trial: Any, ranges: dict[str, dict[str, Any]]) -> dict[str, Any]:
    """The define-by-run search space (Optuna, and Tune's ``OptunaSearch``): suggests every
    range in the file's order; returns the trial's number, for its run folders."""
    for key, spec in ranges.items():
        ((kind, value),) = spec.items()
        if kind == "choice":
            choices = [param_text(v) for v in value] if _encoded(value) else value
            trial.suggest_categorical(key, choices)
        elif kind in ("int", "logint"):
            trial.suggest_int(key, value[0], value[1], log=kind == "logint")
        else:
            trial.suggest_float(key, value[0], value[1], log=kind == "loguniform")
    return {"trial_number": trial.number}


def decode(ranges: dict[str, dict[str, Any]], suggested: dict[str, Any]) -> dict[str, Any]:
    """The hyperparameter values of Optuna's suggested params (choices decoded)."""
    out = {}
    for key, spec in ranges.items():
        value = suggested[key]
        if "choice" in spec and _encoded(spec["choice"]):
            value = yaml.safe_load(value)
        out[key] = value
    return out


def contains(spec: dict[str, Any], value: Any) -> bool:
    """Whether ``value`` lies in the range ``spec``."""
    ((kind, bounds),) = spec.items()
    if kind == "choice":
        return any(param_text(value) == param_text(v) for v in bounds)
    if kind in ("int", "logint") and not isinstance(value, int):
        return False
    return bounds[0] <= value <= bounds[1]
