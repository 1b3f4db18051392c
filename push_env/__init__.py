"""sensorless-push: sensorless single-agent point-contact pushing.

``import push_env`` registers ``SensorlessPush-v0`` with Gymnasium.
"""

from __future__ import annotations

import gymnasium

from push_env.config import PushTaskConfig

__all__ = ["PushTaskConfig", "SensorlessPushEnv", "Task", "ENV_ID"]
__version__ = "0.1.0"

ENV_ID = "SensorlessPush-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(
        id=ENV_ID,
        entry_point="push_env.env:SensorlessPushEnv",
        vector_entry_point="push_env.vector_env:make_vector_env",
    )


def __getattr__(name: str):
    if name == "SensorlessPushEnv":
        from push_env.env import SensorlessPushEnv

        return SensorlessPushEnv
    if name == "Task":
        from push_env.tasks import Task

        return Task
    raise AttributeError(name)
