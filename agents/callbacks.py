"""Training callbacks: evaluation against the analytic planner on fixed seeds, checkpoints."""

from __future__ import annotations

import csv
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import yaml
from stable_baselines3.common.callbacks import BaseCallback

import push_env
from agents.curves import REFERENCES  # noqa: F401  (the planners a model is compared with)
from agents.policy import LearnedPolicy
from agents.runs import BEST_META
from agents.tasks import StartPoses
from push_env.seeds import VALIDATION, check_not_reporting

EVAL_COLUMNS = (
    "timesteps",
    "wall_s",
    "task",
    "policy",
    "final_error_m",
    "mean_lateral_error_m",
    "max_lateral_error_m",
    "pushes",
    "success_rate",
    "terminated",
)


@dataclass(frozen=True)
class EvalTask:
    """One evaluation task: the env's id and keywords (``SensorlessPush-v0``, or the training's
    ``SensorlessPushPlanner-v0``) and the believed start poses."""

    name: str
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    start: StartPoses = StartPoses()
    env_id: str = push_env.ENV_ID

    def make_env(self) -> gym.Env:
        from agents.wrappers import register

        register()
        return gym.make(self.env_id, **self.env_kwargs)

    @property
    def wrapped(self) -> bool:
        """Whether the env is the planner's information (then the reference is ``robust``)."""
        return self.env_id != push_env.ENV_ID

    def options(self, env: gym.Env, seed: int) -> dict[str, Any] | None:
        return self.start.options(seed, env.unwrapped.task.path.start)


def evaluate_policy_on(
    task: EvalTask, env: gym.Env, policy: Any, episodes: int, seed: int
) -> dict[str, float]:
    """Mean metrics of ``episodes`` seeded episodes of ``policy`` on ``task``."""
    from push_env.rollout import run_episode, summarize

    results = [
        run_episode(env, policy, seed + k, options=task.options(env, seed + k))
        for k in range(episodes)
    ]
    return summarize(results)


def reference(task: EvalTask, env: gym.Env, episodes: int, seed: int) -> tuple[str, dict]:
    """(name, metrics) of the reference planner on ``task``'s seeded episodes: the paper's
    planner, or the run's pinned base planner (``robust`` or ``robust-nominal``: the zero
    residual) on the unwrapped env when ``task`` is the planner's information."""
    if not task.wrapped:
        from baselines import SamplingPlanner

        planner = SamplingPlanner.from_env(env, model="paper")
        return "analytic", evaluate_policy_on(task, env, planner, episodes, seed)
    from agents.base_planner import PLANNER_KEYS, recorded
    from agents.wrappers import ACTION_KEYS

    base = recorded(task.env_kwargs)  # the run's pinned planner (the zero residual)
    # the planner in its own action space (a "belief" run's may be a discrete contact)
    drop = (*PLANNER_KEYS, *ACTION_KEYS)
    kw = {k: v for k, v in task.env_kwargs.items() if k not in drop}
    plain = gym.make(push_env.ENV_ID, **base.env_kwargs(**kw))
    try:
        planner = base.build(plain.unwrapped.task)
        return base.name, evaluate_policy_on(task, plain, planner, episodes, seed)
    finally:
        plain.close()


class PlannerEvalCallback(BaseCallback):
    """Every ``eval_freq`` steps, run the model on each task's seeded episodes, beside the
    analytic planner on the same seeds (run once; ``robust`` for a model that gets the planner's
    information, on the unwrapped env of the same task).

    Logs ``eval/<task>/<metric>`` and the mean over tasks ``eval/<metric>`` to TensorBoard,
    appends rows to ``<out>/evaluations.csv`` and keeps the model with the lowest mean final
    error as ``<out>/best_model.zip`` (its timesteps and error in ``best_model.yml``). With
    ``at_start`` a fresh model is evaluated before training too (a residual that starts at its
    planner: the planner itself is then a candidate of the model selection).
    """

    def __init__(
        self,
        tasks: list[EvalTask],
        *,
        shapes: tuple[str, ...],
        out: str | Path,
        eval_freq: int = 20_000,
        episodes: int = 10,
        seed: int = VALIDATION.start,
        analytic: bool = True,
        at_start: bool = False,
        verbose: int = 1,
    ) -> None:
        super().__init__(verbose)
        self.at_start = bool(at_start)
        self.tasks = tasks
        self.shapes = shapes
        self.out = Path(out)
        self.eval_freq = int(eval_freq)
        self.episodes = int(episodes)
        self.seed = int(seed)
        check_not_reporting(range(self.seed, self.seed + self.episodes), "the training evaluation")
        self.analytic = analytic
        self.best = np.inf
        self._envs: list[gym.Env] = []
        self._next = 0
        self._evaluations = 0  # of the model in training, during this session
        self._t0 = time.perf_counter()
        self._reference: dict[str, dict[str, float]] = {}

    @property
    def csv_path(self) -> Path:
        return self.out / "evaluations.csv"

    def _init_callback(self) -> None:
        self._envs = [t.make_env() for t in self.tasks]
        self._t0 = time.perf_counter()
        self._next = (self.model.num_timesteps // self.eval_freq + 1) * self.eval_freq
        self._evaluations = 0
        meta = self.out / BEST_META
        if meta.exists() and (self.out / "best_model.zip").exists():  # resumed: the best so far
            self.best = float(yaml.safe_load(meta.read_text())["final_error_m"])
        if self.analytic:
            for task, env in zip(self.tasks, self._envs, strict=True):
                name, s = reference(task, env, self.episodes, self.seed)
                self._reference[task.name] = s
                self._write(task.name, name, s)
        if self.at_start and self.model.num_timesteps == 0:  # the untrained model is a candidate
            self.evaluate()

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next:
            self._next += self.eval_freq
            self._evaluations += 1
            self.evaluate()
        return True

    def evaluate(self) -> float:
        """Evaluate now; returns the mean final error over tasks [m]."""
        finals = []
        for task, env in zip(self.tasks, self._envs, strict=True):
            base = env.unwrapped
            shape = base.task.shape
            index = self.shapes.index(shape) if shape in self.shapes else 0
            policy = LearnedPolicy(
                self.model, shapes=self.shapes, shape_index=index, action_space=base.action_space
            )
            s = evaluate_policy_on(task, env, policy, self.episodes, self.seed)
            finals.append(s["final_error_m"])
            for key in ("final_error_m", "mean_lateral_error_m", "pushes", "success_rate"):
                self.logger.record(f"eval/{task.name}/{key}", s[key])
            if task.name in self._reference:
                ref = self._reference[task.name]["final_error_m"]
                self.logger.record(f"eval/{task.name}/analytic_final_error_m", ref)
            self._write(task.name, "learned", s)
        mean = float(np.mean(finals))
        self.logger.record("eval/final_error_m", mean)
        if self.verbose:
            ref = [
                self._reference[t.name]["final_error_m"]
                for t in self.tasks
                if t.name in self._reference
            ]
            note = f" (reference planner {np.mean(ref):.3f} m)" if ref else ""
            print(f"eval at {self.num_timesteps} steps: final error {mean:.3f} m{note}", flush=True)
        if mean < self.best:
            self.best = mean
            self.model.save(self.out / "best_model.zip")
            with open(self.out / BEST_META, "w") as f:
                yaml.safe_dump({"timesteps": int(self.num_timesteps), "final_error_m": mean}, f)
        return mean

    def _write(self, task: str, policy: str, s: dict[str, float]) -> None:
        new = not self.csv_path.exists()
        self.out.mkdir(parents=True, exist_ok=True)
        with open(self.csv_path, "a", newline="") as f:
            w = csv.writer(f)
            if new:
                w.writerow(EVAL_COLUMNS)
            w.writerow(
                [
                    self.num_timesteps,
                    f"{time.perf_counter() - self._t0:.1f}",
                    task,
                    policy,
                    *(f"{s[k]:.5f}" for k in EVAL_COLUMNS[4:]),
                ]
            )

    def _on_training_end(self) -> None:
        if self._evaluations == 0:  # a run shorter than eval_freq: evaluated once, at its end
            self._evaluations += 1
            self.evaluate()
        for env in self._envs:
            env.close()


class RollingCheckpoint(BaseCallback):
    """Save ``checkpoints/model_<steps>_steps.zip`` every ``save_freq`` steps, keeping the
    ``keep`` newest; the replay buffer (off-policy) and reward-normalization statistics go
    beside them, latest only, so ``--resume`` continues where the run stopped."""

    def __init__(
        self,
        save_freq: int,
        out: str | Path,
        keep: int = 3,
        verbose: int = 0,
        on_save: Callable[[int], None] | None = None,
    ) -> None:
        super().__init__(verbose)
        self.save_freq = int(save_freq)
        self.dir = Path(out) / "checkpoints"
        self.keep = int(keep)
        self.on_save = on_save  # called with the steps of every checkpoint, once it is saved
        self._next = 0

    def _init_callback(self) -> None:
        self.dir.mkdir(parents=True, exist_ok=True)
        self._next = (self.model.num_timesteps // self.save_freq + 1) * self.save_freq

    def _on_step(self) -> bool:
        if self.num_timesteps >= self._next:
            self._next += self.save_freq
            self.save()
        return True

    def save(self) -> Path:
        path = self.dir / f"model_{self.num_timesteps}_steps.zip"
        save_state(self.model, path)
        old = sorted(self.dir.glob("model_*_steps.zip"), key=_steps_of)[: -self.keep]
        for p in old:
            p.unlink()
        if self.on_save is not None:
            self.on_save(self.num_timesteps)
        if self.verbose:
            print(f"checkpoint {path}")
        return path


def save_state(model: Any, path: Path) -> None:
    """Save ``model`` to ``path`` and, beside it, what resuming needs besides the weights."""
    model.save(path)
    if hasattr(model, "replay_buffer") and model.replay_buffer is not None:
        model.save_replay_buffer(path.parent / "replay_buffer.pkl")
    vec = model.get_vec_normalize_env()
    if vec is not None:
        vec.save(str(path.parent / "vecnormalize.pkl"))


def _steps_of(p: Path) -> int:
    try:
        return int(p.stem.split("_")[1])
    except (IndexError, ValueError):
        return -1
