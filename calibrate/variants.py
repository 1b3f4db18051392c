"""Push models of worlds the robot does not know: a prior over the physics it cannot measure.

A sensorless robot cannot measure the object's centre of mass, the pusher-object friction or
the floor friction; it can only be told a prior over them (:class:`PhysicsPrior`).
This module turns the prior into a few equally weighted worlds (:meth:`PhysicsPrior.variants`:
a sunflower of centre-of-mass offsets over the disc, and low-discrepancy friction values) and
gives each its push model (:func:`variant_models`), which the particle planner assigns to its
particles (``baselines/particles.py``): each particle is a pose *and* a world.

A variant's model is the task's calibrated model (identified in the nominal world) plus what
the calibrated disc model (:class:`push_env.mechanics.models.disc.DiscPushModel`) says changes
in the variant world:

- **centre of mass** at ``o`` (object frame): the disc model of the polygon seen from its
  centre of mass (the vertices shifted by ``-o``, the limit surface about the new centre),
  its twist moved back to the centroid frame;
- **contact friction** ``mu_c``: the fitted contact coefficient scaled by ``mu_c / mu``;
- **floor friction** ``mu_f``: the fitted post-push slide scaled by ``mu / mu_f`` (the object
  slides ``v^2 / (2 mu_f g)`` after the pusher stops; the quasi-static push itself does not
  depend on a uniform floor coefficient), and the rotation after it by ``(mu / mu_f)^k``
  (:attr:`PhysicsPrior.slide_rotation_exponent`: ``k = 1`` the same law; pymunk pushes on floors
  of 0.1-0.6 follow ``k = 0.5``, about seven times closer in angle on a floor of 0.1).

The change is tabulated on the residual grid (coarse; it is smooth) and added to the fine
planning table of the calibrated model, so a variant predicts as fast as the calibrated model.
Building one takes about a second (no world pushes: pure numpy); :func:`variant_models` caches
them per task and prior in the process. ``tests/test_variants.py`` checks the variants against
pushes in pymunk worlds with those parameters (``push_env.world.PushWorld(com_offset=...)``):
that is the identification's held-out test.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import numpy as np

from push_env.mechanics.geometry import Polygon
from push_env.mechanics.models.disc import DiscPushModel, NoMotion
from push_env.mechanics.models.table import TabulatedModel

if TYPE_CHECKING:  # pymunk is imported only when a model is built
    from calibrate.task_models import TaskModels
    from push_env.world_params import WorldParams

__all__ = ["PhysicsPrior", "Variant", "variant_model", "variant_models", "world_pushes"]

GOLDEN_ANGLE = math.pi * (3.0 - math.sqrt(5.0))  # [rad] sunflower spiral (Vogel 1979)
PLASTIC = 1.324717957244746  # the plastic number: R2 low-discrepancy sequence (Roberts 2018)
LHS_SEED = 0  # seed of the Latin hypercube's pairing (scipy.stats.qmc): the same worlds every run
DESIGNS = ("r2", "lhs", "antithetic")  # PhysicsPrior.design


@dataclass(frozen=True)
class Variant:
    """One world of the prior: CoM offset [m] (object frame) and the two coefficients [-]."""

    com_offset: tuple[float, float]
    contact_friction: float
    floor_friction: float


@dataclass(frozen=True)
class PhysicsPrior:
    """What the robot is told about the physics it cannot measure (SI units).

    Defaults: the magnitudes of the named randomize presets (``push_env.randomize.PRESETS``):
    the centre of mass anywhere within ``com_offset`` of the centroid, each coefficient uniform
    in its range. A range ``(v, v)`` (or ``com_offset = 0``) says the value is known.
    ``n_variants`` worlds stand for the prior; the planner gives each its share of the particles.
    """

    com_offset: float = 0.03  # [m] radius of the disc of possible centres of mass
    contact_friction: tuple[float, float] = (0.25, 0.45)  # [-] pusher-object coefficient
    floor_friction: tuple[float, float] = (0.25, 0.45)  # [-] object-floor coefficient
    n_variants: int = 16
    design: str = "r2"  # how the worlds are spread: "r2", "lhs" or "antithetic" (variants())
    # [-] share of the worlds that are the nominal one (the prior's centre): a prior that holds
    # the nominal values likelier than the edges of the ranges; 0 = the design's worlds only
    nominal_share: float = 0.0
    # [-] k of the rotation after the pusher stops, scaled by (mu / mu_f)^k in a world of floor
    # coefficient mu_f (variant_model): 1 = the translation's law; 0.5 fits pymunk pushes
    # (tests/test_variants.py: floor 0.1, 0.85 deg a push with 1, 0.12 deg with 0.5)
    slide_rotation_exponent: float = 1.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.com_offset) and self.com_offset >= 0):
            raise ValueError(f"com_offset must be finite and >= 0, got {self.com_offset!r}")
        for name in ("contact_friction", "floor_friction"):
            v = getattr(self, name)
            ok = (
                len(v) == 2
                and all(isinstance(x, int | float) and math.isfinite(x) for x in v)
                and 0 < v[0] <= v[1]
            )
            if not ok:
                raise ValueError(f"{name} must be a range (low, high), 0 < low <= high: {v!r}")
        if self.design not in DESIGNS:
            raise ValueError(f"design must be one of {DESIGNS}, got {self.design!r}")
        n = self.n_variants
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise ValueError(f"n_variants must be a positive integer, got {n!r}")
        share = self.nominal_share
        if not (isinstance(share, int | float) and 0.0 <= share < 1.0):
            raise ValueError(f"nominal_share must be in [0, 1), got {share!r}")
        k = self.slide_rotation_exponent
        if not (isinstance(k, int | float) and math.isfinite(k) and k >= 0):
            raise ValueError(f"slide_rotation_exponent must be finite and >= 0, got {k!r}")

    def centre(self) -> Variant:
        """The prior's centre: the CoM at the centroid, each coefficient mid-range."""
        (c0, c1), (f0, f1) = self.contact_friction, self.floor_friction
        return Variant((0.0, 0.0), (c0 + c1) / 2, (f0 + f1) / 2)

    def variants(self) -> list[Variant]:
        """``n_variants`` equally weighted worlds: CoM offsets on a sunflower (equal areas of
        the disc); the two coefficients on an R2 sequence (``design="r2"``, uncorrelated with
        the CoM; with 16 worlds its contact coefficients fall in four clusters over 0.25-0.415,
        mean 0.333, for the default range) or on a centred Latin hypercube (``"lhs"``: one
        world in each of ``n_variants`` equal slices of each range, at its middle). With
        ``"antithetic"``, the first half of the worlds are the ``"r2"`` design of half as many
        and the second half their mirror images about the prior's centre (CoM ``-o``, each
        coefficient ``low + high - mu``; an odd count adds the centre itself), so the worlds'
        mean is exactly the nominal world. With ``nominal_share`` s, ``round(s n)`` of the
        worlds are the centre (CoM at the centroid, each coefficient mid-range) and the design
        spreads the others."""
        centre = round(self.nominal_share * self.n_variants)
        if centre:
            rest = replace(self, n_variants=self.n_variants - centre, nominal_share=0.0)
            return [self.centre()] * centre + (rest.variants() if rest.n_variants else [])
        if self.design == "antithetic":
            half = replace(self, n_variants=self.n_variants // 2, design="r2").variants()
            (c0, c1), (f0, f1) = self.contact_friction, self.floor_friction
            mirror = [
                Variant(
                    (-v.com_offset[0], -v.com_offset[1]),
                    c0 + c1 - v.contact_friction,
                    f0 + f1 - v.floor_friction,
                )
                for v in half
            ]
            return half + mirror + [self.centre()] * (self.n_variants % 2)
        n = self.n_variants
        k = np.arange(n)
        r = self.com_offset * np.sqrt((k + 0.5) / n)
        phi = k * GOLDEN_ANGLE
        if self.design == "lhs":
            from scipy.stats import qmc  # only here: scipy.stats is slow to import

            u = qmc.LatinHypercube(d=2, scramble=False, seed=LHS_SEED).random(n)
            u1, u2 = u[:, 0], u[:, 1]
        else:
            a1, a2 = 1.0 / PLASTIC, 1.0 / PLASTIC**2
            u1, u2 = (0.5 + a1 * k) % 1.0, (0.5 + a2 * k) % 1.0
        (c0, c1), (f0, f1) = self.contact_friction, self.floor_friction
        return [
            Variant(
                (float(r[i] * math.cos(phi[i])), float(r[i] * math.sin(phi[i]))),
                float(c0 + (c1 - c0) * u1[i]),
                float(f0 + (f1 - f0) * u2[i]),
            )
            for i in range(n)
        ]


def _shift_twist(rel: np.ndarray, o: np.ndarray) -> np.ndarray:
    """A displacement of the frame at ``o`` (object frame) as one of the object's frame."""
    c, s = np.cos(rel[:, 2]), np.sin(rel[:, 2])
    out = rel.copy()
    out[:, 0] += o[0] - (c * o[0] - s * o[1])
    out[:, 1] += o[1] - (s * o[0] + c * o[1])
    return out


def _variant_disc(models: TaskModels, v: Variant, rotation_exponent: float = 1.0) -> DiscPushModel:
    """The calibrated disc model in the variant's world, about its centre of mass (the rotation
    after the push scaled by the floor ratio to ``rotation_exponent``)."""
    nominal = models.parametric
    p = nominal.params
    mu_c, mu_f = models.params.contact_friction, models.params.floor_friction
    floor = mu_f / v.floor_friction
    params = replace(
        p,
        contact_friction=p.contact_friction * v.contact_friction / mu_c,
        slide=p.slide * floor,
        slide_rotation=p.slide_rotation * floor**rotation_exponent,
    )
    o = np.asarray(v.com_offset, dtype=float)
    shifted = Polygon(np.asarray(models.polygon.vertices) - o)
    return replace(nominal, polygon=shifted, params=params)


def _coarse(models: TaskModels, fn: Any) -> TabulatedModel:
    return TabulatedModel.build(
        models.polygon, fn, fallback=NoMotion(), **models.table_kwargs(fine=False)
    )


def variant_model(
    models: TaskModels,
    v: Variant,
    nominal: TabulatedModel | None = None,
    rotation_exponent: float = 1.0,
) -> TabulatedModel:
    """The push model of world ``v``: the calibrated model plus the disc model's change.

    ``nominal``: the nominal disc model on the residual grid, if already built (it is the same
    for every variant of a task); ``rotation_exponent``: the floor law of the rotation after
    the push (:attr:`PhysicsPrior.slide_rotation_exponent`)."""
    if nominal is None:
        nominal = _coarse(models, models.parametric._after_touch)
    disc = _variant_disc(models, v, rotation_exponent)
    o = np.asarray(v.com_offset, dtype=float)

    def moved(ux: np.ndarray, uy: np.ndarray, *a: np.ndarray) -> np.ndarray:
        return _shift_twist(disc._after_touch(ux - o[0], uy - o[1], *a), o)

    there = _coarse(models, moved)
    delta = replace(there, table=there.table - nominal.table)
    # the calibrated table's nodes hold the calibrated model: add the change read there
    calibrated = models.calibrated
    fine = TabulatedModel.build(
        models.polygon, delta._after_touch, fallback=models.fallback, **models.table_kwargs(True)
    )
    return replace(fine, table=calibrated.table + fine.table)


def variant_models(models: TaskModels, prior: PhysicsPrior) -> list[TabulatedModel]:
    """The models of ``prior.variants()`` for a task, built once per process (~1 s each) and
    kept with the task's other models (:class:`TaskModels`' cache)."""

    def make() -> list[TabulatedModel]:
        nominal = _coarse(models, models.parametric._after_touch)
        k = prior.slide_rotation_exponent
        return [variant_model(models, v, nominal, k) for v in prior.variants()]

    return models._get(f"variants {prior!r}", make)


def world_pushes(
    polygon: Polygon,
    params: WorldParams,
    v: Variant,
    contacts: np.ndarray,
    directions: np.ndarray,
    strokes: np.ndarray,
) -> np.ndarray:
    """Poses (N, 3) after pushes from rest at the origin in a pymunk world with ``v``'s physics
    (``params`` otherwise), along pusher lines (contacts, directions, strokes [m]): the truth
    a variant's model is checked against."""
    from push_env.world import PushWorld

    world_params = replace(
        params, contact_friction=v.contact_friction, floor_friction=v.floor_friction
    )
    world = PushWorld(polygon, world_params, com_offset=np.asarray(v.com_offset, dtype=float))
    back = world_params.pusher_radius + world_params.approach_gap
    out = np.zeros((len(contacts), 3))
    for i in range(len(contacts)):
        world.set_pose(np.zeros(3))
        start = contacts[i] - back * directions[i]
        out[i] = world.push(start, directions[i], float(strokes[i])).pose_after
    return out
