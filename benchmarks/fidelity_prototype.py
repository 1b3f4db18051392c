"""Prototype of a faithful floor friction for the pymunk world (issue 11), kept out of the
package: the shipped world's numbers are pinned bit for bit by other work.

Why the shipped world is not Coulomb: each friction cell is a ``PivotJoint`` from the static
body to the object, ``max_bias = 0``, ``max_force`` its share of ``mu m g``. The solver's
accumulated impulse ``j`` is updated as ``j <- clamp(j + K^-1 (-v))`` with the joint's
effective-mass matrix ``K = I / m + r_perp r_perp^T / I_body`` (``r`` from the centre of
mass), so a sliding cell's impulse ends parallel to ``K^-1 (-v)``, not to ``-v``: the force
leans towards the stiff direction, depends on the body's inertia and turns the body too much
(and, for the Z, the wrong way). `k_law_push` below integrates that law quasi-statically
and reproduces the shipped world; `coulomb_law_push` is the same integrator with ``-v``.

The fix prototyped here, ``CellBodyWorld``: each cell is its own point-mass body (a share of
the object's mass), pinned to the object at its anchor by a rigid ``PivotJoint`` and held by
the floor through a second ``PivotJoint`` (``max_bias = 0``, ``max_force`` = its share of
``mu m g``) anchored at the cell body's centre. That joint's effective mass is the cell's
own, ``K = I / m_cell``: isotropic, so the clamped impulse is along ``-v``, Coulomb's law.
The object's main body keeps the rest of the mass, with its moment reduced so that the
composite body has the true mass, centre of mass and moment: the dynamics (the slide after
the push) stay real.

Measured (issue 11's table, 252 pushes: box, triangle, Z; offsets 0-0.3 m; mu_c 0.2, 0.35,
0.8; strokes 0.1-0.4 m; at 0.02 m/s; worst case over the table; pushes per CPU second of
bench_env's random-policy env loop, the shipped world 869 in the same run):

| world | rotation | lateral | forward | pushes/s |
|---|---|---|---|---|
| shipped (K^-1 v joints, 16 cells) | 121 % | 121 % | 30.3 mm | 869 |
| cell16 (16 cells, 120 Hz) | 4.9 % | 19.5 % | 5.2 mm | 684 |
| cell36h60 (36 cells, 60 Hz) | 2.1 % | 3.3 % | 2.6 mm | 641 |
| cell64h60 (64 cells, 60 Hz) | 1.1 % | 2.6 % | 1.5 mm | 395 |

What is left at quasi-static speed is the quadrature of the pressure by point cells (the
reference solved on the same cells agrees with the world to ~0.1 %), worst on 0.4 m pushes
that turn the triangle ~47 degrees.

    python benchmarks/fidelity.py --worlds pymunk@0.02 cell36h60@0.02 cell36h60@0.2
    python benchmarks/fidelity_prototype.py [--speed]   # the K-law check and pushes/s
"""

from __future__ import annotations

import argparse
import math
import time
from dataclasses import replace

import numpy as np
import pymunk
from scipy.optimize import brentq

from push_env.constants import GRAVITY
from push_env.mechanics.quasistatic import contact_on_outline, sweep_to_contact
from push_env.world import PushWorld
from push_env.world_params import WorldParams

try:
    from push_env.mechanics.geometry import Polygon, make_shape
except ImportError:  # before the move into push_env/mechanics
    from push_env.geometry import Polygon, make_shape

CELL_MASS_SHARE = 0.5  # [-] share of the object's mass on the cell bodies (not tuned: it must
# leave the main body a positive moment; the floor joints' effective mass is the cells' own)


class CellBodyWorld(PushWorld):
    """`PushWorld` whose floor friction acts on per-cell point-mass bodies (Coulomb's law)."""

    def __init__(
        self,
        polygon: Polygon,
        params: WorldParams | None = None,
        *,
        mass_share: float = CELL_MASS_SHARE,
        com_offset: tuple[float, float] | np.ndarray | None = None,
    ) -> None:
        super().__init__(polygon, params, com_offset=com_offset)
        p = self.params
        space, body = self.space, self.body
        space.remove(*self.joints)
        cog = np.array(body.center_of_gravity, dtype=float)
        anchors, weights = self.cell_anchors, self.cell_weights
        spread = float(weights @ ((anchors - cog) ** 2).sum(1))  # [m^2] cells' moment / mass
        body.mass = p.mass * (1.0 - mass_share)
        body.moment = body.moment - p.mass * mass_share * spread
        if body.moment <= 0:
            raise ValueError(f"mass_share {mass_share} leaves the main body no moment")
        self.cells, self.joints, pins = [], [], []
        force = p.floor_friction * p.mass * GRAVITY * weights
        for anchor, w, f in zip(anchors, weights, force, strict=True):
            cell = pymunk.Body(p.mass * mass_share * w, math.inf)
            pin = pymunk.PivotJoint(body, cell, (float(anchor[0]), float(anchor[1])), (0, 0))
            pin.collide_bodies = False
            floor = pymunk.PivotJoint(space.static_body, cell, (0, 0), (0, 0))
            floor.max_bias = 0.0  # velocity constraint only: Coulomb friction, no spring back
            floor.max_force = float(f)
            floor.collide_bodies = False
            self.cells.append(cell)
            self.joints.append(floor)
            pins.append(pin)
        space.add(*self.cells, *pins, *self.joints)
        self.pins = pins
        self.set_pose(np.zeros(3))

    def set_cell_friction(self, mu: np.ndarray) -> None:  # only uniform floors here
        if hasattr(self, "cells"):
            raise NotImplementedError("CellBodyWorld has uniform floor friction only")
        super().set_cell_friction(mu)

    def set_pose(self, pose: np.ndarray) -> None:
        super().set_pose(pose)
        for cell, world_pt in zip(self.cells, self.cell_positions(), strict=True):
            cell.position = (float(world_pt[0]), float(world_pt[1]))
            cell.velocity = (0.0, 0.0)
            self.space.reindex_shapes_for_body(cell)


def _variant(cells: int, dt: float):
    def factory(poly: Polygon, params: WorldParams) -> CellBodyWorld:
        return CellBodyWorld(poly, replace(params, min_friction_cells=cells, dt=dt))

    return factory


# Variants: friction cells and physics step. 60 Hz halves the steps (mechanics.md section 3:
# it changes a push's rotation by < 0.1 deg) to pay for more cells.
def _iterations(n: int):
    """The shipped world with ``n`` solver iterations instead of SOLVER_ITERATIONS (issue 11's
    speed study: the solver is most of a substep's cost)."""

    def factory(poly: Polygon, params: WorldParams) -> PushWorld:
        return PushWorld(poly, replace(params, iterations=n))

    return factory


MODELS = {
    "coulomb-it5": _iterations(5),
    "cell16": _variant(16, 1 / 120),
    "cell25h60": _variant(25, 1 / 60),
    "cell36h60": _variant(36, 1 / 60),
    "cell64h60": _variant(64, 1 / 60),
}


# --- The K^-1 v law, quasi-statically -------------------------------------------------------
def _law_push(world: PushWorld, start, direction, stroke, law: str, substep: float = 1e-3):
    """Quasi-static sticking push of ``world``'s polygon with the floor force of each of its
    friction cells along ``-v`` (``law="coulomb"``) or ``K^-1 (-v)`` (``law="k"``, the
    clamped PivotJoint impulse): the twist's rotation rate is the root of the moment of
    the friction about the contact. Explicit Euler over the pusher's travel."""
    v = np.asarray(world.polygon.vertices, dtype=float)
    r = world.params.pusher_radius
    cog = np.array(world.body.center_of_gravity, dtype=float)
    anchors, weights = world.cell_anchors, world.cell_weights
    m, inertia = world.body.mass, world.body.moment
    rel = anchors - cog
    kinv = []
    for x, y in rel:
        k = np.eye(2) / m + np.array([[y * y, -x * y], [-x * y, x * x]]) / inertia
        kinv.append(np.linalg.inv(k))
    kinv = np.array(kinv)
    d = np.asarray(direction, dtype=float)
    pose = np.zeros(3)
    centre = np.asarray(start, dtype=float) + sweep_to_contact(v, start, d, r) * d
    done = 0.0
    while done < stroke - 1e-12:
        h = min(substep, stroke - done)
        c, s = math.cos(pose[2]), math.sin(pose[2])
        rot = np.array([[c, -s], [s, c]])
        local = rot.T @ (centre - pose[:2])
        point, dist = contact_on_outline(v, local)
        u = rot.T @ d

        def moment(w: float, point=point, u=u) -> float:
            rho = anchors - point
            vel = u + w * np.stack([-rho[:, 1], rho[:, 0]], 1)
            f = -vel if law == "coulomb" else -np.einsum("kij,kj->ki", kinv, vel)
            f = weights[:, None] * f / np.linalg.norm(f, axis=1)[:, None]
            return float((rho[:, 0] * f[:, 1] - rho[:, 1] * f[:, 0]).sum())

        w = brentq(moment, -50.0, 50.0, xtol=1e-12)
        twist = np.array([u[0] + w * point[1], u[1] - w * point[0], w])
        pose = pose + h * np.array([*(rot @ twist[:2]), w])
        centre = centre + h * d
        c, s = math.cos(pose[2]), math.sin(pose[2])
        rot = np.array([[c, -s], [s, c]])
        point, dist = contact_on_outline(v, rot.T @ (centre - pose[:2]))
        normal = rot @ (point - rot.T @ (centre - pose[:2])) / dist
        pose[:2] += normal * (r - dist)  # stay in contact
        done += h
    return pose


def k_law_table() -> list[tuple]:
    """Rotation of sticking pushes: K-law and Coulomb-law quasi-static integrations on the
    world's own 16 cells, against the shipped world at 0.02 m/s (mu_c = 5: sticking)."""
    rows = []
    for name, off in (("box", 0.05), ("box", 0.1), ("box", 0.2), ("z_shape", 0.05)):
        poly = make_shape(name)
        params = WorldParams(contact_friction=5.0, push_speed=0.02)
        y0 = float(poly.vertices[:, 1].min())
        d = np.array([0.0, 1.0])
        start = np.array([off, y0]) - d * (params.pusher_radius + params.approach_gap)
        world = PushWorld(poly, params)
        world.set_pose(np.zeros(3))
        sim = math.degrees(world.push(start, d, 0.18).pose_after[2])
        k = math.degrees(_law_push(world, start, d, 0.18, "k")[2])
        coulomb = math.degrees(_law_push(world, start, d, 0.18, "coulomb")[2])
        world4 = PushWorld(poly, params)
        world4.body.moment *= 4
        k4 = math.degrees(_law_push(world4, start, d, 0.18, "k")[2])
        world4.set_pose(np.zeros(3))
        sim4 = math.degrees(world4.push(start, d, 0.18).pose_after[2])
        rows.append((name, off, sim, k, sim4, k4, coulomb))
    return rows


def pushes_per_second(factory, n: int = 300, seed: int = 0) -> float:
    """Random 0.18 m pushes on the box's faces (the env's stroke and speed), pushes / s."""
    rng = np.random.default_rng(seed)
    poly = make_shape("box")
    params = WorldParams()
    world = factory(poly, params)
    s_all = rng.uniform(0, 1, n)
    t0 = time.process_time()  # CPU time: robust to other jobs on the machine
    for s in s_all:
        world.set_pose(np.zeros(3))
        point, normal, _ = poly.point_at(s)
        start = point - normal * (params.pusher_radius + params.approach_gap)
        world.push(start, normal, 0.18)
    return n / (time.process_time() - t0)


def bench_env(factory, pushes: int) -> float:
    """benchmarks/bench_env.py's measurement (SensorlessPush-v0, random policy) with the env's
    world built by ``factory``; pushes per second."""
    import bench_env as B

    import push_env.env as E

    plain = E.PushWorld
    E.PushWorld = lambda poly, params, com_offset=None: factory(poly, params)
    try:
        cpu = time.process_time()
        B.bench_push_env(pushes)
        # CPU time of this process, not wall time: other jobs on a shared machine inflate
        # the wall time (bench_env.py's own figure) but not this
        return pushes / (time.process_time() - cpu)
    finally:
        E.PushWorld = plain


def main() -> None:
    ap = argparse.ArgumentParser(description="K^-1 v check and speed of the prototype")
    ap.add_argument("--speed", action="store_true", help="only the pushes/s measurements")
    ap.add_argument("--pushes", type=int, default=1000, help="pushes per env measurement")
    args = ap.parse_args()
    if not args.speed:
        print("| shape | offset | world@0.02 | K-law QS | world 4x I | K-law 4x I | Coulomb QS |")
        print("|---|---|---|---|---|---|---|")
        for row in k_law_table():
            print("| {} | {:.2f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} | {:.3f} |".format(*row))
    models = {"pymunk": lambda poly, params: PushWorld(poly, params), **MODELS}
    print(
        "| world | world.push only [pushes/CPU s] | env, bench_env [pushes/CPU s] | env / shipped |"
    )
    print("|---|---|---|---|")
    for name, factory in models.items():  # interleaved with the shipped world: a loaded
        ref = bench_env(models["pymunk"], args.pushes)  # machine scales both alike
        env = bench_env(factory, args.pushes)
        print(
            f"| {name} | {pushes_per_second(factory):.0f} | {env:.0f} | {env / ref:.2f} |",
            flush=True,
        )


if __name__ == "__main__":
    main()
