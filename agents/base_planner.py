"""The planner under a learned agent, pinned: its full settings recorded in the run's config.

A run trained on the planner's information (``--observation belief+spread``, ``--residual
robust|robust-nominal``) records :meth:`BasePlanner.to_dict` (the planner's name, every
:class:`~baselines.particles.ParticleSettings` field, its :class:`~calibrate.variants.PhysicsPrior`
or none, the calibration version of its models) and their digest in ``env_kwargs["planner"]``.
Everything that uses the run builds the planner from that record (:meth:`BasePlanner.build`),
never from the registry of the day: the training envs, the periodic evaluation's reference row,
and the policy that runs the model (:class:`agents.policy.PlannerInfoPolicy`). A resumed run
whose recorded planner is no longer the registry's planner of that name refuses to continue
(:func:`check_resume`), so a run is trained on one planner throughout; so does one whose
planner, with the same settings, no longer acts as it did (its first pushes on the run's task,
:meth:`BasePlanner.probe`, recorded as ``planner_probe``: the models or the code changed).

:meth:`BasePlanner.current` reads the registry's constants (``ROBUST_SETTINGS``, ``PRIOR``,
``NOMINAL_SETTINGS``); ``tests/test_residual.py`` checks that the planner built from them acts
as ``registry.make(name).build`` does, bit for bit, so this module cannot drift from it unseen.
"""

from __future__ import annotations

import functools
import hashlib
import json
from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np

from baselines import registry
from baselines.particles import ParticlePlanner, ParticleSettings
from calibrate.storage import CALIBRATION_VERSION
from calibrate.variants import PhysicsPrior
from push_env.tasks import Task

#: Planners a learned agent can be built on: name -> (its settings, its physics prior) in
#: :mod:`baselines.registry` (read when a run starts). A learned agent needs one particle
#: planner, so its ``robust`` is robust's tuned particle plan in the prior it was tuned in
#: (ROBUST_SETTINGS and PRIOR: the registry's ``robust-narrow``), not the registry's
#: ``robust``, which chooses among several such plans; the name stays, as runs pin it.
#: ``robust-plan`` is the plan the registry's ``robust`` chooses on the run's task (its worlds
#: are several priors': :data:`baselines.registry.ROBUST_PLANS`), pinned whole at the run's start.
BASES = ("robust", "robust-nominal", "robust-plan")
DEFAULT = "robust"
PLAN = "robust-plan"
#: Base planners whose env (belief model, action space) is another policy's of the registry.
ENV_OF = {PLAN: "robust"}
#: Keywords of a run's task that cannot change which plan robust chooses.
WORLD_KEYS = ("randomize", "max_episode_steps", "physics")
PROBE_PUSHES = 4  # pushes of the behavioural fingerprint (:meth:`BasePlanner.probe`)
PROBE_KEY = "planner_probe"  # config.yml: the probe of the run's planner on its task
#: Keywords of SensorlessPushPlanner-v0 that are not the task's.
PLANNER_KEYS = ("information", "residual_contact", "residual_stroke", "planner", "reward")


Priors = PhysicsPrior | tuple[PhysicsPrior, ...] | None


def _registry_parts(name: str, task: dict[str, Any]) -> tuple[ParticleSettings, Priors]:
    if name == "robust":
        return registry.ROBUST_SETTINGS, registry.PRIOR
    if name == "robust-nominal":
        return registry.NOMINAL_SETTINGS, None
    if name == PLAN:
        priors, settings = registry.ROBUST_PLANS[_chosen_plan(json.dumps(task, sort_keys=True))]
        return settings, priors
    raise ValueError(f"base planner must be one of {list(BASES)}, got {name!r}")


@functools.cache
def _chosen_plan(task_json: str) -> int:
    """The index in ``ROBUST_PLANS`` of the plan the registry's robust chooses on the task
    (its set-up: every plan foreseen to its end, about 10 s)."""
    import gymnasium as gym

    import push_env

    task = {k: v for k, v in json.loads(task_json).items() if k not in WORLD_KEYS}
    spec = registry.make("robust")
    env = gym.make(push_env.ENV_ID, **spec.env_kwargs(**task))
    try:
        return int(spec.build(env.unwrapped.task).choice)
    finally:
        env.close()


def _prior_dict(prior: Priors) -> Any:
    if prior is None:
        return None
    if isinstance(prior, tuple):
        return [_plain(asdict(p)) for p in prior]
    return _plain(asdict(prior))


def _prior_of(data: Any) -> Priors:
    def one(d: dict[str, Any]) -> PhysicsPrior:
        p = dict(d)
        for key in ("contact_friction", "floor_friction"):
            if key in p:
                p[key] = tuple(p[key])
        return PhysicsPrior(**p)

    if data is None:
        return None
    return tuple(one(d) for d in data) if isinstance(data, list | tuple) else one(data)


def _plain(value: Any) -> Any:
    """Tuples as lists, recursively (YAML and JSON round trips give lists)."""
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value


@dataclass(frozen=True)
class BasePlanner:
    """A particle planner, fully specified: ``name`` (a :data:`BASES` entry), its ``settings``,
    its physics ``prior`` (None: the calibrated model alone; a tuple: the worlds of several
    priors, in order) and the ``calibration`` version of the models it predicts with."""

    name: str
    settings: ParticleSettings
    prior: Priors
    calibration: str = CALIBRATION_VERSION

    def __post_init__(self) -> None:
        if self.name not in BASES:
            raise ValueError(f"base planner must be one of {list(BASES)}, got {self.name!r}")

    @classmethod
    def current(cls, name: str = DEFAULT, **task: Any) -> BasePlanner:
        """The registry's planner ``name`` as the code defines it now (``robust-plan``: the
        plan robust chooses on ``task``, the default task's if none is given)."""
        settings, prior = _registry_parts(name, task)
        return cls(name, settings, prior)

    def to_dict(self) -> dict[str, Any]:
        """Plain data (config.yml): name, settings, prior, calibration and their digest."""
        body = {
            "name": self.name,
            "settings": _plain(asdict(self.settings)),
            "prior": _prior_dict(self.prior),
            "calibration": str(self.calibration),
        }
        return {**body, "digest": _digest(body)}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> BasePlanner:
        """The planner a run recorded (:meth:`to_dict`); ValueError for a record that is not
        one (an unknown field, or a digest that does not match its content)."""
        if not isinstance(data, dict) or "name" not in data or "settings" not in data:
            raise ValueError(f"a base planner record needs name and settings, got {data!r}")
        known = {f.name for f in fields(ParticleSettings)}
        bad = sorted(set(data["settings"]) - known)
        if bad:
            raise ValueError(f"unknown ParticleSettings field(s) {bad} in the planner record")
        s = dict(data["settings"])
        s["process_noise"] = tuple(s.get("process_noise", (0.0, 0.0)))
        prior = _prior_of(data.get("prior"))
        stored = _digest({k: v for k, v in data.items() if k != "digest"})
        if "digest" in data and data["digest"] != stored:
            raise ValueError(
                f"the planner record's digest {data['digest']!r} does not match its content "
                f"({stored!r}): it was edited"
            )
        # fields the code has gained since take their defaults (the probe shows what they do)
        return cls(data["name"], ParticleSettings(**s), prior, str(data.get("calibration", "")))

    @property
    def digest(self) -> str:
        """sha256 (16 hex digits) of the record's content (every field the code has now)."""
        return self.to_dict()["digest"]

    def env_kwargs(self, **task: Any) -> dict[str, Any]:
        """The plain env's keywords for the planner on ``task`` (its belief model, the
        calibrated one, and its action space: ``registry.make(name).env_kwargs``)."""
        return registry.make(ENV_OF.get(self.name, self.name)).env_kwargs(**task)

    def build(self, task: Task) -> ParticlePlanner:
        """The planner on ``task`` from this record (not from the registry of the day)."""
        from calibrate.task_models import TaskModels
        from calibrate.variants import variant_models

        models = TaskModels.of_task(task)
        if self.prior is None:
            model: Any = models.calibrated
        elif isinstance(self.prior, tuple):  # the worlds of every prior, in order
            model = [m for p in self.prior for m in variant_models(models, p)]
        else:
            model = variant_models(models, self.prior)
        return ParticlePlanner.from_task(task, model, self.settings)

    def probe(self, pushes: int = PROBE_PUSHES, **task: Any) -> str:
        """sha256 (16 hex digits) of the planner's first ``pushes`` actions on ``task`` (its
        nominal world, episode seed 0): what the planner *does*, so a change the record does not
        name (its models' tables, the code) shows too."""
        import gymnasium as gym

        import push_env

        task = {k: v for k, v in task.items() if k not in ("randomize", "max_episode_steps")}
        env = gym.make(push_env.ENV_ID, **self.env_kwargs(**task))
        try:
            planner = self.build(env.unwrapped.task)
            obs, _ = env.reset(seed=0)
            h = hashlib.sha256()
            for k in range(pushes):
                action, _ = planner.predict(obs, episode_start=np.array([k == 0]))
                h.update(np.asarray(action, dtype=np.float32).tobytes())
                obs, _, terminated, truncated, _ = env.step(action)
                if terminated or truncated:
                    break
            return h.hexdigest()[:16]
        finally:
            env.close()

    def differences(self, other: BasePlanner) -> list[str]:
        """What differs between two records, ``field: mine -> other's``."""
        a, b = _flat(self.to_dict()), _flat(other.to_dict())
        return [
            f"{k}: {a.get(k)!r} -> {b.get(k)!r}"
            for k in sorted(set(a) | set(b))
            if k != "digest" and a.get(k) != b.get(k)
        ]


def _digest(body: dict[str, Any]) -> str:
    text = json.dumps(body, sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _flat(d: dict[str, Any], prefix: str = "") -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flat(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def recorded(env_kwargs: dict[str, Any]) -> BasePlanner:
    """The planner a run's ``env_kwargs`` recorded; a run from before the record existed
    (no ``planner`` key) gets :data:`DEFAULT` as the code defines it now."""
    data = env_kwargs.get("planner")
    return BasePlanner.current(DEFAULT) if data is None else BasePlanner.from_dict(data)


def task_of(env_kwargs: dict[str, Any]) -> dict[str, Any]:
    """The task keywords of a planner run's ``env_kwargs`` (without the planner's own)."""
    return {k: v for k, v in env_kwargs.items() if k not in PLANNER_KEYS}


def check_resume(run: Any, config: dict[str, Any], name: str | None = None) -> None:
    """ValueError unless resuming ``run`` (its ``config``) trains on the planner it started on:
    the one ``name`` asks for (if given), the registry's planner of that name as the code
    defines it now, and acting as it did then (:meth:`BasePlanner.probe`, when recorded)."""
    env_kwargs = config["env_kwargs"]
    data = env_kwargs.get("planner")
    if data is None:
        raise ValueError(
            f"{run} recorded no base planner (a run from before planners were pinned): it cannot "
            "be resumed on a known planner; start a new run"
        )
    was = BasePlanner.from_dict(data)
    if name is not None and name != was.name:
        raise ValueError(f"{run} was trained on {was.name!r}, not {name!r}: give --residual "
                         f"{was.name} or start a new run")  # fmt: skip
    now = BasePlanner.current(was.name, **task_of(env_kwargs))
    if now.digest != was.digest:
        raise ValueError(
            f"{run} started on {was.name!r} {was.digest}, the code's {was.name!r} is now "
            f"{now.digest} ({'; '.join(was.differences(now))}): it will not continue on another "
            "planner; start a new run"
        )
    probe = config.get(PROBE_KEY)
    if probe is not None and (acts := was.probe(**task_of(env_kwargs))) != probe:
        raise ValueError(
            f"{run} started on {was.name!r} {was.digest} whose first {PROBE_PUSHES} pushes on its "
            f"task hashed {probe}; with the same settings they now hash {acts} (its models or "
            "code changed): it will not continue on another planner; start a new run"
        )
