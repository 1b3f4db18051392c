"""A disc-pusher model read from a table over pusher lines: fast planning with any model
(conventions as in :mod:`push_env.mechanics.models.disc`, whose line logic it shares)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field, replace
from typing import Any, ClassVar

import numpy as np
from numpy.typing import ArrayLike

from push_env.constants import APPROACH_GAP, PUSHER_RADIUS
from push_env.mechanics.geometry import Polygon
from push_env.mechanics.models import _kernels
from push_env.mechanics.models._inputs import clip, line_inputs
from push_env.mechanics.models.disc import _LineModel
from push_env.mechanics.models.outline import Outline

__all__ = ["TabulatedModel"]

NODE_LEAD = 0.03  # [m] a table node's disc starts this far before touching a face head-on
TOUCH_TOLERANCE = 2e-3  # [m] a concave table cell serves a line if they touch this close


@dataclass(frozen=True, eq=False)
class TabulatedModel(_LineModel):
    """A disc-pusher model read from a table over pusher lines, for fast planning.

    A line is indexed by where it crosses the first edge it enters (the edge extended by
    ``extension`` beyond both vertices, so that lines grazing a corner are covered) and by its
    angle to that edge's inward normal (within ``max_angle``). For each node of that grid the
    table holds where along the line the disc first touches (relative to the crossing) and,
    for each stroke in ``lengths``, the body displacement; it is interpolated (bilinearly in
    position and angle, linearly in stroke). Nodes sit at both vertices of every edge, so no
    cell straddles a corner. Lines outside the table (steeper, or crossing no edge) and
    cells with a node that never touches are computed by ``fallback``.

    Build it with :meth:`build` from any ``fn(ux, uy, dx, dy, stroke) -> (N, 3)``: the
    displacement when the disc, touching the outline with its centre at u, strokes on along d.

    :meth:`stack` joins tables of one grid into one model with layers (several worlds' models
    of one polygon): ``displacement(..., layer=k)`` reads layer ``k[i]`` for line ``i`` in one
    vectorized lookup; lines off the table use the fallback of the first.
    """

    polygon: Polygon
    table: np.ndarray  # (nodes, angles, lengths, 3) body displacements
    touch: np.ndarray  # (nodes, angles) first touch along the line from the crossing [m]
    edge_nodes: tuple[int, ...]  # nodes per edge, extension included
    edge_offset: tuple[int, ...]  # nodes before each edge's first vertex (the extension)
    max_angle: float  # [rad]
    lengths: tuple[float, ...]  # [m] stroke nodes, evenly spaced from 0
    fallback: _LineModel | None = None
    pusher_radius: float = PUSHER_RADIUS
    approach_gap: float = APPROACH_GAP
    layers: np.ndarray | None = None  # (K, nodes, angles, lengths, 3): stacked tables
    name: ClassVar[str] = "tabulated"
    _outline: Outline = field(init=False, repr=False)
    _flat: np.ndarray = field(init=False, repr=False)
    _by_n: dict[int, tuple[np.ndarray, ...]] = field(init=False, repr=False)
    _counts: np.ndarray = field(init=False, repr=False)  # nodes per edge
    _first: np.ndarray = field(init=False, repr=False)  # each edge's first node
    _touch_flat: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        nodes = int(sum(self.edge_nodes))
        table = np.asarray(self.table, dtype=float)
        touch = np.asarray(self.touch, dtype=float)
        if table.ndim != 4 or table.shape[0] != nodes or table.shape[2] != len(self.lengths):
            raise ValueError(
                f"table must have shape ({nodes}, angles, {len(self.lengths)}, 3), "
                f"got {table.shape}"
            )
        if touch.shape != table.shape[:2]:
            raise ValueError(f"touch must have shape {table.shape[:2]}, got {touch.shape}")
        if len(self.edge_nodes) != len(self.polygon.vertices):
            raise ValueError(f"edge_nodes must give one count per edge, got {self.edge_nodes}")
        object.__setattr__(self, "table", table)
        object.__setattr__(self, "touch", touch)
        object.__setattr__(self, "_outline", Outline(self.polygon, self.pusher_radius))
        object.__setattr__(self, "_by_n", {})
        counts = np.asarray(self.edge_nodes)
        object.__setattr__(self, "_counts", counts)
        object.__setattr__(self, "_first", np.concatenate([[0], np.cumsum(counts)[:-1]]))
        object.__setattr__(self, "_touch_flat", touch.ravel())
        flat = table.reshape(-1, 3)
        if self.layers is not None:
            layers = np.asarray(self.layers, dtype=float)
            if layers.shape[1:] != table.shape:
                raise ValueError(f"layers must have shape (K, *{table.shape}), got {layers.shape}")
            object.__setattr__(self, "layers", layers)
            flat = layers.reshape(-1, 3)
        object.__setattr__(self, "_flat", flat)

    @property
    def n_layers(self) -> int:
        """How many tables this model holds (1 unless made by :meth:`stack`)."""
        return 1 if self.layers is None else len(self.layers)

    @classmethod
    def stack(cls, tables: list[TabulatedModel]) -> TabulatedModel:
        """One model of the layers ``tables`` (same polygon and grid; ValueError otherwise)."""
        first = tables[0]
        for t in tables[1:]:
            same = (
                t.table.shape == first.table.shape
                and t.edge_nodes == first.edge_nodes
                and t.lengths == first.lengths
                and t.max_angle == first.max_angle
                and np.array_equal(t.touch, first.touch, equal_nan=True)
            )
            if not same:
                raise ValueError("tables to stack must share one polygon and grid")
        return replace(first, layers=np.stack([t.table for t in tables]))

    @classmethod
    def stack_tables(cls, models: list[Any]) -> TabulatedModel | None:
        """:meth:`stack` of ``models`` when they are two or more tables of one grid, else None."""
        if len(models) < 2 or not all(isinstance(m, TabulatedModel) for m in models):
            return None
        try:
            return cls.stack(models)
        except ValueError:
            return None

    @classmethod
    def build(
        cls,
        polygon: Polygon,
        fn: Any,
        *,
        spacing: float = 0.01,
        max_angle: float = math.radians(20.0),
        n_angles: int = 41,
        lengths: ArrayLike = (0.0, 0.03, 0.06, 0.09, 0.12, 0.15, 0.18, 0.21),
        extension: float | None = None,
        fallback: _LineModel | None = None,
        pusher_radius: float = PUSHER_RADIUS,
        approach_gap: float = APPROACH_GAP,
    ) -> TabulatedModel:
        """Evaluate ``fn`` on the table's nodes (one batched call) and wrap the result.

        ``extension`` defaults to 1.1 pusher radii: beyond it a line within ``max_angle`` of
        the normal cannot touch the edge's vertex.
        """
        if not (math.isfinite(spacing) and spacing > 0):
            raise ValueError(f"spacing must be positive, got {spacing!r}")
        if not (0 < max_angle < math.pi / 2):
            raise ValueError(f"max_angle must be in (0, pi/2), got {max_angle!r}")
        if int(n_angles) != n_angles or n_angles < 2:
            raise ValueError(f"n_angles must be an integer >= 2, got {n_angles!r}")
        ls = np.asarray(lengths, dtype=float)
        if ls.ndim != 1 or len(ls) < 2 or ls[0] != 0 or not np.allclose(np.diff(ls), ls[1]):
            raise ValueError(f"lengths must be evenly spaced from 0, got {lengths!r}")
        ext = 1.1 * pusher_radius if extension is None else float(extension)
        if not (math.isfinite(ext) and ext >= 0):
            raise ValueError(f"extension must be finite and >= 0, got {extension!r}")
        outline = Outline(polygon, pusher_radius)
        counts, offsets, pts, nin = [], [], [], []
        for k, ln in enumerate(outline.ln):
            m = max(1, int(math.ceil(ln / spacing)))
            h = ln / m
            q = int(math.ceil(ext / h - 1e-9)) if ext > 0 else 0
            f = (np.arange(m + 1 + 2 * q) - q) * h
            counts.append(len(f))
            offsets.append(q)
            pts.append(outline.a[k] + f[:, None] * outline.u[k])
            nin.append(np.repeat(-outline.out[k][None], len(f), axis=0))
        p, nn = np.concatenate(pts), np.concatenate(nin)
        psi = np.linspace(-max_angle, max_angle, int(n_angles))
        cp, sp = np.cos(psi), np.sin(psi)
        dx = (nn[:, None, 0] * cp - nn[:, None, 1] * sp).ravel()
        dy = (nn[:, None, 0] * sp + nn[:, None, 1] * cp).ravel()
        px = np.repeat(p[:, 0], len(psi))
        py = np.repeat(p[:, 1], len(psi))
        # each node's disc starts just before the crossing (as a planner's push does), so a
        # concave outline's other parts behind it do not count; overlapping there: no node
        t_node = np.repeat(-(pusher_radius / cp + NODE_LEAD)[None], len(p), axis=0).ravel()
        t0 = outline.first_touch(px, py, dx, dy, t_node)
        t0[outline.overlaps(px + t_node * dx, py + t_node * dy)] = np.nan
        touch = t0.reshape(len(p), len(psi))
        hit = np.isfinite(t0)
        nl = len(ls)
        rep = np.repeat(np.flatnonzero(hit), nl)
        st = np.tile(ls, int(hit.sum()))
        rel = np.zeros((len(px), nl, 3))
        if rep.size:
            tt = t0[rep]
            out = np.asarray(
                fn(px[rep] + tt * dx[rep], py[rep] + tt * dy[rep], dx[rep], dy[rep], st),
                dtype=float,
            )
            rel[hit] = out.reshape(-1, nl, 3)
        rel[:, 0, :] = 0.0  # no stroke, no motion
        return cls(
            polygon,
            rel.reshape(len(p), len(psi), nl, 3),
            touch,
            tuple(counts),
            tuple(offsets),
            float(max_angle),
            tuple(float(v) for v in ls),
            fallback,
            pusher_radius,
            approach_gap,
        )

    def _locate(
        self, cx: np.ndarray, cy: np.ndarray, dx: np.ndarray, dy: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """First extended edge each line enters within the table's angles: edge (-1: none),
        line parameter of the crossing, fractional node index along the edge, angle [rad]."""
        o = self._outline
        n = len(cx)
        a0, a1, u0, u1, ln, first, o0, o1 = o._full(n)[:8]
        seg, offs, last = self._grid_full(n)
        rx, ry, ddx, ddy, md = o.lines_on_edges(cx, cy, dx, dy)
        cos_psi = -md  # d . inward normal
        sin_psi = ddy * o0
        sin_psi -= ddx * o1
        np.negative(sin_psi, out=sin_psi)
        ok = cos_psi > math.cos(self.max_angle) - 1e-12
        t = rx * o0
        t += ry * o1
        np.negative(t, out=t)
        t /= np.where(ok, md, -1.0)
        f = (rx + t * ddx) * u0
        f += (ry + t * ddy) * u1
        f /= ln
        f *= seg
        f += offs  # fractional node index on the edge
        ok &= f >= 0.0
        ok &= f <= last
        if not self.polygon.is_convex:  # the first crossing ahead of the disc's start
            lead = self.pusher_radius / np.maximum(cos_psi, 1e-3) + NODE_LEAD
            ok &= t - lead >= -(self.pusher_radius + self.approach_gap) - NODE_LEAD
        t = np.where(ok, t, np.inf)
        flat = t.argmin(axis=1)
        k = flat.copy()
        flat += first
        tk = t.ravel()[flat]
        edge = np.where(np.isfinite(tk), k, -1)
        psi = np.arctan2(sin_psi.ravel()[flat], cos_psi.ravel()[flat])
        return edge, tk, f.ravel()[flat], psi

    def _grid_full(self, n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per edge as (n, E) arrays: node intervals between its vertices, nodes before its
        first vertex, index of its last node (cached by n, as the outline's constants)."""
        size = 1 << max(n - 1, 0).bit_length()  # kept for powers of two, their first n rows
        full = self._by_n.get(size)
        if full is None:
            counts = np.asarray(self.edge_nodes)
            offs = np.asarray(self.edge_offset)
            cols = ((counts - 1 - 2 * offs).astype(float), offs, counts - 1)
            e = len(counts)
            full = tuple(np.ascontiguousarray(np.broadcast_to(v, (size, e))) for v in cols)
            self._by_n[size] = full
        return tuple(v[:n] for v in full)

    def displacement(
        self,
        cx: ArrayLike,
        cy: ArrayLike,
        dx: ArrayLike,
        dy: ArrayLike,
        length: ArrayLike,
        layer: ArrayLike | None = None,
    ) -> np.ndarray:
        """As :meth:`_LineModel.displacement`, with the first touch read from the table;
        ``layer`` (N,) picks each line's table of a :meth:`stack` (default: the first)."""
        cx, cy, dx, dy, length = line_inputs(cx, cy, dx, dy, length)
        n = len(cx)
        if layer is not None:
            layer = np.broadcast_to(np.asarray(layer, dtype=np.intp), (n,))
            if layer.size and (layer.min() < 0 or layer.max() >= self.n_layers):
                raise ValueError(f"layer must be in [0, {self.n_layers}), got {layer!r}")
        if n and _kernels.backend() == "numba":  # the same arithmetic, compiled
            lead, tol = NODE_LEAD, TOUCH_TOLERANCE
            rel, ok = _kernels.table_lookup(self, cx, cy, dx, dy, length, layer, lead, tol)
            return self._with_fallback(rel, ok, cx, cy, dx, dy, length)
        edge, t_cross, fi, psi = self._locate(cx, cy, dx, dy)
        ok = edge >= 0
        rows = np.flatnonzero(ok)
        e = edge[rows]
        counts, first = self._counts, self._first
        f = np.minimum(fi[rows], counts[e] - 1 - 1e-9)
        i0 = np.floor(f).astype(int)
        wf = f - i0
        i0 += first[e]
        na = self.touch.shape[1]
        pa = clip(
            (psi[rows] + self.max_angle) / (2 * self.max_angle) * (na - 1), 0.0, na - 1 - 1e-9
        )
        j0 = np.floor(pa).astype(int)
        wp = pa - j0
        corners = [(0, 0, (1 - wf) * (1 - wp)), (0, 1, (1 - wf) * wp)]
        corners += [(1, 0, wf * (1 - wp)), (1, 1, wf * wp)]
        tau = np.zeros(len(rows))
        cell = i0 * na + j0  # flat index of each line's cell in touch
        touch = self._touch_flat
        for a, b, wgt in corners:
            node = touch[cell + (a * na + b)]
            finite = np.isfinite(node)
            tau += np.where(wgt > 0, wgt * np.where(finite, node, 0.0), 0.0)
            tau[(wgt > 0) & ~finite] = np.inf
        good = np.isfinite(tau)  # a corner node that never touches: leave it to the fallback
        t0 = np.full(n, np.inf)
        t0[rows] = np.where(good, t_cross[rows] + tau, np.inf)
        ok[rows[~good]] = False
        if self.polygon.is_convex:
            t_start = -(self.pusher_radius + self.approach_gap)
            overlap = t0 < t_start
            stroke = np.where(overlap, t_start + self.approach_gap + length - t0, length)
            stroke = np.maximum(stroke, 0.0)  # np.clip(stroke, 0.0, None)
        else:  # a line may touch a concave outline in several places: check the touch
            exact, stroke = self._stroke(cx, cy, dx, dy, length)
            with np.errstate(invalid="ignore"):
                ok &= np.abs(t0 - exact) < TOUCH_TOLERANCE
        ok &= stroke <= self.lengths[-1]
        rel = np.zeros((n, 3))
        sel = np.flatnonzero(ok)
        if sel.size:
            keep = ok[rows]
            nl = len(self.lengths)
            li = np.minimum(stroke[sel] / self.lengths[1], nl - 1 - 1e-9)
            k0 = np.floor(li).astype(int)
            wl = li - k0
            base = (i0[keep] * na + j0[keep]) * nl + k0
            if layer is not None:
                base = base + layer[sel] * (self._flat.shape[0] // self.n_layers)
            out = np.zeros((sel.size, 3))
            flat = self._flat
            for a, b, wgt in corners:
                w2 = wgt[keep]
                idx = base + (a * na + b) * nl
                out += (w2 * (1 - wl))[:, None] * flat[idx]
                out += (w2 * wl)[:, None] * flat[idx + 1]
            rel[sel] = out
        return self._with_fallback(rel, ok, cx, cy, dx, dy, length)

    def _with_fallback(self, rel: np.ndarray, ok: np.ndarray, *line: np.ndarray) -> np.ndarray:
        """``rel`` with the fallback's for the lines (cx, cy, dx, dy, length) not ``ok``."""
        cx, cy, dx, dy, length = line
        bad = np.flatnonzero(~ok & (length > 0))
        if bad.size:
            if self.fallback is None:
                raise ValueError(
                    f"{bad.size} pushes lie outside the table (angle beyond "
                    f"{self.max_angle:.3f} rad, stroke beyond {self.lengths[-1]} m, or no edge) "
                    "and there is no fallback model"
                )
            rel[bad] = self.fallback.displacement(cx[bad], cy[bad], dx[bad], dy[bad], length[bad])
        return rel

    def _after_touch(
        self, ux: np.ndarray, uy: np.ndarray, dx: np.ndarray, dy: np.ndarray, stroke: np.ndarray
    ) -> np.ndarray:
        return self.displacement(ux, uy, dx, dy, stroke)

    def save(self, path: str, dtype: Any = np.float32, **meta: Any) -> None:
        """Write the table (displacements as ``dtype``; float16 suits a residual of a few
        millimetres) and JSON-able ``meta`` to an ``.npz`` file."""
        np.savez_compressed(
            path,
            table=self.table.astype(dtype),
            touch=self.touch,
            edge_nodes=np.asarray(self.edge_nodes),
            edge_offset=np.asarray(self.edge_offset),
            max_angle=self.max_angle,
            lengths=np.asarray(self.lengths),
            vertices=np.asarray(self.polygon.vertices),
            geometry=np.array([self.pusher_radius, self.approach_gap]),
            meta=json.dumps(meta),
        )

    @classmethod
    def load(
        cls, path: str, polygon: Polygon, fallback: _LineModel | None = None
    ) -> TabulatedModel:
        """Read a table written by :meth:`save`; ValueError if it is of another polygon."""
        with np.load(path) as z:
            if z["vertices"].shape != polygon.vertices.shape or not np.allclose(
                z["vertices"], polygon.vertices, atol=1e-12
            ):
                raise ValueError(f"table {path!r} was built for another polygon")
            radius, gap = (float(v) for v in z["geometry"])
            return cls(
                polygon,
                z["table"].astype(float),
                z["touch"],
                tuple(int(v) for v in z["edge_nodes"]),
                tuple(int(v) for v in z["edge_offset"]),
                float(z["max_angle"]),
                tuple(float(v) for v in z["lengths"]),
                fallback,
                radius,
                gap,
            )
