"""Whether a policy can run in a world of ``compare``'s physics axis: the model and quasi-static
worlds drive no robot (``transit="unicycle"`` needs pymunk) and have no pymunk solver options,
so a policy whose env asks for either is refused in one line before any episode runs."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import fields
from typing import Any

from push_env.config import PushTaskConfig

_CONFIG_FIELDS = frozenset(f.name for f in fields(PushTaskConfig))


def check_world(policy: str, env: Mapping[str, Any], physics: str) -> None:
    """One-line ValueError if the env keywords ``env`` that ``policy`` needs (its registry
    entry's) cannot be set in the world ``physics``."""
    kw = {k: v for k, v in env.items() if k in _CONFIG_FIELDS}
    try:
        PushTaskConfig(**{**kw, "physics": physics})
    except ValueError as exc:
        msg = f"policy {policy!r} cannot run with physics {physics!r}: {exc}"
        raise ValueError(msg) from None
