"""The robust planner's information for learned agents: its belief, its particles' spread and,
for the hybrid, its proposed push.

Three modes (:data:`INFORMATION`, a run's ``information``): ``"belief"`` (``train.py
--observation calibrated``: the env's observation, believing with robust's calibrated model, and
the task's own action space, so DQN's discrete contact too), ``"spread"`` (``belief+spread``) and
``"residual"`` (the hybrid).

No torch here. Everything is computed from the public task, the observations and the actions
taken, never from the env's world or ``info``'s true pose (sensorless):

- the env believes with ``robust``'s calibrated model (``registry.make("robust").env_kwargs``),
  so the observation's pose *is* the planner's belief;
- a particle set of the start pose (the particles of :class:`baselines.particles.ParticlePlanner`,
  drawn from the task's ``start_noise``) follows every push executed, through the same
  calibrated model; its spread is three features: the std of the particles along and across the
  path (at the projection of their mean) and of their orientation, each over the start noise's
  std (1 at the start, clipped at ``SPREAD_MAX``);
- the hybrid ``robust+residual`` (:class:`ResidualAction`): the agent's action is a bounded
  residual (contact fraction, stroke) added to the action ``robust`` proposes; the observation
  adds that proposal. A zero residual executes the proposal bit for bit.

:class:`PlannerInformation` is the one implementation; the training wrappers
(:class:`SpreadObservation`, :class:`ResidualAction`, made by :func:`make_planner_env` as
``SensorlessPushPlanner-v0``) and the policy that runs a trained model on a plain env
(:class:`agents.policy.PlannerInfoPolicy`) both call it, so they see the same numbers.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

import push_env
from agents.base_planner import BasePlanner, recorded
from agents.rewards import RewardWeights, TrainingReward
from baselines.particles import ParticlePlanner
from baselines.sampling import decode_pose
from push_env.constants import START_NOISE
from push_env.mechanics.frames import wrap_angle_mod
from push_env.tasks import Task

PLANNER_ENV_ID = "SensorlessPushPlanner-v0"
PLANNER = "robust"  # the default planner whose information (for the hybrid: actions) agents get
#: information -> observation mode of train.py: the planner's belief and spread; the hybrid.
INFORMATION = ("belief", "spread", "residual")
#: The action keywords of the task that the ``"belief"`` information keeps (its own action space:
#: a discrete contact for DQN); ``"spread"`` and ``"residual"`` take the planner's.
ACTION_KEYS = ("push_length_action", "action_type", "n_actions", "n_push_lengths")
SPREAD_FEATURES = 3  # std along the path, across it, of the orientation (over the start's)
SPREAD_MAX = 100.0  # features clip here: 1 m and 1.7 rad with the default start noise
PROPOSAL_FEATURES = 2  # the planner's action: contact, stroke (in [-1, 1])


@dataclass(frozen=True)
class ResidualBounds:
    """How far the residual moves the planner's push: a residual of +-1 moves the contact by
    ``contact`` of the perimeter and the stroke by ``stroke`` steps (then clipped to the env's
    (0, step])."""

    contact: float = 0.05  # [perimeter fraction]
    stroke: float = 0.25  # [steps]

    def __post_init__(self) -> None:
        for name in ("contact", "stroke"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | float) or not (0 <= v <= 1):
                raise ValueError(f"ResidualBounds.{name} must be in [0, 1], got {v!r}")


def combine(proposal: np.ndarray, residual: np.ndarray, bounds: ResidualBounds) -> np.ndarray:
    """The executed action: ``proposal`` (contact, stroke in [-1, 1]) moved by ``residual``
    (in [-1, 1], clipped): the contact wraps around the perimeter, the stroke is clipped. A zero
    residual returns the proposal's bits unchanged (float32)."""
    r = np.asarray(residual, dtype=np.float64).reshape(-1)
    if r.shape != (2,) or not np.all(np.isfinite(r)):
        raise ValueError(f"residual must be two finite values, got {residual!r}")
    return combine_batch(np.asarray(proposal).reshape(1, 2), r.reshape(1, 2), bounds)[0]


def combine_batch(
    proposals: np.ndarray, residuals: np.ndarray, bounds: ResidualBounds
) -> np.ndarray:
    """:func:`combine` for N envs at once: proposals and residuals (N, 2) -> (N, 2) float32;
    ValueError naming a residual that is not finite."""
    p = np.asarray(proposals, dtype=np.float64).reshape(-1, 2)
    r = np.asarray(residuals, dtype=np.float64)
    if r.shape != p.shape or not np.all(np.isfinite(r)):
        raise ValueError(f"residuals must be {p.shape} finite values, got {residuals!r}")
    r = np.clip(r, -1.0, 1.0)
    a0 = p[:, 0] + 2.0 * bounds.contact * r[:, 0]  # s = (a + 1) / 2: a moves twice as far as s
    a0 = np.where((a0 >= -1.0) & (a0 <= 1.0), a0, (a0 + 1.0) % 2.0 - 1.0)
    a1 = np.minimum(np.maximum(p[:, 1] + 2.0 * bounds.stroke * r[:, 1], -1.0), 1.0)
    return np.stack([a0, a1], axis=1).astype(np.float32)


def spread_scale(task: Task) -> tuple[float, float]:
    """[m, rad] the spread's unit: the task's start noise (the default's where it is 0)."""
    sxy, sth = task.start_noise
    return (sxy if sxy > 0 else START_NOISE[0], sth if sth > 0 else START_NOISE[1])


def particle_spread(task: Task, scale: np.ndarray, p: np.ndarray) -> np.ndarray:
    """Std of particles ``p`` (P, 3) along and across ``task``'s path (at their mean's
    projection) and of their orientation, over ``scale``, clipped to ``SPREAD_MAX``."""
    mean = p[:, :2].mean(axis=0)
    path = task.path
    progress = float(path.project(mean)[0])
    tx, ty = path.tangent_at(min(progress, path.length - 1e-6))
    dx, dy = p[:, 0] - mean[0], p[:, 1] - mean[1]
    along, across = dx * tx + dy * ty, dy * tx - dx * ty
    th = wrap_angle_mod(p[:, 2] - p[0, 2])
    return np.minimum(np.array([along.std(), across.std(), th.std()]) / scale, SPREAD_MAX)


class PlannerInformation:
    """The planner's information, updated from observations and executed actions only.

    ``planner`` is a :class:`ParticlePlanner` of the task (default: ``base``'s, whose default is
    ``robust`` as the code defines it now, :class:`agents.base_planner.BasePlanner`); with
    ``propose`` it plans every push (:attr:`proposal`), else it only carries particles.
    :meth:`start` after ``reset``, :meth:`step` after every push; both return the features
    (the observation, the spread, and with ``propose`` the proposal).
    """

    def __init__(
        self,
        task: Task,
        planner: ParticlePlanner | None = None,
        propose: bool = False,
        base: BasePlanner | None = None,
    ):
        if not task.push_length_action or task.discrete_actions is not None:
            raise ValueError(
                "the planner's information needs robust's action space (continuous contact and "
                f"push length), got action_type={task.action_type!r}, "
                f"push_length_action={task.push_length_action!r}"
            )
        self.task = task
        self.base = base if base is not None else BasePlanner.current(PLANNER)
        self.planner = planner if planner is not None else self.base.build(task)
        if not isinstance(self.planner, ParticlePlanner):
            raise ValueError(f"planner must be a ParticlePlanner, got {self.planner!r}")
        self.propose = bool(propose)
        self.codec = task.codec
        sxy, sth = spread_scale(task)
        self.scale = np.array([sxy, sxy, sth])
        self.proposal: np.ndarray | None = None
        self._belief: np.ndarray | None = None

    @property
    def size(self) -> int:
        """Features beyond the observation."""
        return SPREAD_FEATURES + PROPOSAL_FEATURES * self.propose

    def observation_space(self, base: spaces.Box) -> spaces.Box:
        """``base`` (the env's observation space) with the features appended."""
        low = [base.low, np.zeros(SPREAD_FEATURES, np.float32)]
        high = [base.high, np.full(SPREAD_FEATURES, SPREAD_MAX, np.float32)]
        if self.propose:
            low.append(-np.ones(PROPOSAL_FEATURES, np.float32))
            high.append(np.ones(PROPOSAL_FEATURES, np.float32))
        return spaces.Box(np.concatenate(low), np.concatenate(high), dtype=np.float32)

    def start(self, obs: np.ndarray) -> np.ndarray:
        """Particles drawn around the believed start pose; the features of ``obs``."""
        self._belief = decode_pose(np.asarray(obs, dtype=float))
        if self.propose:
            self.proposal = self._plan(obs, start=True)
        else:
            self.planner.reset(self._belief)
        return self.features(obs)

    def step(self, action: np.ndarray, obs: np.ndarray) -> np.ndarray:
        """The particles after the push ``action`` (executed from the last belief); the
        features of the next observation ``obs``."""
        if self._belief is None:
            raise RuntimeError("call start() before step()")
        pl = self.planner
        same = self.proposal is not None and np.array_equal(
            np.asarray(action, np.float32).reshape(-1), self.proposal
        )
        if not same:  # the planner foresaw its own push (``_next``); this one it must follow
            pl._next = self._outcome(self._belief, action)
        belief = decode_pose(np.asarray(obs, dtype=float))
        self._belief = belief
        if self.propose:
            self.proposal = self._plan(obs, start=False)
        elif self.task.closed_loop:
            pl.reset(belief)
        else:
            pl._advance()
        return self.features(obs)

    def _plan(self, obs: np.ndarray, start: bool) -> np.ndarray:
        action, _ = self.planner.predict(
            np.asarray(obs), episode_start=np.array([start]), deterministic=True
        )
        return np.asarray(action, dtype=np.float32).reshape(-1)

    def _outcome(self, belief: np.ndarray, action: np.ndarray) -> np.ndarray:
        """The particles (P, 3) after ``action`` is executed from ``belief`` (the planner's
        model, as for its own candidates); unchanged where the disc cannot reach the contact
        (the env then does not push)."""
        pl = self.planner
        assert pl.particles is not None
        s, length = self.codec.decode(action)
        if not bool(pl.polygon.reachable(np.array([s]), self.task.pusher_radius)[0]):
            return pl.particles.copy()
        points, normals = pl.points, pl.normals
        try:  # the planner's own prediction of candidate pushes, for this one contact
            pl.points, pl.normals, _ = pl.polygon.point_at(np.array([s]))
            out = pl._outcomes(belief, np.zeros(1, dtype=int), np.array([length]))[:, 0]
        finally:
            pl.points, pl.normals = points, normals
        out[:, 2] = wrap_angle_mod(out[:, 2])
        return out

    def spread(self) -> np.ndarray:
        """Std of the particles along and across the path and of their orientation, over the
        start noise's, clipped to ``SPREAD_MAX`` (float64, 3)."""
        p = self.planner.particles
        assert p is not None
        return particle_spread(self.task, self.scale, p)

    def features(self, obs: np.ndarray) -> np.ndarray:
        """``obs`` with the spread (and the proposal) appended, float32."""
        parts = [np.asarray(obs, dtype=np.float32).reshape(-1), self.spread().astype(np.float32)]
        if self.propose:
            assert self.proposal is not None
            parts.append(self.proposal)
        return np.concatenate(parts)


class SpreadObservation(gym.Wrapper):
    """Observation ``belief+spread``: the env's (calibrated) belief observation and the spread of
    the planner's particles that follow the pushes executed. Actions pass through."""

    def __init__(self, env: gym.Env, base: BasePlanner | None = None) -> None:
        super().__init__(env)
        self.information = PlannerInformation(env.unwrapped.task, base=base)
        self.observation_space = self.information.observation_space(env.observation_space)

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        return self.information.start(obs), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        obs, reward, terminated, truncated, info = self.env.step(action)
        return self.information.step(action, obs), reward, terminated, truncated, info


class ResidualAction(gym.Wrapper):
    """The hybrid ``robust+residual``: the action is a residual in ``[-1, 1]^2`` added to the
    push ``robust`` proposes (:func:`combine`, :class:`ResidualBounds`); the observation is the
    belief, the spread and the proposal. ``info["executed_action"]`` is the push made."""

    def __init__(
        self, env: gym.Env, bounds: ResidualBounds | None = None, base: BasePlanner | None = None
    ) -> None:
        super().__init__(env)
        self.bounds = bounds or ResidualBounds()
        self.information = PlannerInformation(env.unwrapped.task, propose=True, base=base)
        self.observation_space = self.information.observation_space(env.observation_space)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)

    def reset(self, **kwargs: Any) -> tuple[np.ndarray, dict[str, Any]]:
        obs, info = self.env.reset(**kwargs)
        return self.information.start(obs), info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        assert self.information.proposal is not None, "call reset() before step()"
        executed = combine(self.information.proposal, action, self.bounds)
        obs, reward, terminated, truncated, info = self.env.step(executed)
        info["executed_action"] = executed
        return self.information.step(executed, obs), reward, terminated, truncated, info


def planner_env_kwargs(base: BasePlanner | None = None, **task: Any) -> dict[str, Any]:
    """``gym.make("SensorlessPush-v0")`` keywords of the task with the planner's belief model
    and action space (``registry.make(base.name).env_kwargs``; default ``robust``)."""
    return (base or BasePlanner.current(PLANNER)).env_kwargs(**task)


def keeps_own_actions(information: str | None, task: dict[str, Any]) -> bool:
    """Whether a run of ``information`` on ``task`` keeps the task's action space (a
    ``"belief"`` run with a discrete contact) instead of the planner's (contact and push
    length)."""
    return information == "belief" and task.get("action_type") == "discrete"


def belief_env_kwargs(planner_kwargs: dict[str, Any], task: dict[str, Any]) -> dict[str, Any]:
    """The env keywords of the ``"belief"`` information: the planner's (its belief model),
    with the task's action space where the task names a discrete one (then no push length)."""
    if keeps_own_actions("belief", task):
        kw = {**planner_kwargs, **{k: task[k] for k in ACTION_KEYS if k in task}}
        kw["push_length_action"] = False
        return kw
    return planner_kwargs


def information_env_kwargs(
    information: str, base: BasePlanner | None = None, **task: Any
) -> dict[str, Any]:
    """The ``SensorlessPush-v0`` keywords under the wrapper of ``information``: the task's with
    the planner's belief model and action space (``"belief"``: the task's own action space
    where it names one, :data:`ACTION_KEYS`). ValueError naming an unknown information or a
    keyword that is the planner's."""
    if information not in INFORMATION:
        raise ValueError(f"information must be one of {list(INFORMATION)}, got {information!r}")
    own = ACTION_KEYS if information == "belief" else ()
    for key in ("push_length_action", "action_type", "belief_model"):
        if key in task and key not in own:
            raise ValueError(f"{key} is the planner's, do not pass {key}=")
    kwargs = (base or BasePlanner.current(PLANNER)).env_kwargs(**task)
    return belief_env_kwargs(kwargs, task) if information == "belief" else kwargs


def make_planner_env(
    information: str = "spread",
    residual_contact: float = ResidualBounds.contact,
    residual_stroke: float = ResidualBounds.stroke,
    render_mode: str | None = None,
    planner: dict[str, Any] | None = None,
    reward: dict[str, Any] | None = None,
    **task: Any,
) -> gym.Env:
    """``SensorlessPushPlanner-v0``: SensorlessPush-v0 on ``task`` with the planner's belief
    model and actions, wrapped for ``information`` (``"belief"``: the belief only, no wrapper,
    with the task's own action space where it names one (:data:`ACTION_KEYS`: a discrete
    contact); ``"spread"``: :class:`SpreadObservation`; ``"residual"``: :class:`ResidualAction`).
    ``planner`` is the base planner's record (:meth:`BasePlanner.to_dict`; None: ``robust`` as
    the code defines it now); ``reward`` the training reward's weights (:class:`RewardWeights`;
    None: the env's reward). Every keyword is plain data (a run's config)."""
    base = recorded({"planner": planner})
    weights = RewardWeights.of(reward)
    kwargs = information_env_kwargs(information, base, **task)
    env: gym.Env = push_env.SensorlessPushEnv(render_mode=render_mode, **kwargs)
    if weights is not None:
        env = TrainingReward(env, weights)
    if information == "belief":
        return env
    if information == "spread":
        return SpreadObservation(env, base)
    return ResidualAction(env, ResidualBounds(residual_contact, residual_stroke), base)


def register() -> None:
    """Register ``SensorlessPushPlanner-v0`` with Gymnasium (idempotent)."""
    if PLANNER_ENV_ID not in gym.registry:
        gym.register(id=PLANNER_ENV_ID, entry_point="agents.wrappers:make_planner_env")


def residual_bounds_of(env_kwargs: dict[str, Any]) -> ResidualBounds:
    """The residual's bounds recorded in a run's ``env_kwargs``."""
    return ResidualBounds(
        float(env_kwargs.get("residual_contact", ResidualBounds.contact)),
        float(env_kwargs.get("residual_stroke", ResidualBounds.stroke)),
    )
