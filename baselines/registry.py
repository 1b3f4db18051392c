"""Every policy, named once: ``name -> PolicySpec`` (how to build it, what env it needs).

A :class:`PolicySpec` says how to run a named policy on a task:

- ``spec.env_kwargs(**task)``: the ``gym.make("SensorlessPush-v0", ...)`` keywords, i.e. the
  task's keywords plus what the policy needs (``push_length_action``, ``observation``) and the
  env's ``belief_model``: a planner plans from the belief its own model produces, so the env
  is made believing with that model (a name, or the model object itself: the calibrated
  model, the cloned world);
- ``spec.build(env.unwrapped.task)``: the policy (SB3's ``predict``), built from the public
  :class:`push_env.tasks.Task` only; it never changes the env.

::

    from baselines import registry

    spec = registry.make("robust")
    env = gym.make(push_env.ENV_ID, **spec.env_kwargs(shape="triangle"))
    policy = spec.build(env.unwrapped.task)

The planners of this package register here on import. The learned agents (``learned``,
``learned-true``, ``learned-multi``, ``learned-multi-true``, and any ``model.zip`` path)
register when ``agents`` (or ``agents.pretrained``) is imported, which imports no torch:
floors above ``agents`` (experiments, the CLI) import it before listing or making names;
this floor never imports ``agents``. :func:`installed` tells which names can run here (the
learned ones need the ``rl`` extra) without importing torch.

| name | policy | env's belief model |
|---|---|---|
| ``analytic`` | the paper's Algorithm 1, Eq. 1/2 model | ``paper`` |
| ``analytic-ls`` | Algorithm 1, limit-surface model | ``limit_surface`` |
| ``random`` | uniformly random contacts (seed 0) | the task's |
| ``calibrated`` | Algorithm 1, calibrated model | calibrated |
| ``particles`` | particles over the start pose, one-step target | calibrated |
| ``particles-point`` | ``particles`` with a point belief | calibrated |
| ``robust`` | the best foreseen of several particle plans over pose and priors | calibrated |
| ``robust-narrow`` | one plan in the presets' prior (``robust`` before) | calibrated |
| ``robust-nominal`` | ``robust`` without the prior (pose only) | calibrated |
| ``robust-point`` | ``robust-nominal`` with a point belief | calibrated |
| ``robust-parametric`` | ``robust-nominal`` without the residual table | fitted disc table |
| ``world-model`` | ``robust-nominal`` predicting with a cloned pymunk world | cloned world |
"""

from __future__ import annotations

import importlib.util
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from baselines.particles import ParticlePlanner, ParticleSettings
from baselines.sampling import RandomPolicy, SamplingPlanner
from calibrate.variants import PhysicsPrior
from push_env.tasks import Task

__all__ = [
    "EXTRAS",
    "PolicySpec",
    "extra_installed",
    "installed",
    "make",
    "names",
    "register",
    "register_resolver",
]

#: pip extra -> the top-level modules it installs (checked with find_spec, never imported).
EXTRAS: dict[str, tuple[str, ...]] = {"rl": ("torch", "stable_baselines3")}


def extra_installed(extra: str | None) -> bool:
    """Whether the modules of pip extra ``extra`` are importable (None: the core install)."""
    if extra is None:
        return True
    if extra not in EXTRAS:
        raise ValueError(f"unknown extra {extra!r}; known: {sorted(EXTRAS)}")
    return all(importlib.util.find_spec(m) is not None for m in EXTRAS[extra])


@dataclass(frozen=True)
class PolicySpec:
    """A named policy: how to build it from a task and which env it needs.

    ``build(task)`` makes the policy from the env's :class:`Task`; ``env`` are the
    ``gym.make`` keywords the policy needs; ``belief`` the env's belief model (a model name,
    or a function of the nominal task returning the model object; None: the task's own);
    ``extra`` the pip extra it needs (None: the core install); ``shapes`` the shapes a
    learned policy was trained on (None: any shape).
    """

    name: str
    description: str
    build: Callable[[Task], Any]
    env: Mapping[str, Any] = field(default_factory=dict)
    belief: str | Callable[[Task], Any] | None = None
    extra: str | None = None
    shapes: tuple[str, ...] | None = None

    def check(self, task: Mapping[str, Any]) -> None:
        """ValueError naming both when a keyword the user gave in ``task`` conflicts with what
        the policy needs (an observation it was not trained with, a shape it was not trained
        on), which :meth:`env_kwargs` would otherwise override."""
        for key, need in self.env.items():
            if key in task and task[key] != need:
                raise ValueError(
                    f"policy {self.name!r} needs {key} {need!r}, but {key} {task[key]!r} was "
                    "asked (refused, not overridden)"
                )
        shape = task.get("shape")
        if self.shapes is not None and shape is not None and shape not in self.shapes:
            raise ValueError(
                f"policy {self.name!r} was trained on shapes {list(self.shapes)}, but shape "
                f"{shape!r} was asked"
            )

    def env_kwargs(self, **task: Any) -> dict[str, Any]:
        """``gym.make`` keywords for this policy on the task given by ``task`` (its keywords,
        overridden by what the policy needs, with ``belief_model`` set to the policy's)."""
        kw = {**task, **self.env}
        if isinstance(self.belief, str):
            kw["belief_model"] = self.belief
        elif self.belief is not None:
            config = {k: v for k, v in kw.items() if k not in ("render_mode", "belief_model")}
            kw["belief_model"] = self.belief(Task.make(**config))
        return kw

    @property
    def installed(self) -> bool:
        """Whether the policy's extra is installed (no import of it)."""
        return extra_installed(self.extra)


_REGISTRY: dict[str, PolicySpec] = {}
_RESOLVERS: list[Callable[[str], PolicySpec | None]] = []


def register(spec: PolicySpec, *, replace: bool = False) -> PolicySpec:
    """Add ``spec`` under ``spec.name``; a name is registered once (ValueError) unless
    ``replace``."""
    if spec.name in _REGISTRY and not replace and _REGISTRY[spec.name] is not spec:
        raise ValueError(f"policy {spec.name!r} is already registered")
    if spec.extra is not None and spec.extra not in EXTRAS:
        raise ValueError(f"unknown extra {spec.extra!r}; known: {sorted(EXTRAS)}")
    _REGISTRY[spec.name] = spec
    return spec


def register_resolver(resolve: Callable[[str], PolicySpec | None]) -> None:
    """Add a function that makes a spec for names outside the registry (a model path), or None."""
    if resolve not in _RESOLVERS:
        _RESOLVERS.append(resolve)


def names() -> list[str]:
    """The registered policy names, in registration order."""
    return list(_REGISTRY)


def installed() -> list[str]:
    """The registered names whose extra is installed here (torch is not imported)."""
    return [n for n, spec in _REGISTRY.items() if spec.installed]


def make(name: str) -> PolicySpec:
    """The spec of policy ``name`` (or of a path a resolver knows, e.g. a ``model.zip``).

    ValueError naming the known policies for an unknown name.
    """
    spec = _REGISTRY.get(name)
    if spec is not None:
        return spec
    for resolve in _RESOLVERS:
        spec = resolve(name)
        if spec is not None:
            return spec
    paths = " or a path to a model.zip" if _RESOLVERS else ""
    raise ValueError(f"unknown policy {name!r}; known: {names()}{paths}")


# ------------------------------------------------------------------------------ the planners
def _calibrated(task: Task) -> Any:
    from calibrate.task_models import TaskModels

    return TaskModels.of_task(task).calibrated


def _parametric_table(task: Task) -> Any:
    from calibrate.task_models import TaskModels

    return TaskModels.of_task(task).parametric_table


def _world_clone(task: Task) -> Any:
    """The env's cloned world if it believes with one (planner and belief share one world,
    as the pinned numbers were measured), else a new one of the task's nominal world."""
    from baselines.world_model import WorldCloneModel

    if isinstance(task.belief_model, WorldCloneModel):
        return task.belief_model
    return WorldCloneModel(task.polygon, task.world_params)


def _sampling(name: str, description: str, model: Callable[[Task], Any]) -> PolicySpec:
    return PolicySpec(
        name,
        description,
        build=lambda task: SamplingPlanner.from_task(task, model=model(task)),
        belief=model,
    )


def _prior_models(task: Task) -> Any:
    """The models of the worlds of :data:`PRIOR` (the calibrated model plus each world's change)."""
    from calibrate.task_models import TaskModels
    from calibrate.variants import variant_models

    return variant_models(TaskModels.of_task(task), PRIOR)


def _robust(task: Task) -> Any:
    """robust: of :data:`ROBUST_PLANS`, the plan whose foreseen end in the worlds of
    :data:`JUDGE_PRIORS` scores best (:class:`baselines.plan_selection.PlanSelector`)."""
    from baselines.plan_selection import PlanSelector
    from calibrate.task_models import TaskModels
    from calibrate.variants import variant_models

    models = TaskModels.of_task(task)

    def worlds(priors: tuple[PhysicsPrior, ...]) -> list[Any]:
        return [m for p in priors for m in variant_models(models, p)]

    plans = [ParticlePlanner.from_task(task, worlds(p), st) for p, st in ROBUST_PLANS]
    judge = ParticlePlanner.from_task(task, worlds(JUDGE_PRIORS), ROBUST_SETTINGS)
    return PlanSelector(plans, task, judge=judge, **ROBUST_SELECTION)


def _particles(
    name: str,
    description: str,
    model: Callable[[Task], Any],
    settings: ParticleSettings,
    belief: Callable[[Task], Any] | None = None,
) -> PolicySpec:
    return PolicySpec(
        name,
        description,
        build=lambda task: ParticlePlanner.from_task(task, model(task), settings),
        env={"push_length_action": True},  # the stroke of the final approach
        belief=model if belief is None else belief,
    )


#: The particle planner over the start pose only; robust-nominal, robust-parametric.
NOMINAL_SETTINGS = ParticleSettings()
#: robust: particles over the pose and the physics prior. Its orientations spread with the
#: unknown CoM, so that spread is priced higher than the default's 10. The prior's worlds end a plan
#: spread unevenly along the path (-0.04 to +0.12 m: studies/end_bias/end_bias.json), so the last
#: push puts their median on the goal, not their mean. The weights and the end's
#: acceptance bar are the pick of experiments.tune_robust (studies/tune_robust/tuning.json):
#: 48 candidates on the tuning seeds 0-49 of every robustness target, the least
#: worst ratio to its bounds (0.57, against 0.89 for orientation price 30, lateral weight 1 and
#: a 1 cm bar before it).
ROBUST_SETTINGS = ParticleSettings(
    orientation_weight=80.0, lateral_weight=2.0, accept_error=0.015, end_statistic="median"
)
#: What robust is told of the physics it cannot measure: the randomize presets' ranges (a CoM
#: within 3 cm, contact and floor coefficients in 0.35 +- 0.1), as 16 worlds.
PRIOR = PhysicsPrior()
#: robust's plans beyond the prior it was tuned in (studies/robust_beyond_prior): the prior's
#: core (the worlds above, the rotation after a push on the square-root floor law that pymunk
#: pushes follow, calibrate.variants) and a wide prior of what ordinary materials and the box's
#: floor span (push_env.randomize: contact 0.1-0.8 from polished plastic to rubber, floor
#: 0.1-0.6, a CoM up to 8 cm off the centroid)
CORE_PRIOR = replace(PRIOR, n_variants=8, slide_rotation_exponent=0.5)
WIDE_PRIOR = replace(
    PRIOR,
    com_offset=0.08,
    contact_friction=(0.1, 0.8),
    floor_friction=(0.1, 0.6),
    n_variants=24,
    slide_rotation_exponent=0.5,
)
JUDGE_PRIORS = (CORE_PRIOR, WIDE_PRIOR)  # the worlds every plan is judged in: core first
#: What robust is told of the physics, as one envelope: the widest prior it judges its plans in
#: (the suite marks each world inside or outside it, experiments.robustness)
ROBUST_PRIOR = WIDE_PRIOR
#: the plans robust chooses among (priors, settings): robust-narrow's, the same with the
#: square-root floor law, and eight over the core and wide worlds (orientation price,
#: target ahead, and whether the last push places the core's or every world's median)
ROBUST_PLANS: tuple[tuple[tuple[PhysicsPrior, ...], ParticleSettings], ...] = (
    ((PRIOR,), ROBUST_SETTINGS),
    ((replace(PRIOR, slide_rotation_exponent=0.5),), ROBUST_SETTINGS),
    *(
        (JUDGE_PRIORS, replace(ROBUST_SETTINGS, orientation_weight=w, lookahead_steps=a, **e))
        for w in (40.0, 80.0)
        for a in (0.3, 0.5)
        for e in ({"end_worlds": CORE_PRIOR.n_variants}, {})
    ),
)
#: how a plan's foreseen end is scored (baselines.plan_selection): the core's median off the
#: goal plus 0.3 x the CVaR of the worst 10 % of every world's distance (the pick of
#: tail prices 0, 0.1, 0.3 on tuning seeds 0-19: studies/robust_beyond_prior)
ROBUST_SELECTION = {"core_worlds": CORE_PRIOR.n_variants, "tail_weight": 0.3, "tail_level": 0.9}
PARTICLES_SETTINGS = ParticleSettings(lookahead_steps=1.0)  # the paper's one-step target
POINT_SETTINGS = ParticleSettings(n_particles=1)
PARTICLES_POINT_SETTINGS = ParticleSettings(n_particles=1, lookahead_steps=1.0)
WORLD_MODEL_SETTINGS = ParticleSettings(
    n_particles=8, n_contacts=64, n_end_contacts=6, n_end_lengths=6
)

for _spec in (
    PolicySpec(
        "analytic",
        "the paper's Algorithm 1 with its Eq. 1/2 model",
        build=lambda task: SamplingPlanner.from_task(task, model="paper"),
        belief="paper",
    ),
    PolicySpec(
        "analytic-ls",
        "Algorithm 1 with the limit-surface model",
        build=lambda task: SamplingPlanner.from_task(task, model="limit_surface"),
        belief="limit_surface",
    ),
    PolicySpec(
        "random",
        "uniformly random contacts (seed 0): the floor to beat",
        build=lambda task: RandomPolicy.from_task(task, seed=0),
    ),
    _sampling("calibrated", "Algorithm 1 with the calibrated model", _calibrated),
    _particles(
        "particles",
        "particles over the start pose, one-step target, calibrated model",
        _calibrated,
        PARTICLES_SETTINGS,
    ),
    PolicySpec(
        "robust",
        "of several particle plans over the pose and a physics prior, the one whose foreseen "
        "end across a wide prior is best: the best sensorless planner",
        build=_robust,
        env={"push_length_action": True},  # the stroke of the final approach
        belief=_calibrated,
    ),
    _particles(
        "robust-narrow",
        "ablation: robust's plan in the prior it was tuned in alone (particles over the pose "
        "and the presets' physics, half-step target)",
        _prior_models,
        ROBUST_SETTINGS,
        belief=_calibrated,
    ),
    _particles(
        "particles-point",
        "ablation: particles with a point belief",
        _calibrated,
        PARTICLES_POINT_SETTINGS,
    ),
    _particles(
        "robust-nominal",
        "ablation: robust without the physics prior (particles over the start pose only)",
        _calibrated,
        NOMINAL_SETTINGS,
    ),
    _particles(
        "robust-point", "ablation: robust-nominal with a point belief", _calibrated, POINT_SETTINGS
    ),
    _particles(
        "robust-parametric",
        "ablation: robust-nominal with the fitted disc model only (no residual table)",
        _parametric_table,
        NOMINAL_SETTINGS,
    ),
    _particles(
        "world-model",
        "robust-nominal predicting with cloned pymunk worlds (8 particles, 64 contacts)",
        _world_clone,
        WORLD_MODEL_SETTINGS,
    ),
):
    register(_spec)
