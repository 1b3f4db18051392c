"""sensorless-push: sensorless single-agent point-contact pushing.

``import push_env`` registers ``SensorlessPush-v0`` with Gymnasium when Gymnasium is
installed; nothing else is imported until it is used, so the mechanics
(:mod:`push_env.mechanics`) load without Gymnasium or pymunk.
"""

from __future__ import annotations

from typing import Any

__all__ = ["PushTaskConfig", "SensorlessPushEnv", "Task", "ENV_ID"]
__version__ = "0.1.0"

ENV_ID = "SensorlessPush-v0"

# name -> module of the lazily imported public names
_LAZY = {
    "PushTaskConfig": "push_env.config",
    "SensorlessPushEnv": "push_env.env",
    "Task": "push_env.tasks",
}


def _register_envs() -> None:
    """Register the package's env ids with Gymnasium: the one place they are registered."""
    try:
        import gymnasium
    except ImportError:  # the mechanics and the config work without Gymnasium
        return
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(
            id=ENV_ID,
            entry_point="push_env.env:SensorlessPushEnv",
            vector_entry_point="push_env.vector_env:make_vector_env",
        )


_register_envs()


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'push_env' has no attribute {name!r}")
