"""The Gymnasium face of the push world: spaces, belief, reward, episode."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from push_env.config import PushTaskConfig
from push_env.env_render import RenderMixin
from push_env.mechanics.floor_cells import max_com_offset
from push_env.mechanics.frames import rotate_vectors, to_world
from push_env.mechanics.geometry import Polygon
from push_env.mechanics.models import PushModel
from push_env.mechanics.paths import Path
from push_env.quasistatic_world import QuasiStaticWorld
from push_env.randomize import draw_world, perturb_push
from push_env.step_terms import info_row, observe, reward_terms, terminated
from push_env.tasks import Task
from push_env.unicycle import UnicyclePush
from push_env.world import PushWorld
from push_env.world_params import PushResult, WorldParams


class SensorlessPushEnv(RenderMixin, gym.Env):
    """Push an object along a path with a disc robot that cannot see the object.

    One ``step`` is one push. The robot knows the object's shape and the path, and where it
    placed the object at the start (up to ``start_noise``). After that it only knows the pushes
    it made, and believes the object is where its motion model (the paper's Eq. 1/2 by default)
    predicts. The simulated object, in a pymunk world with Coulomb floor friction, goes where
    physics takes it. With ``physics="quasistatic"``
    the object moves instead by the exact quasi-static reference
    (:mod:`push_env.quasistatic_world`: no inertia, no slide after the push; no unicycle
    transit); with ``physics="model"`` by the identified push model, the batched model world
    of :mod:`push_env.model_world` with one env (``gym.make_vec`` runs N of them at once).

    ## Action Space
    ``Box(-1, 1, (1,), float32)``: ``s = (a + 1) / 2`` is the contact point as a fraction of the
    object's perimeter, counter-clockwise from its first vertex; the push goes along the inward
    normal of that edge by ``step_size``. With ``push_length_action=True`` the space is
    ``Box(-1, 1, (2,))`` and the push length is ``step_size * (a[1] + 1) / 2`` (at least 1 mm).
    With ``action_type="discrete"`` it is ``Discrete(n_actions)``: contact ``(k + 0.5) / n``;
    with ``n_push_lengths=L`` as well, ``Discrete(n_actions * L)``: contact ``(k // L + 0.5) / n``
    and push length ``(k % L + 1) / L * step_size``.

    ## Observation Space
    ``Box(float32)`` of ``6 + 2 K`` values, for the *observed* pose (the belief by default, the
    simulated pose with ``observation="true"``), K = ``len(lookahead)``:

    | index | meaning |
    |---|---|
    | 0, 1 | observed CoM x, y in the world [m] |
    | 2, 3 | cos, sin of the observed orientation |
    | 4 .. 3+2K | path points ``lookahead`` metres beyond the projection, in the object frame [m] |
    | 4+2K, 5+2K | unit path tangent at the projection, in the object frame |
    | 6+2K | progress along the path / path length |
    | 7+2K | pushes made / ``max_pushes`` |

    (So the size is ``8 + 2 K``: 18 with the default five look-ahead distances.)

    ## Rewards
    Per push (``reward_mode="shaped"``, the default): ``progress`` (metres the *true* CoM
    advanced along the path) minus ``lateral_weight`` times the change of the true CoM's
    distance from the path, minus ``unreachable_penalty`` if the chosen contact cannot be
    reached by the pusher disc; at the episode's end minus ``final_weight`` times the true
    final error. With ``reward_mode="progress"`` the lateral term is the distance itself, every
    push, and there is no final term. The terms are in ``info["reward_terms"]``.

    With ``observation="true"`` the robot senses the object before every push (closed loop): it
    plans and executes from the simulated pose, and ``belief_pose`` is only the model's
    prediction of the push just made.

    ## Starting State
    The robot believes the CoM is at the path's first point with orientation 0 (or at
    ``options["pose"]``); the true pose differs by Gaussian noise of std ``start_noise``
    (or is ``options["true_pose"]``).

    ## Episode End
    Terminated when the *observed* pose is within ``goal_tolerance`` (half a step by default) of
    the path's end or past it, so that the true pose never leaks into a sensorless episode.
    Truncated after ``max_pushes`` pushes. ``info["final_error"]`` is then the distance from the
    true CoM to the path's end.

    ## Arguments
    All fields of :class:`push_env.config.PushTaskConfig`, plus ``render_mode``
    (``"rgb_array"`` or ``"human"``). ``belief_model`` is a model name or any object with
    ``predict(pose, contact, direction, length)`` (a calibrated model, say): a planner with its
    own model runs on an env made with it, so that the env places pushes and ends the episode
    on the belief the planner plans from.

    What the robot knows of the task (shape, path, step, pusher, start noise, the nominal
    world) is the frozen :class:`push_env.tasks.Task` ``env.unwrapped.task``: policies are
    built from it, never from the env's other attributes.

    ## Version History
    - v0: initial release.
    """

    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 10}

    def __init__(self, render_mode: str | None = None, **kwargs: Any) -> None:
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"render_mode must be one of {self.metadata['render_modes']} or None, "
                f"got {render_mode!r}"
            )
        self.config = cfg = PushTaskConfig(**kwargs)
        self.render_mode = render_mode
        self.world_params = WorldParams(
            floor_friction=cfg.floor_friction,
            contact_friction=cfg.contact_friction,
            mass=cfg.mass,
            iterations=cfg.solver_iterations,
        )
        self.task = Task.from_config(cfg, pusher_radius=self.world_params.pusher_radius)
        self.polygon: Polygon = self.task.polygon
        self.path: Path = self.task.path
        self.model: PushModel = self.task.belief()
        self.action_space = self.task.action_space
        self.observation_space = self.task.observation_space
        self._lookahead = np.asarray(cfg.lookahead, dtype=float)
        self._bound_radius = float(np.max(np.hypot(*self.polygon.vertices.T)))
        self._unicycle = UnicyclePush(self.polygon, self.world_params, cfg.safety_margin)
        self._reachable_cache: dict[float, bool] = {}
        self.world: PushWorld | QuasiStaticWorld | None = None
        self._viewer = None
        self._render_bounds: tuple[float, float, float, float] | None = None
        self._pusher_xy: np.ndarray | None = None
        if cfg.randomize.get("com_offset"):
            self._check_com_offset(float(np.max(cfg.randomize["com_offset"])))
        self._batch = None
        if cfg.physics == "model":
            from push_env.model_world import ModelBatch

            self._batch = ModelBatch(cfg, self.task, 1)

    def _check_com_offset(self, radius: float) -> None:
        """A ``randomize`` CoM offset this object's floor cannot carry is a ValueError now,
        not at some reset (the pressure would turn negative under part of the footprint)."""
        world = self._world_class()(self.polygon, self.world_params)
        limit = max_com_offset(world.cell_anchors, world.cell_weights)
        if radius > limit:
            raise ValueError(
                f"randomize['com_offset'] = {radius!r} m is too far out for this object: its "
                f"floor pressure stays non-negative up to {limit:.4f} m in every direction"
            )

    def _world_class(self) -> type[PushWorld] | type[QuasiStaticWorld]:
        return QuasiStaticWorld if self.config.physics == "quasistatic" else PushWorld

    def contact_of(self, action: Any) -> tuple[float, float]:
        """(perimeter fraction s, push length) of an action; ValueError on a bad action."""
        codec = self.__dict__.get("_action_codec")
        if codec is None:  # the one codec (push_env.mechanics.actions), the task's, built once
            codec = self._action_codec = self.task.codec
        return codec.decode(action)

    def _is_reachable(self, s: float) -> bool:
        if self.polygon.is_convex:
            return True
        hit = self._reachable_cache.get(s)
        if hit is None:
            hit = bool(self.polygon.reachable(s, self.world_params.pusher_radius))
            self._reachable_cache[s] = hit
        return hit

    def observation(self, pose: np.ndarray, progress: float | None = None) -> np.ndarray:
        """The observation of ``pose`` (3,) at path ``progress`` [m] (None: its projection's)
        after the pushes so far: :func:`push_env.step_terms.observe` of one row."""
        if progress is None:
            progress = float(self.path.project(pose[:2])[0])
        space, cfg = self.observation_space, self.config
        return observe(
            self.path, self._lookahead, cfg.max_pushes, space.low, space.high,
            np.asarray(pose)[None], np.array([progress]), np.array([self._pushes]),
        )[0]  # fmt: skip

    def reward(
        self, gain: float, lateral: float, reachable: bool, before: float = 0.0, end: Any = None
    ) -> tuple[float, dict[str, float]]:
        """(reward, its terms) of one push of progress ``gain`` [m]: the lateral errors [m]
        after and ``before`` it, the final error [m] if it ends the episode (None: it goes on),
        :func:`push_env.step_terms.reward_terms`."""
        cfg = self.config
        end = np.nan if end is None else end
        terms = reward_terms(
            np.array([gain]), np.array([lateral]), np.array([before]),
            np.array([reachable]), np.array([end]), mode=cfg.reward_mode,
            lateral_weight=cfg.lateral_weight, unreachable_penalty=cfg.unreachable_penalty,
            final_weight=cfg.final_weight,
        )  # fmt: skip
        terms = {k: float(v[0]) for k, v in terms.items()}
        return float(sum(terms.values())), terms

    def terminated(self, observed: np.ndarray, observed_progress: float) -> bool:
        """Whether the observed pose (3,) at that progress [m] ends the episode
        (:func:`push_env.step_terms.terminated`)."""
        xy = np.asarray(observed)[None, :2]
        return bool(terminated(self.path, self.config.tolerance, xy, [observed_progress])[0])

    @property
    def observed_pose(self) -> np.ndarray:
        return self.true_pose if self.config.observation == "true" else self.belief_pose

    @property
    def true_pose(self) -> np.ndarray:
        if self._batch is not None:
            return self._batch.true[0].copy()
        assert self.world is not None, "call reset() first"
        return self.world.pose

    def _make_world(self) -> PushWorld | QuasiStaticWorld:
        """The world of this episode, with what ``randomize`` draws (always in the same order,
        from ``self.np_random``, so a seed fixes the world)."""
        cfg, params, waypoints = self.config, self.world_params, self.path.waypoints
        draw = draw_world(cfg.randomize, params, waypoints, self.np_random)
        self._floor_patches = draw.floor
        self.world_truth = draw.truth
        return self._world_class()(self.polygon, draw.params, com_offset=draw.com_offset)

    def _update_floor(self) -> None:
        """Set each friction cell's coefficient to that of the floor patch under it."""
        if self._floor_patches is not None:
            cells = self.world.cell_positions()
            self.world.set_cell_friction(self._floor_patches.friction_at(cells))

    def _info(
        self, result: PushResult | None, true: np.ndarray, progress: float, lateral: float, **extra
    ) -> dict[str, Any]:
        info: dict[str, Any] = {
            "true_pose": true,
            "belief_pose": self.belief_pose.copy(),
            "progress": float(progress),
            "lateral_error": float(abs(lateral)),
            "pushes": self._pushes,
            "overlap": bool(result.overlap) if result else False,
            "missed": bool(result.missed) if result else False,
            "sim_time": float(result.sim_time) if result else 0.0,
            "substeps": int(result.substeps) if result else 0,
            # where the pusher's centre stopped (NaN before the first push and after a contact
            # the disc cannot reach), and how deep it sat in the object then [m]
            "pusher_end": result.pusher_end.copy() if result else np.full(2, np.nan),
            "penetration": float(result.penetration) if result else 0.0,
        }
        if self.config.transit == "unicycle":
            info["robot_path"] = result.robot_path if result else np.zeros((0, 2))
            info["transit_contact"] = bool(result.transit_contact) if result else False
            info["transit_escape"] = bool(result.transit_escape) if result else False
        info.update(extra)
        return info

    # ------------------------------------------------------------------ API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        options = dict(options or {})
        unknown = set(options) - {"pose", "true_pose"}
        if unknown:
            raise ValueError(f"unknown reset options {sorted(unknown)}; known: pose, true_pose")
        cfg = self.config
        poses = {k: _pose_option(k, v) for k, v in options.items()}
        if self._batch is not None:
            return self._reset_model(poses)
        belief = poses.get("pose", np.array([*self.path.start, 0.0], dtype=float))
        sxy, sth = cfg.start_noise
        noise = self.np_random.normal(size=3) * np.array([sxy, sxy, sth])
        true = poses.get("true_pose", belief + noise)
        self.world = self._make_world()
        self.world.set_pose(true)
        self._update_floor()
        self.belief_pose = belief
        if cfg.transit == "unicycle":  # the robot starts behind the object, facing +x
            behind = self._bound_radius + self.world_params.pusher_radius + cfg.safety_margin + 0.1
            self.world.place_robot(np.array([belief[0] - behind, belief[1], 0.0]))
        self._pushes = 0
        self._render_bounds = None  # each episode's view starts from the path
        self._pusher_xy = None
        progress, lateral, _ = self.path.project(true[:2])
        self._progress, self._lateral = float(progress), float(lateral)
        self._history: dict[str, list] = {"true": [self.true_pose], "belief": [belief.copy()]}
        self._history["contacts"] = []
        obs = self.observation(self.observed_pose)
        info = self._info(
            None,
            self.true_pose,
            progress,
            lateral,
            contact_point=np.full(2, np.nan),
            reachable=True,
        )
        if self.render_mode == "human":
            self.render()
        return obs, info

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self.world is None:
            raise RuntimeError("call reset() before step()")
        cfg = self.config
        s, length = self.contact_of(action)
        if self._batch is not None:
            return self._step_model(action)
        if cfg.observation == "true":  # closed loop: the robot senses the pose before each push
            self.belief_pose = self.true_pose
        point, normal, _ = self.polygon.point_at(s)
        belief = self.belief_pose
        contact_world = to_world(belief, point)
        reachable = self._is_reachable(s)
        result: PushResult | None = None
        if reachable:
            contact_exec, n_world = perturb_push(
                cfg.randomize, contact_world, rotate_vectors(belief[2], normal), self.np_random
            )
            start = contact_exec - n_world * (
                self.world_params.pusher_radius + self.world_params.approach_gap
            )
            predicted = np.asarray(self.model.predict(belief, point, normal, length))
            if cfg.transit == "unicycle":
                result = self._unicycle.push(
                    self.world, belief, predicted, contact_exec, n_world, length
                )
            else:
                result = self.world.push(start, n_world, length)
            self.belief_pose = predicted
            self._update_floor()
        self._pushes += 1
        true = self.true_pose
        progress, lateral, _ = self.path.project(true[:2])
        observed = self.observed_pose
        if cfg.observation == "true":
            obs_progress = float(progress)
        else:
            obs_progress = float(self.path.project(observed[:2])[0])
        terminated = self.terminated(observed, obs_progress)
        truncated = bool(not terminated and self._pushes >= cfg.max_pushes)
        end = self.path.final_error(true) if terminated or truncated else None
        gain = float(progress - self._progress)
        reward, terms = self.reward(gain, lateral, reachable, self._lateral, end)
        self._progress, self._lateral = float(progress), float(lateral)
        self._history["true"].append(true)
        self._history["belief"].append(self.belief_pose.copy())
        self._history["contacts"].append(contact_world)
        self._pusher_xy = None if result is None else result.pusher_end
        info = self._info(
            result,
            true,
            progress,
            lateral,
            contact_point=contact_world,
            reachable=reachable,
            reward_terms=terms,
        )
        if end is not None:
            info["final_error"] = end
        if self.render_mode == "human":
            self.render()
        return self.observation(observed, obs_progress), reward, terminated, truncated, info

    def _reset_model(self, poses: dict[str, np.ndarray]) -> tuple[np.ndarray, dict[str, Any]]:
        batch = self._batch
        batch.rngs[0] = self.np_random  # env 0 of a batch of one draws from the env's stream
        self.world = batch  # the episode's world: a batch of one env
        obs, info = batch.reset(np.zeros(1, np.intp), poses.get("pose"), poses.get("true_pose"))
        self.belief_pose = batch.belief[0].copy()
        self._pushes = 0
        self._render_bounds, self._pusher_xy = None, None
        self._history = {"true": [self.true_pose], "belief": [self.belief_pose], "contacts": []}
        if self.render_mode == "human":
            self.render()
        return obs[0], info_row(info)

    def _step_model(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        batch = self._batch
        obs, reward, term, trunc, info = batch.step(np.asarray(action)[None])
        info = info_row(info)
        if not (term[0] or trunc[0]):
            del info["final_error"]
        self.belief_pose = batch.belief[0].copy()
        self._pushes = int(batch.pushes[0])
        self._history["true"].append(self.true_pose)
        self._history["belief"].append(self.belief_pose.copy())
        self._history["contacts"].append(info["contact_point"])
        self._pusher_xy = None if not info["reachable"] else info["pusher_end"]
        if self.render_mode == "human":
            self.render()
        return obs[0], float(reward[0]), bool(term[0]), bool(trunc[0]), info

    @property
    def history(self) -> dict[str, np.ndarray]:
        """Poses and contacts of the episode so far, for plots."""
        return {k: np.array(v) for k, v in self._history.items()}


def _pose_option(name: str, value: Any) -> np.ndarray:
    pose = np.asarray(value, dtype=float).reshape(-1)
    if pose.shape != (3,) or not np.all(np.isfinite(pose)):
        raise ValueError(f"options[{name!r}] must be a finite [x, y, theta], got {value!r}")
    return pose
