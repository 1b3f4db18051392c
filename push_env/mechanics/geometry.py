"""Polygonal objects: exact mass properties, perimeter parametrisation,
reachability of contact points by a disc pusher, convex decomposition and friction cells.

Pure numpy + shapely. Frames and poses are in :mod:`push_env.mechanics.frames`; the body
frame has its origin at the centre of mass of a uniform-density polygon.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import shapely
from numpy.typing import ArrayLike
from shapely.geometry.polygon import orient

from push_env.constants import MIN_FRICTION_CELLS
from push_env.mechanics.frames import (  # re-exported for callers not yet moved to frames
    _as_points,
    rotate_vectors,
    rotation,
    to_local,
    to_world,
    wrap_angle,
)

__all__ = [
    "SHAPES",
    "Polygon",
    "make_shape",
    "rotate_vectors",
    "rotation",
    "to_local",
    "to_world",
    "wrap_angle",
]


# --- Polygon ------------------------------------------------------------------------------
def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def _ring_area_centroid(v: np.ndarray) -> tuple[float, np.ndarray]:
    """Signed shoelace area and area centroid of a closed vertex ring (V, 2)."""
    w = np.roll(v, -1, axis=0)
    cr = _cross(v, w)
    area = 0.5 * cr.sum()
    return float(area), ((v + w) * cr[:, None]).sum(axis=0) / (6.0 * area)


def _merge_once(pieces: list[list[int]], convex: Callable[[list[int]], bool]) -> bool:
    """Merge the first pair of index pieces sharing an edge whose union is convex (in place)."""
    for i, a in enumerate(pieces):
        edges_a = {(a[k], a[(k + 1) % len(a)]): k for k in range(len(a))}
        for j in range(i + 1, len(pieces)):
            b = pieces[j]
            shared = [k for k in range(len(b)) if (b[(k + 1) % len(b)], b[k]) in edges_a]
            if not shared:
                continue
            k = shared[0]
            ka = edges_a[(b[(k + 1) % len(b)], b[k])]
            ra = a[ka + 1 :] + a[: ka + 1]  # from the shared edge's far end round to its start
            rb = b[k + 1 :] + b[: k + 1]
            cand = ra + rb[1:-1]
            if convex(cand):
                pieces[i] = cand
                del pieces[j]
                return True
    return False


@dataclass(frozen=True, eq=False)
class Polygon:
    """Simple polygon, counter-clockwise, with its area centroid at the origin.

    Build it with `Polygon.from_vertices` (which validates and centres); `offset` is the
    centroid in the caller's input coordinates (input = vertices + offset).
    """

    vertices: np.ndarray
    offset: np.ndarray = field(default_factory=lambda: np.zeros(2))

    def __post_init__(self) -> None:
        for name in ("vertices", "offset"):
            arr = np.array(getattr(self, name), dtype=float)
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)
        if self.vertices.ndim != 2 or self.vertices.shape[1] != 2 or len(self.vertices) < 3:
            raise ValueError(f"vertices must have shape (V>=3, 2), got {self.vertices.shape}")

    @classmethod
    def from_vertices(cls, vertices: ArrayLike) -> Polygon:
        """Validate, orient counter-clockwise (keeping the first vertex first) and centre."""
        try:
            v = np.array(vertices, dtype=float)
        except (TypeError, ValueError) as exc:
            raise ValueError(
                f"vertices must be an array of shape (V, 2), got {vertices!r}"
            ) from exc
        if v.ndim != 2 or v.shape[1] != 2:
            raise ValueError(f"vertices must have shape (V, 2), got shape {v.shape}: {v.tolist()}")
        bad = ~np.isfinite(v).all(axis=1)
        if bad.any():
            raise ValueError(f"vertices must be finite, got {v[bad].tolist()} in {v.tolist()}")
        v = v[np.any(v != np.roll(v, -1, axis=0), axis=1)]  # repeated and closing vertices
        if len(v) < 3:
            raise ValueError(f"a polygon needs >= 3 distinct vertices, got {len(v)}: {v.tolist()}")
        sv = np.linalg.svd(v - v.mean(axis=0), compute_uv=False)
        if sv[1] <= 1e-12 * sv[0]:
            raise ValueError(f"polygon has zero area (collinear vertices): {v.tolist()}")
        reason = shapely.is_valid_reason(shapely.Polygon(v))
        if reason != "Valid Geometry":
            raise ValueError(f"polygon is not simple (self-intersecting: {reason}): {v.tolist()}")
        area, centroid = _ring_area_centroid(v)
        if area < 0:  # clockwise: v0, v_{n-1}, ..., v1
            v = np.concatenate([v[:1], v[:0:-1]])
        return cls(vertices=v - centroid, offset=centroid)

    # --- shapely view and edges -----------------------------------------------------------
    @cached_property
    def geom(self) -> shapely.Polygon:
        """The polygon as a prepared shapely geometry."""
        geom = shapely.Polygon(self.vertices)
        shapely.prepare(geom)
        return geom

    @cached_property
    def edge_starts(self) -> np.ndarray:
        return self.vertices.copy()

    @cached_property
    def edge_ends(self) -> np.ndarray:
        return np.roll(self.vertices, -1, axis=0)

    @cached_property
    def edge_lengths(self) -> np.ndarray:
        return np.linalg.norm(self.edge_ends - self.edge_starts, axis=1)

    @cached_property
    def edge_outward_normals(self) -> np.ndarray:
        d = (self.edge_ends - self.edge_starts) / self.edge_lengths[:, None]
        return np.stack([d[:, 1], -d[:, 0]], axis=1)  # right of a CCW edge is outside

    @cached_property
    def cumulative_lengths(self) -> np.ndarray:
        return np.concatenate([[0.0], np.cumsum(self.edge_lengths)])

    # --- mass properties ------------------------------------------------------------------
    @cached_property
    def area(self) -> float:
        return _ring_area_centroid(self.vertices)[0]

    @cached_property
    def perimeter(self) -> float:
        return float(self.edge_lengths.sum())

    @cached_property
    def moment_per_mass(self) -> float:
        """Polar second moment of area about the centroid divided by the area [m^2]."""
        a, b = self.edge_starts, self.edge_ends
        terms = (a * a + a * b + b * b).sum(axis=1)
        return float((_cross(a, b) * terms).sum() / 12.0 / self.area)

    @cached_property
    def friction_radius(self) -> float:
        """Mean distance from the centroid over the footprint, c (m_max = mu m g c).

        Exact: the signed triangle (origin, P, Q) of each edge contributes the integral of
        rho^3 / 3 over its polar angle, in closed form with t along the edge and d its offset.
        """
        p = self.edge_starts
        e = (self.edge_ends - p) / self.edge_lengths[:, None]
        d = _cross(p, e)
        ad = np.abs(d)
        safe = np.where(ad > 0, ad, 1.0)

        def prim(t: np.ndarray) -> np.ndarray:
            return (
                ad * t * np.hypot(ad, t) + np.where(ad > 0, ad**3 * np.arcsinh(t / safe), 0)
            ) / 6

        t0 = (p * e).sum(axis=1)
        return float((np.sign(d) * (prim(t0 + self.edge_lengths) - prim(t0))).sum() / self.area)

    @cached_property
    def is_convex(self) -> bool:
        d = self.edge_ends - self.edge_starts
        turns = _cross(d, np.roll(d, -1, axis=0))
        return bool(np.all(turns >= -1e-12 * self.edge_lengths.max() ** 2))

    # --- perimeter parametrisation --------------------------------------------------------
    def point_at(self, s: ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Perimeter fraction s in [0, 1] (1 wraps to 0), CCW from vertex 0 along edge 0.

        Returns (points (..., 2), inward unit normals (..., 2), edge indices (...)).
        """
        s = np.asarray(s, dtype=float)
        bad = ~((s >= 0) & (s <= 1))  # also catches NaN
        if bad.any():
            raise ValueError(f"perimeter fraction s must be in [0, 1], got {s[bad][:5].tolist()}")
        dist = np.where(s >= 1, 0.0, s * self.perimeter)
        cum = self.cumulative_lengths
        idx = np.clip(np.searchsorted(cum, dist, side="right") - 1, 0, len(self.vertices) - 1)
        frac = np.clip((dist - cum[idx]) / self.edge_lengths[idx], 0.0, 1.0)
        a, b = self.edge_starts[idx], self.edge_ends[idx]
        return a + frac[..., None] * (b - a), 0.0 - self.edge_outward_normals[idx], idx

    def sample_perimeter(self, n: int) -> np.ndarray:
        """n evenly spaced perimeter fractions in [0, 1): (arange(n) + 0.5) / n."""
        if int(n) != n or n < 1:
            raise ValueError(f"n must be a positive integer, got {n!r}")
        return (np.arange(int(n)) + 0.5) / int(n)

    def reachable(self, s: ArrayLike, radius: float, clearance: float = 1e-6) -> np.ndarray:
        """Whether a disc of `radius` can touch point_at(s) pushing along the inward normal.

        The disc must fit there (its centre p + radius n_out at distance >= radius - clearance
        from the polygon) and arrive along the normal from 10 radii away (the whole approach
        segment keeps that distance; the segment starts at the centre, so it covers both).
        """
        if not (np.isfinite(radius) and radius > 0):
            raise ValueError(f"radius must be positive and finite, got {radius!r}")
        if not (np.isfinite(clearance) and clearance >= 0):
            raise ValueError(f"clearance must be >= 0 and finite, got {clearance!r}")
        p, n_in, _ = self.point_at(s)
        centre = p.reshape(-1, 2) - radius * n_in.reshape(-1, 2)
        far = centre - 10.0 * radius * n_in.reshape(-1, 2)
        segments = shapely.linestrings(np.stack([centre, far], axis=1))
        ok = shapely.distance(self.geom, segments) >= radius - clearance
        return ok.reshape(np.shape(s))

    # --- derived geometry -----------------------------------------------------------------
    def outline(self, offset: float = 0.0) -> np.ndarray:
        """CCW vertex ring (K, 2), not closed, of the polygon grown by `offset` metres.

        Round joins (4 segments per quarter circle) so the margin is a true clearance; the
        chords of the arcs lie at least offset * cos(pi / 8) from the polygon.
        """
        if not np.isfinite(offset):
            raise ValueError(f"offset must be finite, got {offset!r}")
        if offset == 0:
            return self.vertices.copy()
        grown = shapely.buffer(self.geom, offset, quad_segs=4, join_style="round")
        if not isinstance(grown, shapely.Polygon) or grown.is_empty:
            raise ValueError(f"offset {offset} does not leave a single polygon")
        return np.asarray(orient(grown, 1.0).exterior.coords)[:-1]

    def convex_parts(self) -> list[np.ndarray]:
        """Convex CCW pieces whose union is the polygon (Hertel-Mehlhorn merged triangles)."""
        if self.is_convex:
            return [self.vertices.copy()]
        v = self.vertices
        tris = shapely.get_parts(shapely.constrained_delaunay_triangles(self.geom))
        corners = shapely.get_coordinates(tris).reshape(len(tris), 4, 2)[:, :3]
        ids = np.linalg.norm(corners[:, :, None, :] - v, axis=-1).argmin(axis=-1)
        area2 = _cross(v[ids[:, 1]] - v[ids[:, 0]], v[ids[:, 2]] - v[ids[:, 0]])
        ids[area2 < 0] = ids[area2 < 0][:, ::-1]
        pieces = [list(t) for t in ids[np.abs(area2) > 1e-14 * self.area]]

        def convex(poly: list[int]) -> bool:
            d = np.diff(v[poly + poly[:1]], axis=0)
            return bool(np.all(_cross(d, np.roll(d, -1, axis=0)) >= -1e-12 * self.area))

        while _merge_once(pieces, convex):  # few pieces: greedily drop diagonals
            pass
        return [v[p].copy() for p in pieces]

    def contains(self, points: ArrayLike) -> np.ndarray:
        """Strict interior test (boundary excluded) for points (..., 2) -> bool (...)."""
        pts = _as_points(points)
        return shapely.contains_xy(self.geom, pts[..., 0], pts[..., 1])

    def distance(self, points: ArrayLike) -> np.ndarray:
        """Distance from points (..., 2) to the polygon, 0 inside -> (...)."""
        pts = _as_points(points)
        return shapely.distance(self.geom, shapely.points(pts))

    def penetration(self, centres: ArrayLike, radius: float) -> np.ndarray:
        """How deep discs of ``radius`` centred at ``centres`` (..., 2) sink into the polygon
        [m], 0 where they do not touch it -> (...)."""
        pts = _as_points(centres)
        inside = self.contains(pts)
        d = shapely.distance(self.geom.exterior, shapely.points(pts))
        return np.where(inside, radius + d, np.maximum(radius - d, 0.0))

    def friction_cells(self, min_cells: int = MIN_FRICTION_CELLS) -> tuple[np.ndarray, np.ndarray]:
        """Floor-friction anchors: centroids of (grid cell ∩ polygon) pieces and area weights.

        Grid of spacing h = sqrt(area / k) from the bounding-box min corner, k = min_cells,
        min_cells + 1, ... until >= min_cells pieces have weight > 1e-6. Pieces at or below
        that weight are merged into the nearest kept piece (area and first moment conserved),
        so sum(weights * anchors) stays at the centroid (0, 0) to rounding.
        """
        if int(min_cells) != min_cells or min_cells < 1:
            raise ValueError(f"min_cells must be a positive integer, got {min_cells!r}")
        lo, hi = self.vertices.min(axis=0), self.vertices.max(axis=0)
        k = int(min_cells)
        while True:
            h = np.sqrt(self.area / k)
            nx, ny = np.ceil((hi - lo) / h - 1e-9).astype(int)
            gx, gy = np.meshgrid(lo[0] + h * np.arange(nx), lo[1] + h * np.arange(ny))
            boxes = shapely.box(gx.ravel(), gy.ravel(), gx.ravel() + h, gy.ravel() + h)
            parts = shapely.get_parts(shapely.intersection(boxes, self.geom))
            areas = shapely.area(parts)
            parts, areas = parts[areas > 0], areas[areas > 0]
            big = areas / self.area > 1e-6
            if big.sum() >= min_cells:
                break
            k += 1
        centres = shapely.get_coordinates(shapely.centroid(parts))
        moments = areas[:, None] * centres
        kept_a, kept_m = areas[big].copy(), moments[big].copy()
        if (~big).any():
            near = np.linalg.norm(centres[~big][:, None] - centres[big], axis=-1).argmin(axis=1)
            np.add.at(kept_a, near, areas[~big])
            np.add.at(kept_m, near, moments[~big])
        return kept_m / kept_a[:, None], kept_a / kept_a.sum()


# --- Named shapes -------------------------------------------------------------------------
_H = 0.8 * np.sqrt(3.0) / 2.0
SHAPES: dict[str, np.ndarray] = {
    # the paper's 0.7 m box (paper IV)
    "box": np.array([(-0.35, -0.35), (0.35, -0.35), (0.35, 0.35), (-0.35, 0.35)]),
    # equilateral triangle, side 0.8 m, centroid at the origin
    "triangle": np.array([(-0.4, -_H / 3), (0.4, -_H / 3), (0.0, 2 * _H / 3)]),
    # concave Z pentomino: three 0.25 m wide bars, 0.75 m across (CCW)
    "z_shape": np.array(
        [
            (0, 0.5),
            (0.25, 0.5),
            (0.25, 0),
            (0.75, 0),
            (0.75, 0.25),
            (0.5, 0.25),
            (0.5, 0.75),
            (0, 0.75),
        ],
        dtype=float,
    ),
}
for _v in SHAPES.values():
    _v.flags.writeable = False


def make_shape(shape: str | ArrayLike) -> Polygon:
    """A named shape from SHAPES, or a Polygon from a vertex array."""
    if isinstance(shape, str):
        if shape not in SHAPES:
            raise ValueError(f"unknown shape {shape!r}; known shapes: {sorted(SHAPES)}")
        return Polygon.from_vertices(SHAPES[shape])
    return Polygon.from_vertices(shape)
