"""The pymunk floor: Coulomb friction between the pushed object and the floor.

The floor's friction comes in two models (``WorldParams.floor_model``;
:func:`push_env.world_params.floor_params` sets each one's cells and substep):

- ``"coulomb"``, the default, a faithful Coulomb floor: each friction cell is a point-mass
  body, pinned to the object at its anchor and held by a floor joint at its own centre
  (``max_bias = 0``, a pure velocity constraint; ``max_force`` its share of ``mu m g``). The
  joint's clamped impulse is ``K^-1 (-v)`` with ``K = I / m_cell`` isotropic, so it is along
  ``-v``: Coulomb's law. The composite keeps the true mass, centre of mass and moment (the
  slide after the push is real), and the anchors are spread to the footprint's mean distance
  (:func:`push_env.mechanics.floor_cells.spread_anchors`). At quasi-static speed it is within
  1.75 % in rotation, 3.24 % in lateral and 1.05 mm in forward motion of the exact reference on
  benchmarks/fidelity.py's 252 pushes (docs/physics/fidelity.json).
- ``"joints"``, the earlier floor: a grid of ``PivotJoint`` s from the static body to points
  of the footprint. Their clamped impulse ``K^-1 (-v)``, with
  ``K = I / m + r_perp r_perp^T / I_body`` anisotropic away from the centre of mass, leans off
  ``-v``, and the object turns up to twice as far as Coulomb friction lets it.

The joints' ``max_force`` (the friction each cell can give) is set by the world
(:meth:`push_env.world.PushWorld.set_cell_friction`), so a floor can have patches.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pymunk

from push_env import constants as C
from push_env.mechanics.floor_cells import pressure_weights, spread_anchors
from push_env.mechanics.geometry import Polygon
from push_env.world_params import WorldParams


@dataclass(frozen=True, kw_only=True)
class Floor:
    """The floor under one object: its friction joints and where they hold it."""

    joints: list[pymunk.PivotJoint]  # one per cell; max_force is the cell's friction
    cells: list[pymunk.Body]  # the Coulomb floor's cell bodies (empty for "joints")
    anchors: np.ndarray  # (N, 2) [m] cell anchors in the object frame
    weights: np.ndarray  # (N,) share of the object's weight each cell carries


def build_floor(
    space: pymunk.Space,
    body: pymunk.Body,
    polygon: Polygon,
    params: WorldParams,
    cog: np.ndarray,
) -> Floor:
    """Add ``params.floor_model``'s floor under ``body`` (centre of gravity ``cog`` in the
    object frame) to ``space``."""
    anchors, weights = polygon.friction_cells(params.min_friction_cells)
    if params.floor_model == "coulomb":
        anchors = spread_anchors(anchors, weights, polygon.friction_radius)
        weights = pressure_weights(anchors, weights, cog)
        cells, joints = coulomb_floor(space, body, anchors, weights, cog, params.mass)
    else:
        weights = pressure_weights(anchors, weights, cog)
        cells, joints = [], joint_floor(space, body, anchors)
    return Floor(joints=joints, cells=cells, anchors=anchors, weights=weights)


def joint_floor(
    space: pymunk.Space, body: pymunk.Body, anchors: np.ndarray
) -> list[pymunk.PivotJoint]:
    """The joints floor: one velocity-only PivotJoint from the static body per anchor."""
    joints = []
    for anchor in anchors:
        a = (float(anchor[0]), float(anchor[1]))
        joint = pymunk.PivotJoint(space.static_body, body, a, a)
        joint.max_bias = 0.0  # velocity constraint only: Coulomb friction, no spring back
        joint.collide_bodies = False
        joints.append(joint)
    space.add(*joints)
    return joints


def coulomb_floor(
    space: pymunk.Space,
    body: pymunk.Body,
    anchors: np.ndarray,
    weights: np.ndarray,
    cog: np.ndarray,
    mass: float,
) -> tuple[list[pymunk.Body], list[pymunk.PivotJoint]]:
    """The Coulomb floor (module docstring): a point-mass body per cell, carrying its share of
    ``COULOMB_CELL_MASS_SHARE`` of the mass (pressure-weighted, so the cells' centre of mass is
    the body's), pinned to ``body`` at its anchor and held by a floor joint at its centre.
    ``body`` keeps the rest of the mass and moment. Returns the cells and their floor joints."""
    share = C.COULOMB_CELL_MASS_SHARE
    spread = float(weights @ ((anchors - cog) ** 2).sum(1))  # [m^2] cells' moment per mass
    moment = body.moment - mass * share * spread
    if moment <= 0:
        raise ValueError(f"cell mass share {share} leaves the object's body no moment")
    body.mass, body.moment = mass * (1.0 - share), moment
    cells, pins, floor = [], [], []
    for (ax, ay), w in zip(anchors.tolist(), weights.tolist(), strict=True):
        cell = pymunk.Body(mass * share * w, math.inf)
        pin = pymunk.PivotJoint(body, cell, (ax, ay), (0.0, 0.0))
        pin.error_bias = C.COULOMB_PIN_ERROR_BIAS
        joint = pymunk.PivotJoint(space.static_body, cell, (0.0, 0.0), (0.0, 0.0))
        joint.max_bias = 0.0  # velocity constraint only: Coulomb friction, no spring back
        pin.collide_bodies = joint.collide_bodies = False
        cells.append(cell)
        pins.append(pin)
        floor.append(joint)
    space.add(*cells, *pins, *floor)
    return cells, floor
