"""One particle planner for many envs: their decisions' candidate pushes in one numpy call.

A :class:`~baselines.particles.ParticlePlanner` decides for one env; most of a decision is the
outcome of every full-stroke candidate push for every particle (P particles x C contacts
lookups in the push model). :class:`PlannerBatch` holds one planner state per env (its
particles, its foreseen outcome, its declined ends) and computes that part for K envs at once,
K x P x C lookups in one call; the rest of each decision (the final approach, the end's
acceptance) runs per env through :meth:`ParticlePlanner.choose`, the planner's own code.

Every env's decision is the one its own planner would make, bit for bit
(``tests/test_planner_batch.py``): the arithmetic is the planner's, elementwise, and the
reductions run over the particles' axis in the same order. So the hybrid ``robust+residual``
can be trained in the batched model world against the planner it is judged with in pymunk.
"""

from __future__ import annotations

import copy
import math

import numpy as np

from baselines.particles import ParticlePlanner, _Candidates
from baselines.risk import cvar
from push_env.mechanics.frames import wrap_angle_mod

__all__ = ["PlannerBatch"]


class PlannerBatch:
    """``n`` copies of ``planner``'s state (one per env), deciding together.

    Rows are env indices. :meth:`reset` draws a row's particles around its believed start,
    :meth:`follow` moves them along a push that was not the row's own proposal, :meth:`advance`
    takes the foreseen outcome of the last push, :meth:`plan` decides the next push of rows.
    The particles of row ``i`` are ``planners[i].particles``.
    """

    def __init__(self, planner: ParticlePlanner, n: int) -> None:
        if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
            raise ValueError(f"a planner batch needs a positive number of envs, got {n!r}")
        self.template = planner
        self.planners = [self._copy(planner) for _ in range(int(n))]

    @staticmethod
    def _copy(planner: ParticlePlanner) -> ParticlePlanner:
        """A fresh state of ``planner`` sharing its read-only tables (its own noise stream)."""
        p = copy.copy(planner)
        p.particles, p._next, p._declined, p.decisions = None, None, 0, 0
        p._noise_rng = np.random.default_rng(planner.settings.seed + 1)
        return p

    def __len__(self) -> int:
        return len(self.planners)

    def reset(self, rows: np.ndarray, beliefs: np.ndarray) -> None:
        """Particles of ``rows`` around their believed start poses ``beliefs`` (K, 3)."""
        for i, b in zip(rows, beliefs, strict=True):
            self.planners[i].reset(b)

    def advance(self, rows: np.ndarray) -> None:
        """The particles of ``rows`` after their last push, as foreseen when it was chosen
        (or as :meth:`follow` set it)."""
        for i in rows:
            self.planners[i]._advance()

    def follow(
        self, rows: np.ndarray, beliefs: np.ndarray, s: np.ndarray, length: np.ndarray
    ) -> None:
        """Foresee the particles of ``rows`` after the pushes the envs made instead of their
        proposals: contact ``s`` (perimeter fraction) and stroke ``length`` [m] from the
        ``beliefs`` (K, 3) the pushes were placed on; unchanged where the disc cannot reach the
        contact (the env then does not push). :meth:`advance` then takes them."""
        rows = np.asarray(rows, dtype=int)
        if rows.size == 0:
            return
        pl = self.template
        reach = np.asarray(pl.polygon.reachable(s, pl.pusher_radius), bool)
        for i in rows[~reach]:
            self.planners[i]._next = self.planners[i].particles.copy()
        rows, beliefs, s, length = rows[reach], beliefs[reach], s[reach], length[reach]
        if rows.size == 0:
            return
        pts, nrm, _ = pl.polygon.point_at(s)
        parts = np.stack([self.planners[i].particles for i in rows])
        out = self._outcomes(parts, beliefs, pts[:, None], nrm[:, None], length[:, None])[:, :, 0]
        out[..., 2] = wrap_angle_mod(out[..., 2])
        for k, i in enumerate(rows):
            self.planners[i]._next = out[k]

    def plan(self, rows: np.ndarray, beliefs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The next push of each of ``rows`` from its env's belief (K, 3): candidate indices
        into the planner's ``s`` (K,) and strokes [m] (K,), each its planner's
        :meth:`ParticlePlanner.plan`."""
        rows = np.asarray(rows, dtype=int)
        idx, lengths = np.zeros(rows.size, dtype=int), np.zeros(rows.size)
        if rows.size == 0:
            return idx, lengths
        pl = self.template
        planners = [self.planners[i] for i in rows]
        aims = [p.aim() for p in planners]
        target = np.stack([a[1] for a in aims])
        tangent = np.stack([a[2] for a in aims])
        parts = np.stack([p.particles for p in planners])
        out, cost = self._first(parts, beliefs, target, tangent)
        n = len(pl.s)
        all_idx, step = np.arange(n), np.full(n, pl.step_size)
        for k, p in enumerate(planners):
            b = beliefs[k]
            first = _Candidates(all_idx, step, out[k], cost[k], p._terminates(b, all_idx, step))
            i, length = p.choose(b, first, aims[k][0], aims[k][1], aims[k][2])
            p.decisions += 1
            idx[k], lengths[k] = i, length
        return idx, lengths

    # ------------------------------------------------------------------ the batched part
    def _first(
        self, parts: np.ndarray, beliefs: np.ndarray, target: np.ndarray, tangent: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Every row's full-stroke candidates: outcomes (K, P, C, 3) and costs (K, C), as
        :meth:`ParticlePlanner._candidates` computes them for one."""
        pl = self.template
        st = pl.settings
        n = len(pl.s)
        out = self._outcomes(parts, beliefs, pl.points, pl.normals, np.full(n, pl.step_size))
        ex = out[..., 0] - target[:, None, None, 0]
        ey = out[..., 1] - target[:, None, None, 1]
        tx, ty = tangent[:, None, None, 0], tangent[:, None, None, 1]
        along = ex * tx + ey * ty
        across = ey * tx - ex * ty
        d2 = along * along + st.lateral_weight * across * across
        var = wrap_angle_mod(out[..., 2] - out[:, :1, :, 2]).var(axis=1)
        cost = d2.mean(axis=1) + st.orientation_weight * pl.gyration2 * var
        if st.risk_weight > 0:  # the worst particles' error, priced too
            cost = cost + st.risk_weight * np.stack([cvar(d, st.risk_level) for d in d2])
        return out, cost

    def _outcomes(
        self,
        parts: np.ndarray,
        beliefs: np.ndarray,
        pts: np.ndarray,
        nrm: np.ndarray,
        lengths: np.ndarray,
    ) -> np.ndarray:
        """Particle poses (K, P, C, 3) after pushes on lines ``pts``/``nrm`` (C, 2) or
        (K, C, 2), object frame, with strokes ``lengths`` (C,) or (K, C), each executed from
        its row's belief (:meth:`ParticlePlanner._outcomes`, for K rows)."""
        pl = self.template
        cb = np.array([math.cos(b) for b in beliefs[:, 2]])[:, None]
        sb = np.array([math.sin(b) for b in beliefs[:, 2]])[:, None]
        pts = np.broadcast_to(pts, (len(beliefs), *pts.shape[-2:]))
        nrm = np.broadcast_to(nrm, pts.shape)
        cwx = beliefs[:, 0, None] + cb * pts[..., 0] - sb * pts[..., 1]  # contacts in the world
        cwy = beliefs[:, 1, None] + sb * pts[..., 0] + cb * pts[..., 1]
        dwx = cb * nrm[..., 0] - sb * nrm[..., 1]  # push directions in the world
        dwy = sb * nrm[..., 0] + cb * nrm[..., 1]
        c, s = np.cos(parts[..., 2])[..., None], np.sin(parts[..., 2])[..., None]
        rx = cwx[:, None] - parts[..., 0, None]
        ry = cwy[:, None] - parts[..., 1, None]
        lx, ly = c * rx + s * ry, -s * rx + c * ry
        ldx = c * dwx[:, None] + s * dwy[:, None]
        ldy = -s * dwx[:, None] + c * dwy[:, None]
        shape = lx.shape  # (K, P, C)
        lengths = np.asarray(lengths, dtype=float)
        ls = np.broadcast_to(lengths[:, None] if lengths.ndim == 2 else lengths, shape)
        flat = (lx.ravel(), ly.ravel(), ldx.ravel(), ldy.ravel(), ls.ravel())
        if len(pl.models) == 1:
            rel = pl.models[0].displacement(*flat).reshape(*shape, 3)
        elif pl._stacked is not None:  # one lookup in the stacked tables of the worlds
            layer = np.broadcast_to(pl._layer[None, :, None], shape).ravel()
            rel = pl._stacked.displacement(*flat, layer=layer).reshape(*shape, 3)
        else:  # each world's particles through that world's model
            rel = np.empty((*shape, 3))
            layer = np.broadcast_to(pl._layer[None, :, None], shape).ravel()
            for k, m in enumerate(pl.models):
                g = layer == k
                rel.reshape(-1, 3)[g] = m.displacement(*(f[g] for f in flat))
        out = np.empty_like(rel)
        out[..., 0] = parts[..., 0, None] + c * rel[..., 0] - s * rel[..., 1]
        out[..., 1] = parts[..., 1, None] + s * rel[..., 0] + c * rel[..., 1]
        out[..., 2] = parts[..., 2, None] + rel[..., 2]
        return out
