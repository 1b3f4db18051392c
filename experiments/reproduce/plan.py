"""The catalogue of the reproduction: which experiments, on which tasks, with which seeds.

Everything here is data about the paper (its figures' push counts, its step sizes and objects)
and about the sweeps of its weak assumptions; nothing runs an episode. A :class:`Plan` turns the
catalogue into named groups of :class:`EpisodeSpec`, one spec per episode.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from push_env import constants as C

#: The planners compared (planner model == env belief_model), with their labels in the tables.
PLANNER_LABELS = {"paper": "paper model (Eq. 1/2)", "limit_surface": "limit surface"}
PLANNERS = tuple(PLANNER_LABELS)
STEP_SIZES = (0.1, 0.18, 0.2, 0.4)  # [m]
# Paper Fig. 7: 7a-7d finish in 41, 82, 91, 163 pushes; the caption names 0.1, 0.2, 0.4 m and the
# text says 7c is the 0.18 m run. Pushes fall with the step, so the counts map by rank (and then
# pushes x step is a constant 16.4 m): 0.4 m -> 41, 0.2 m -> 82, 0.18 m -> 91, 0.1 m -> 163.
PAPER_FIG7 = {0.4: ("7a", 41), 0.2: ("7b", 82), 0.18: ("7c", 91), 0.1: ("7d", 163)}
PAPER_FIG7_CAPTION_STEPS = (0.1, 0.2, 0.4)  # [m] the step sizes Fig. 7's caption names
OBJECTS = ("triangle", "z_shape", "box")
OBJECT_STEP = 0.2  # [m] paper Fig. 8
PAPER_FIG8 = {"triangle": ("8a", 90), "z_shape": ("8b", 97), "box": ("8c", 91)}
LITERAL_CRITERION = "path_distance"  # Algorithm 1 read literally: the CoM closest to the path
LITERAL_STEP = C.STEP_SIZE  # [m] the paper's step, for its literal criterion
LITERAL_SEEDS = (10, 1)  # episodes of the literal criterion: full run, --quick
TRANSITS = ("teleport", "unicycle")
MARGINS = (0.0, C.SAFETY_MARGIN)  # [m] safety margins compared for transit collisions
PATCH_SIDE = 0.3  # [m] side of the floor's friction patches
ACCURACY = 0.5  # [m] the paper's real-robot claim (IV.C.2): all final positions within 0.5 m
DEFAULT_EPISODES = (50, 3)  # seeds per configuration: full run, --quick


@dataclass(frozen=True)
class Assumption:
    """A weak assumption of the paper (section V): a world parameter the planner does not know."""

    name: str
    title: str
    label: str  # x axis, with unit
    values: tuple[float, ...]  # full run
    quick: tuple[float, ...]  # --quick
    nominal: float  # what the planner assumes
    randomize: Callable[[float], dict[str, Any]]  # value -> the env's randomize option
    note: str  # how the value enters the world, for the results document


ASSUMPTIONS: tuple[Assumption, ...] = (
    Assumption(
        "floor_friction",
        "Floor friction mis-estimated",
        f"world floor friction mu (planner assumes {C.FLOOR_FRICTION:g})",
        (0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5),
        (0.2, 0.35, 0.5),
        C.FLOOR_FRICTION,
        lambda v: {"floor_friction": v},
        '`randomize={"floor_friction": v}`.',
    ),
    Assumption(
        "floor_patches",
        "Non-uniform floor friction",
        f"relative spread of mu over {PATCH_SIDE} m floor patches",
        (0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6),
        (0.0, 0.3, 0.6),
        0.0,
        lambda v: {"floor_patches": (PATCH_SIDE, v)},
        f'`randomize={{"floor_patches": ({PATCH_SIDE}, spread)}}`: square {PATCH_SIDE} m patches '
        f"with mu uniform in {C.FLOOR_FRICTION:g} x (1 +- spread).",
    ),
    Assumption(
        "com_offset",
        "Non-uniform density (CoM offset)",
        "radius of the CoM offset disc [m]",
        # up to 0.09 m: the box's Coulomb-floor cells carry a CoM offset of at most 0.097 m
        (0.0, 0.02, 0.04, 0.06, 0.08, 0.09),
        (0.0, 0.05, 0.09),
        0.0,
        lambda v: {"com_offset": v},
        '`randomize={"com_offset": r}`: the CoM (and the centre of the floor pressure under it) '
        "uniform in a disc of radius r round the centroid (so the mean offset is 2r/3).",
    ),
    Assumption(
        "push_angle_noise",
        "Imperfect actuator: push direction",
        "std of the push direction error [deg]",
        (0.0, 1.0, 2.0, 3.0, 5.0, 7.0, 10.0),
        (0.0, 3.0, 10.0),
        0.0,
        lambda v: {"push_angle_noise": math.radians(v)},
        '`randomize={"push_angle_noise": radians(deg)}`: Gaussian error of each executed push '
        "direction.",
    ),
    Assumption(
        "contact_noise",
        "Imperfect actuator: contact position",
        "std of the contact position error along the edge [cm]",
        (0.0, 0.5, 1.0, 2.0, 3.0, 5.0),
        (0.0, 2.0, 5.0),
        0.0,
        lambda v: {"contact_noise": v / 100.0},
        '`randomize={"contact_noise": cm / 100}`: Gaussian error of each executed contact along '
        "the edge.",
    ),
    Assumption(
        "contact_friction",
        "Contact friction mis-estimated",
        f"world pusher-object friction mu (planner assumes {C.CONTACT_FRICTION:g})",
        (0.1, 0.2, 0.35, 0.5, 0.65, 0.8),
        (0.1, 0.35, 0.8),
        C.CONTACT_FRICTION,
        lambda v: {"contact_friction": v},
        "`randomize={\"contact_friction\": v}`: the world's pusher-object friction; the planner's "
        f"friction-cone filter and model keep {C.CONTACT_FRICTION:g}.",
    ),
)


def task(
    *,
    shape: str = "box",
    step_size: float = C.STEP_SIZE,
    transit: str = "teleport",
    safety_margin: float = C.SAFETY_MARGIN,
    randomize: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """Env keywords of a task on the S-curve, every varied field explicit (so equal tasks
    have equal specs and run once)."""
    return {
        "shape": shape,
        "step_size": float(step_size),
        "transit": transit,
        "safety_margin": float(safety_margin),
        "randomize": dict(randomize or {}),
    }


@dataclass(frozen=True)
class EpisodeSpec:
    """One episode: planner model (also the env's belief model), criterion, seed and task."""

    model: str
    seed: int
    task_json: str  # env keywords as sorted JSON: hashable and picklable
    criterion: str = "lookahead"

    @classmethod
    def make(
        cls, model: str, seed: int, task_kwargs: dict[str, Any], criterion: str = "lookahead"
    ) -> EpisodeSpec:
        """The spec of one episode of ``model`` on the task ``task_kwargs``."""
        return cls(model, int(seed), json.dumps(task_kwargs, sort_keys=True), criterion)

    @property
    def env_kwargs(self) -> dict[str, Any]:
        """Keywords of ``gym.make`` for this episode."""
        return {**json.loads(self.task_json), "belief_model": self.model}


@dataclass(frozen=True)
class Plan:
    """Which episodes a run makes. ``randomize``: a world the planners do not know under every
    configuration (``--randomize``; an assumption's sweep sets its own keys on top)."""

    episodes: int
    seed: int = 0
    quick: bool = False
    randomize: dict[str, Any] = field(default_factory=dict)

    @property
    def seeds(self) -> list[int]:
        """Episode seeds of every configuration."""
        return [self.seed + k for k in range(self.episodes)]

    @property
    def literal_seeds(self) -> list[int]:
        """The fewer seeds of the (slow) literal criterion."""
        return self.seeds[: LITERAL_SEEDS[1] if self.quick else LITERAL_SEEDS[0]]

    def values(self, a: Assumption) -> tuple[float, ...]:
        """The sweep points of assumption ``a`` in this run."""
        return a.quick if self.quick else a.values

    def groups(self) -> dict[str, list[EpisodeSpec]]:
        """Named groups of specs (``section/variant/model``); per planner, expensive ones first."""
        g: dict[str, list[EpisodeSpec]] = {}

        def add(name: str, model: str, kw: dict[str, Any], seeds: list[int], **extra: Any) -> None:
            g[f"{name}/{model}"] = [EpisodeSpec.make(model, s, kw, **extra) for s in seeds]

        base = self.randomize

        def t(randomize: dict[str, Any] | None = None, **kw: Any) -> dict[str, Any]:
            return task(**kw, randomize={**base, **(randomize or {})})

        for model in PLANNERS:
            kw = t(step_size=LITERAL_STEP)
            add("literal", model, kw, self.literal_seeds, criterion=LITERAL_CRITERION)
            for margin in MARGINS:
                add(
                    f"margin/{margin}",
                    model,
                    t(transit="unicycle", safety_margin=margin),
                    self.seeds,
                )
            for transit in TRANSITS:
                add(f"transit/{transit}", model, t(transit=transit), self.seeds)
            for step in STEP_SIZES:
                add(f"step/{step}", model, t(step_size=step), self.seeds)
            for shape in OBJECTS:
                add(f"object/{shape}", model, t(shape=shape, step_size=OBJECT_STEP), self.seeds)
            for a in ASSUMPTIONS:
                for v in self.values(a):
                    add(f"{a.name}/{v}", model, t(randomize=a.randomize(v)), self.seeds)
        return g
