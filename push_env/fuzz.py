"""Fuzzing SensorlessPush-v0: random tasks, options and actions; nothing may raise or go non-finite.

A valid action must never make ``step`` raise, whatever the task. :func:`fuzz` draws random
simple polygons (3 to 8 vertices, convex and concave, clockwise and counter-clockwise, 0.15 to
0.6 m across), random waypoint paths, random options (push length action, discrete actions,
both observations, unicycle transit in 30 % of episodes, ``randomize``) and random actions
(including the bounds of the action space), and checks after every push that

- ``step`` did not raise;
- the true pose, the belief, the observation and the reward are finite;
- the observation lies inside ``observation_space``;
- the pusher disc, when it stopped, sat at most ``MAX_OVERLAP`` deep in the object
  (``info["penetration"]``).

A task the config rejects with a ``ValueError`` (a degenerate polygon, say) is a clear error
for bad input, counted apart, not a failure. Used by ``tests/test_fuzz.py`` (a short seeded run)
and ``benchmarks/fuzz.py`` (the long one).
"""

from __future__ import annotations

import math
import signal
import time
import traceback
from dataclasses import dataclass, field
from typing import Any

import gymnasium as gym
import numpy as np
import shapely

import push_env

MAX_OVERLAP = 1e-3  # [m] the pusher may sink this far into the object
SIZE_RANGE = (0.15, 0.6)  # [m] largest extent of a random polygon
VERTEX_RANGE = (3, 8)  # vertices of a random polygon
UNICYCLE_SHARE = 0.3  # share of episodes with transit="unicycle"
PUSHES_PER_EPISODE = (5, 60)  # max_pushes of a random episode: many short episodes


def random_polygon(rng: np.random.Generator) -> np.ndarray:
    """A random simple polygon (n, 2): convex (a hull) or star-shaped, either orientation."""
    n = int(rng.integers(VERTEX_RANGE[0], VERTEX_RANGE[1] + 1))
    for _ in range(100):
        if rng.uniform() < 0.4:  # convex: the hull of random points
            pts = rng.uniform(-1, 1, size=(max(n, 3) * 3, 2))
            hull = shapely.convex_hull(shapely.multipoints(pts))
            v = np.asarray(hull.exterior.coords)[:-1]
            v = v[: max(3, min(len(v), n))] if len(v) > n else v
        else:  # star-shaped around the origin, so simple; concave in general
            ang = np.sort(rng.uniform(0, 2 * math.pi, size=n))
            rad = rng.uniform(0.3, 1.0, size=n)
            v = np.stack([rad * np.cos(ang), rad * np.sin(ang)], axis=1)
        poly = shapely.Polygon(v)
        if len(v) < 3 or not poly.is_valid or poly.area < 0.05 * np.ptp(v, axis=0).prod():
            continue
        size = rng.uniform(*SIZE_RANGE)
        v = (v - v.mean(axis=0)) * (size / np.ptp(v, axis=0).max())
        if rng.uniform() < 0.5:
            v = v[::-1]  # clockwise
        return v
    raise RuntimeError("no valid polygon in 100 draws")  # pragma: no cover


def random_path(rng: np.random.Generator) -> np.ndarray:
    """Random waypoints (2 to 6), 0.3 to 2 m apart, turning up to 90 degrees at each."""
    n = int(rng.integers(2, 7))
    heading = rng.uniform(-math.pi, math.pi)
    pts = [np.zeros(2)]
    for _ in range(n - 1):
        heading += rng.uniform(-math.pi / 2, math.pi / 2)
        pts.append(
            pts[-1] + rng.uniform(0.3, 2.0) * np.array([math.cos(heading), math.sin(heading)])
        )
    return np.array(pts)


def random_options(rng: np.random.Generator) -> dict[str, Any]:
    """Keyword arguments of ``gym.make`` for one random episode."""
    kw: dict[str, Any] = {
        "shape": random_polygon(rng).tolist(),
        "path": random_path(rng).tolist(),
        "step_size": float(rng.uniform(0.05, 0.4)),
        "max_pushes": int(rng.integers(*PUSHES_PER_EPISODE)),
        "observation": str(rng.choice(["belief", "true"])),
        "belief_model": str(rng.choice(["paper", "limit_surface"])),
        "transit": "unicycle" if rng.uniform() < UNICYCLE_SHARE else "teleport",
        "start_noise": (float(rng.uniform(0, 0.05)), float(rng.uniform(0, 0.1))),
    }
    kind = rng.uniform()
    if kind < 0.2:
        kw["action_type"] = "discrete"
        kw["n_actions"] = int(rng.integers(2, 64))
        # strokes too, 1-4 per contact, without a draw (the episodes' draws stay as they were)
        kw["n_push_lengths"] = 1 + kw["n_actions"] % 4
    elif kind < 0.6:
        kw["push_length_action"] = True
    if rng.uniform() < 0.3:
        kw["randomize"] = {
            "floor_friction": (0.2, 0.5),
            "contact_friction": (0.2, 0.5),
            "com_offset": 0.03,
            "push_angle_noise": 0.03,
            "contact_noise": 0.01,
        }
    return kw


def random_action(space: gym.Space, rng: np.random.Generator) -> Any:
    """A valid action: uniform in the space, or (one time in five) on its bounds."""
    if isinstance(space, gym.spaces.Discrete):
        return int(rng.integers(space.n))
    if rng.uniform() < 0.2:
        return rng.choice([space.low, space.high, np.zeros_like(space.low)]).astype(space.dtype)
    return rng.uniform(space.low, space.high).astype(space.dtype)


@dataclass
class FuzzReport:
    """What a fuzz run found."""

    pushes: int = 0
    episodes: int = 0
    rejected_tasks: int = 0  # gym.make raised a ValueError (bad input, clearly named)
    exceptions: list[str] = field(default_factory=list)
    non_finite: int = 0
    outside_space: int = 0
    max_overlap: float = 0.0  # [m]
    wall_s: float = 0.0
    deepest: dict[str, Any] | None = None  # how to replay the push that sank deepest

    @property
    def pushes_per_s(self) -> float:
        return self.pushes / self.wall_s if self.wall_s > 0 else float("nan")

    @property
    def ok(self) -> bool:
        return (
            not self.exceptions
            and self.non_finite == 0
            and self.outside_space == 0
            and self.max_overlap <= MAX_OVERLAP
        )

    def summary(self) -> str:
        return (
            f"{self.pushes} pushes in {self.episodes} episodes ({self.rejected_tasks} tasks "
            f"rejected with a ValueError), {len(self.exceptions)} exceptions, {self.non_finite} "
            f"non-finite, {self.outside_space} observations outside the space, max overlap "
            f"{1e3 * self.max_overlap:.3f} mm, {self.pushes_per_s:.0f} pushes/s"
        )


def replay(deepest: dict[str, Any]) -> tuple[gym.Env, dict[str, Any]]:
    """Replay a recorded push (``FuzzReport.deepest``); returns the env and the last ``info``."""
    env = gym.make(push_env.ENV_ID, **deepest["options"])
    env.reset(seed=deepest["reset_seed"])
    info: dict[str, Any] = {}
    for a in deepest["actions"]:
        a = a if isinstance(a, int) else np.asarray(a, dtype=env.action_space.dtype)
        info = env.step(a)[4]
    return env, info


def _hung(signum: int, frame: Any) -> None:
    raise TimeoutError("a push ran past the fuzz's push_timeout: a hang")


def fuzz(
    pushes: int,
    seed: int = 0,
    progress: bool = False,
    physics: str = "pymunk",
    push_timeout: float | None = None,
) -> FuzzReport:
    """Run random episodes until ``pushes`` pushes have been made; report what went wrong.

    ``physics``: the world of every episode (the quasi-static one has no unicycle transit, so
    its episodes teleport; the random draws are those of the pymunk fuzz). ``push_timeout``
    [s]: a push that runs longer is a failure (a ``TimeoutError`` among the exceptions), not a
    hang of the fuzz (POSIX alarm; the main thread of a process only; the previous SIGALRM
    handler is put back at the end)."""
    if push_timeout is not None and not push_timeout > 0:
        raise ValueError(f"push_timeout must be positive seconds, got {push_timeout!r}")
    if push_timeout is None:
        return _fuzz(pushes, seed, progress, physics, None)
    previous = signal.signal(signal.SIGALRM, _hung)
    try:
        return _fuzz(pushes, seed, progress, physics, push_timeout)
    finally:
        signal.signal(signal.SIGALRM, previous)


def _fuzz(
    pushes: int, seed: int, progress: bool, physics: str, push_timeout: float | None
) -> FuzzReport:
    rng = np.random.default_rng(seed)
    rep = FuzzReport()
    t0 = time.perf_counter()
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=pushes, unit="push")
    while rep.pushes < pushes:
        kw = random_options(rng)
        if physics != "pymunk":
            kw["physics"] = physics
            kw["transit"] = "teleport"
        try:
            env = gym.make(push_env.ENV_ID, **kw)
        except ValueError:
            rep.rejected_tasks += 1
            continue
        rep.episodes += 1
        try:
            reset_seed = int(rng.integers(2**31))
            obs, info = env.reset(seed=reset_seed)
            space = env.observation_space
            done = False
            actions: list[Any] = []
            while not done and rep.pushes < pushes:
                action = random_action(env.action_space, rng)
                actions.append(np.asarray(action).tolist())
                rep.pushes += 1  # counted when tried: a push that raises ends its episode
                if push_timeout is not None:
                    signal.setitimer(signal.ITIMER_REAL, push_timeout)
                try:
                    obs, reward, term, trunc, info = env.step(action)
                finally:
                    if push_timeout is not None:
                        signal.setitimer(signal.ITIMER_REAL, 0)
                done = term or trunc
                values = [obs, [reward], info["true_pose"], info["belief_pose"]]
                if not all(np.all(np.isfinite(v)) for v in values):
                    rep.non_finite += 1
                if not space.contains(obs):
                    rep.outside_space += 1
                if info["penetration"] > rep.max_overlap:
                    rep.max_overlap = info["penetration"]
                    rep.deepest = {
                        "options": kw,
                        "reset_seed": reset_seed,
                        "actions": list(actions),
                        "penetration_m": info["penetration"],
                    }
                if bar is not None:
                    bar.update(1)
        except Exception:  # noqa: BLE001 - the point is to catch anything
            rep.exceptions.append(f"options {kw!r}\n{traceback.format_exc()}")
        finally:
            env.close()
    rep.wall_s = time.perf_counter() - t0
    if bar is not None:
        bar.close()
    return rep
