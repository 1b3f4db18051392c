"""Trained models as policies with SB3's ``predict``, runnable on any SensorlessPush env.

A model's ``config.yml`` (written by ``train.py`` beside ``model.zip``) says which algorithm
made it and on which task distribution. ``LearnedPolicy`` adapts the model to the env it
runs on: it appends the shape one-hot a multi-shape model expects, and converts between the
discrete (DQN) and continuous contact actions, which name the same perimeter fractions.
"""

from __future__ import annotations

import json
import warnings
import zipfile
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import yaml

from agents.models import ALGOS, algo_class
from agents.tasks import shape_features
from push_env.mechanics.actions import ActionCodec
from push_env.tasks import Task


def resolve(path: str | Path) -> tuple[Path, dict[str, Any]]:
    """(model zip, run config) of a run folder, a ``model.zip`` or a shipped ``name.zip``.

    The config is ``<name>.yml`` beside ``<name>.zip``, else ``config.yml`` in its folder (if
    it is one of ours), else empty (the algorithm is then read from the zip).
    """
    p = Path(path)
    if p.is_dir():
        p = p / "model.zip"
    if not p.exists() and p.suffix != ".zip" and p.with_suffix(".zip").exists():
        p = p.with_suffix(".zip")
    if not p.exists():
        raise FileNotFoundError(f"no model at {path}")
    for cfg in (p.with_suffix(".yml"), p.parent / "config.yml"):
        if cfg.exists():
            try:
                data = yaml.safe_load(cfg.read_text())
            except yaml.YAMLError:  # not ours (rl-zoo writes Python-tagged YAML)
                continue
            if isinstance(data, dict) and "algo" in data:
                return p, data
    return p, {}


def guess_algo(model_zip: str | Path) -> str:
    """The algorithm of an SB3 zip, from its policy class's module (PPO, SAC or DQN)."""
    with zipfile.ZipFile(model_zip) as z:
        data = json.loads(z.read("data"))
    module = str(data.get("policy_class", {}).get("__module__", ""))
    for algo in ALGOS:
        if f".{algo}." in module:
            return algo
    if "common.policies" in module:  # ActorCriticPolicy: the on-policy algorithm here is PPO
        return "ppo"
    raise ValueError(f"cannot tell the algorithm of {model_zip} (policy module {module!r})")


class LearnedPolicy:
    """An SB3 model behind SB3's ``PolicyPredictor.predict``, adapted to one env.

    ``shapes`` are the shapes of the model's training distribution (a one-hot of
    ``shape_index`` is appended to each observation when there are several); ``action_space``
    is the env's, into which the model's actions are converted when the two differ.
    """

    def __init__(
        self,
        model: Any,
        *,
        shapes: tuple[str, ...] = ("box",),
        shape_index: int = 0,
        action_space: gym.Space | None = None,
        config: dict[str, Any] | None = None,
    ) -> None:
        self.model = model
        self.shapes = tuple(shapes)
        self.shape_index = int(shape_index)
        self.action_space = action_space if action_space is not None else model.action_space
        self.config = config or {}

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, Any]:
        """SB3's ``predict`` for one observation (D,) or a batch (N, D)."""
        obs = np.asarray(observation, dtype=np.float32)
        want = self.model.observation_space.shape[-1]
        if obs.shape[-1] != want:
            obs = shape_features(obs, self.shape_index, len(self.shapes))
        action, state = self.model.predict(
            obs, state=state, episode_start=episode_start, deterministic=deterministic
        )
        return convert_action(action, self.model.action_space, self.action_space), state


class PlannerInfoPolicy:
    """A model trained on the planner's information (``SensorlessPushPlanner-v0``) as a policy
    on the plain env of its task (made with ``robust``'s ``env_kwargs``), with SB3's ``predict``.

    It computes the model's observation from the env's observations and its own actions with
    :class:`agents.wrappers.PlannerInformation`, exactly as the training wrapper did; with
    ``information="residual"`` (the hybrid ``robust+residual``) the model's action is a residual
    on the planner's proposal (:func:`agents.wrappers.combine`). ``base`` is the planner the
    model was trained on (:class:`agents.base_planner.BasePlanner`, recorded in its config;
    default ``robust`` as the code defines it now). One env at a time (stateful).
    """

    def __init__(
        self,
        model: Any,
        task: Task,
        *,
        information: str = "spread",
        bounds: Any = None,
        config: dict[str, Any] | None = None,
        base: Any = None,
    ) -> None:
        from agents.wrappers import INFORMATION, PlannerInformation, ResidualBounds

        if information not in INFORMATION:
            raise ValueError(f"information must be one of {list(INFORMATION)}, got {information!r}")
        self.model = model
        self.residual = information == "residual"
        self.bounds = bounds or ResidualBounds()
        self.information = PlannerInformation(task, propose=self.residual, base=base)
        self.action_space = task.action_space
        self.config = config or {}
        self._last: np.ndarray | None = None

    def predict(
        self,
        observation: np.ndarray,
        state: Any = None,
        episode_start: np.ndarray | None = None,
        deterministic: bool = False,
    ) -> tuple[np.ndarray, Any]:
        """SB3's ``predict`` for one observation (D,) or a batch of one (1, D)."""
        from agents.wrappers import combine

        obs = np.asarray(observation, dtype=np.float32)
        batch = obs.ndim == 2
        if batch:
            if obs.shape[0] != 1:
                raise ValueError(f"PlannerInfoPolicy serves one env at a time, got {obs.shape[0]}")
            obs = obs[0]
        start = self._last is None or (
            episode_start is not None and bool(np.asarray(episode_start).reshape(-1)[0])
        )
        info = self.information
        features = info.start(obs) if start else info.step(self._last, obs)
        action, _ = self.model.predict(features, deterministic=deterministic)
        action = np.asarray(action, dtype=np.float32).reshape(-1)
        if self.residual:
            assert info.proposal is not None
            action = combine(info.proposal, action, self.bounds)
        self._last = action
        return (action[None] if batch else action), state


def _contact_codec(space: gym.Space) -> ActionCodec:
    """The codec of ``space``'s contacts (the step does not matter: lengths are not converted)."""
    n = int(space.n) if isinstance(space, gym.spaces.Discrete) else None
    return ActionCodec(1.0, n_actions=n)


def convert_action(action: np.ndarray, src: gym.Space, dst: gym.Space) -> np.ndarray:
    """An action of ``src`` as the action of ``dst`` with the same contact (perimeter fraction).

    Discrete k names ``s = (k + 0.5) / n``; continuous a names ``s = (a + 1) / 2``
    (:class:`push_env.mechanics.actions.ActionCodec`).
    """
    if src == dst:
        return action
    is_box = isinstance(dst, gym.spaces.Box)
    if not isinstance(dst, gym.spaces.Discrete) and not (is_box and dst.shape[-1] == 1):
        raise ValueError(f"cannot convert actions of {src} into {dst}")
    s = _contact_codec(src).fractions(action)
    out = _contact_codec(dst).encode(s)
    return out if not is_box else out.astype(dst.dtype)


def load_policy(
    path: str | Path,
    env: Task | gym.Env | None = None,
    device: str = "cpu",
    config: dict[str, Any] | None = None,
) -> LearnedPolicy | PlannerInfoPolicy:
    """Load a trained model (run folder or zip) as a policy for a task (SB3's ``predict``).

    ``env`` is the :class:`push_env.tasks.Task` to run on, or an env (its
    ``unwrapped.task``). Warns when the task differs from the one the model was trained on in
    what the model cannot see (observation mode, path); raises if the task's shape is not
    among a multi-shape model's shapes. ``config``: the run's config (default: found beside
    the zip). A model trained on the planner's information needs the task (it is a
    :class:`PlannerInfoPolicy`).
    """
    model_zip, found = resolve(path)
    config = found if config is None else config
    algo = config.get("algo") or guess_algo(model_zip)
    model = algo_class(algo).load(model_zip, device=device)
    information = config.get("env_kwargs", {}).get("information")
    if information not in (None, "belief"):  # "belief": the env's observation, a plain policy
        return _planner_info_policy(model_zip, model, env, information, config)
    shapes = tuple(config.get("tasks", {}).get("shapes", ("box",)))
    index = 0
    action_space = None
    task = env if isinstance(env, Task) or env is None else env.unwrapped.task
    if task is not None:
        action_space = task.action_space
        env_dim = task.observation_space.shape[-1]
        model_dim = model.observation_space.shape[-1]
        if env_dim != model_dim:
            if env_dim + len(shapes) != model_dim:
                raise ValueError(
                    f"{model_zip}: the model observes {model_dim} values, the env {env_dim}"
                )
            if task.shape not in shapes:
                raise ValueError(
                    f"{model_zip} was trained on shapes {list(shapes)}, not {task.shape!r}"
                )
            index = shapes.index(task.shape)
        _warn_mismatch(model_zip, config.get("task", {}), _task_dict(task), shapes)
    return LearnedPolicy(
        model, shapes=shapes, shape_index=index, action_space=action_space, config=config
    )


def _planner_info_policy(
    model_zip: Path, model: Any, env: Task | gym.Env | None, information: str, config: dict
) -> PlannerInfoPolicy:
    from agents.base_planner import recorded
    from agents.wrappers import residual_bounds_of

    if env is None:
        raise ValueError(f"{model_zip} was trained on the planner's information: give its task")
    task = env if isinstance(env, Task) else env.unwrapped.task
    policy = PlannerInfoPolicy(
        model,
        task,
        information=information,
        bounds=residual_bounds_of(config["env_kwargs"]),
        config=config,
        base=recorded(config["env_kwargs"]),  # the planner it was trained on, as recorded
    )
    want = model.observation_space.shape[-1]
    have = task.observation_space.shape[-1] + policy.information.size
    if want != have:
        raise ValueError(f"{model_zip}: the model observes {want} values, the env gives {have}")
    shapes = tuple(config.get("tasks", {}).get("shapes", (task.shape,)))
    _warn_mismatch(model_zip, config.get("task", {}), _task_dict(task), shapes)
    return policy


def _task_dict(task: Task) -> dict[str, Any]:
    """The task's keywords that a model's ``config.yml`` records (as plain data)."""

    def plain(spec: Any) -> Any:
        return spec if isinstance(spec, str) else [list(p) for p in spec]

    belief = task.belief_model
    return {
        "shape": plain(task.shape),
        "path": plain(task.path_spec),
        "step_size": task.step_size,
        "observation": task.observation,
        "belief_model": belief if isinstance(belief, str) else getattr(belief, "name", None),
    }


def _warn_mismatch(
    name: Path, trained: dict[str, Any], task: dict[str, Any], shapes: tuple[str, ...]
) -> None:
    notes = []
    for key in ("observation", "path", "step_size", "belief_model"):
        if key in trained and trained[key] != task.get(key):
            notes.append(f"{key}={task.get(key)!r} (trained with {trained[key]!r})")
    if isinstance(task.get("shape"), str) and task["shape"] not in shapes:
        notes.append(f"shape={task['shape']!r} (trained on {list(shapes)})")
    if notes:
        warnings.warn(
            f"{name}: running on a task it was not trained for: " + ", ".join(notes), stacklevel=3
        )
