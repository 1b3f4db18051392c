"""Scripted policies with Stable-Baselines3's ``predict`` signature (no torch needed).

- ``baselines.sampling``: the paper's Algorithm 1 (:class:`SamplingPlanner`), random contacts.
- ``baselines.particles``: the particle planner (robust sensorless planning).
- ``baselines.world_model``: a push model that is a cloned PushWorld of the task.
- ``baselines.registry``: every policy named once (``registry.make(name)``).

Every policy is built from the public task (``from_task(env.unwrapped.task, ...)``).
"""

from baselines.sampling import RandomPolicy, SamplingPlanner, decode_pose

__all__ = ["RandomPolicy", "SamplingPlanner", "decode_pose"]
