"""Optional compiled kernels (numba) of the model world's hot loops, bit for bit numpy's.

A model-world step runs many small numpy calls on a few hundred rows, and numpy's per-call
cost is most of it: the disc model's ``substeps`` sequential steps (:func:`after_touch`, the
table's fallback), a pusher line's first touch and start overlap (:func:`stroke_overlap`), the
table lookup (:func:`table_lookup`, :mod:`._table_kernel`) and the projection on the path
(:func:`project`, :mod:`._path_kernel`). Each kernel runs the numpy path's arithmetic one row
at a time: every operation in numpy's order, numpy's rules for ``clip`` (``max`` then
``min``), ``argmin`` (the first of the smallest) and ``sign``, no fast-math (so no fused
multiply-adds and no reassociation), and ``cos``/``sin``/``atan2``/``hypot``/``sqrt`` from the
C library numpy's float64 loops call. The last is checked on the machine: the kernels are
used only if they reproduce numpy's bits on a probe, else, or without numba (the ``fast``
extra), the numpy path runs (:func:`backend`).

:func:`use_backend` picks the path (``"numba"`` or ``"numpy"``), for tests and benchmarks.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np

__all__ = [
    "BACKENDS",
    "after_touch",
    "backend",
    "disc_displacement",
    "layers",
    "move",
    "observe",
    "paper_predict",
    "project",
    "push_lines",
    "stroke_overlap",
    "table_lookup",
    "use_backend",
]

BACKENDS = ("numba", "numpy")
_state: dict[str, Any] = {"want": "numba", "kernel": None, "checked": False}


def _compile() -> Callable[..., None] | None:
    """The compiled kernel, or None without numba or if it does not reproduce numpy's bits."""
    try:
        import numba
    except ImportError:
        return None

    @numba.njit(cache=True, fastmath=False, error_model="numpy", nogil=True)
    def probe(x: np.ndarray, out: np.ndarray) -> None:  # pragma: no cover - compiled
        for i in range(x.size):
            out[0, i] = math.cos(x[i])
            out[1, i] = math.sin(x[i])
            out[2, i] = math.sqrt(abs(x[i]))
            out[3, i] = math.atan2(x[i], 0.3)
            out[4, i] = math.hypot(x[i], 0.3)
            out[5, i] = math.atan2(math.sin(x[i]), math.cos(x[i]))

    x = np.concatenate(
        [s * np.random.default_rng(0).standard_normal(4096) for s in (1e-4, 0.03, 1.0, 10.0)]
    )
    out = np.empty((6, x.size))
    probe(x, out)
    ref = (np.cos(x), np.sin(x), np.sqrt(np.abs(x)), np.arctan2(x, 0.3), np.hypot(x, 0.3))
    ref += (np.angle(np.exp(1j * x)),)  # wrap_angle_atan2: numpy's complex exp, then angle
    if not all(np.array_equal(a, b) for a, b in zip(out, ref, strict=True)):
        return None
    jit = numba.njit(cache=True, fastmath=False, error_model="numpy", nogil=True)
    from push_env.mechanics.models import _line_kernel

    for name in ("_first_touch", "_overlaps", "_stroke_one"):  # the helpers, compiled first
        setattr(_line_kernel, name, jit(getattr(_line_kernel, name)))
    _state["stroke"] = jit(_line_kernel.stroke_rows)
    from push_env.mechanics.models._table_kernel import table_rows

    _state["table"] = jit(table_rows)
    from push_env.mechanics.models import _path_kernel

    _path_kernel._d2 = jit(_path_kernel._d2)  # type: ignore[assignment]
    _state["project"] = jit(_path_kernel.project_rows)
    from push_env.mechanics.models import _obs_kernel

    _obs_kernel._locate = jit(_obs_kernel._locate)  # type: ignore[assignment]
    _state["observe"] = jit(_obs_kernel.observe_rows)
    from push_env.mechanics.models import _paper_kernel

    _paper_kernel._wrap = jit(_paper_kernel._wrap)  # type: ignore[assignment]
    _state["paper"] = jit(_paper_kernel.paper_rows)
    _state["layers"] = jit(_paper_kernel.layer_rows)
    from push_env.mechanics.models._push_kernel import move_rows, push_rows

    _state["push"] = jit(push_rows)
    _state["move"] = jit(move_rows)
    from push_env.mechanics.models import _disc_kernel

    _disc_kernel._after_touch_one = jit(_disc_kernel._after_touch_one)  # type: ignore[assignment]
    _state["disc"] = jit(_disc_kernel.disc_rows)
    return jit(_disc_kernel.after_touch_rows)


def backend() -> str:
    """The backend in use: ``"numba"`` when wanted, installed and bit-exact here, else
    ``"numpy"``."""
    if _state["want"] == "numpy":
        return "numpy"
    if not _state["checked"]:
        _state["kernel"] = _compile()
        _state["checked"] = True
    return "numpy" if _state["kernel"] is None else "numba"


@contextmanager
def use_backend(name: str) -> Iterator[str]:
    """Run the block with backend ``name`` wanted (one of :data:`BACKENDS`); yields the one
    in use (``"numpy"`` if numba is missing or not bit-exact on this machine)."""
    if name not in BACKENDS:
        raise ValueError(f"backend must be one of {BACKENDS}, got {name!r}")
    before = _state["want"]
    _state["want"] = name
    try:
        yield backend()
    finally:
        _state["want"] = before


def after_touch(
    ux: np.ndarray,
    uy: np.ndarray,
    dx: np.ndarray,
    dy: np.ndarray,
    stroke: np.ndarray,
    edges: np.ndarray,
    radius: float,
    substeps: int,
    params: tuple[float, float, float, float],
) -> np.ndarray:
    """The disc model's displacements (N, 3) by the compiled kernel (:func:`backend` must be
    ``"numba"``). ``edges`` (7, E): start x, y, unit direction x, y, length, outward normal
    x, y; ``params``: c^2, mu, slide, slide_rotation."""
    n = len(ux)
    out = np.empty((n, 3))
    c2, mu, slide, slide_rotation = params
    _state["kernel"](
        ux, uy, dx, dy, stroke, edges, radius, substeps, c2, mu, slide, slide_rotation, out
    )
    return out


def stroke_overlap(
    cx: np.ndarray,
    cy: np.ndarray,
    dx: np.ndarray,
    dy: np.ndarray,
    length: np.ndarray,
    edges: np.ndarray,
    radius: float,
    approach_gap: float,
    bound_radius: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``_LineModel._stroke_overlap`` by the compiled kernel (:func:`backend` must be
    ``"numba"``): first touch, stroke and start overlap of each line; ``edges`` (9, E) as
    ``Outline.edges`` and the edges' end y and end minus start x."""
    n = len(cx)
    t0, stroke, overlap = np.empty(n), np.empty(n), np.empty(n, dtype=np.bool_)
    _state["stroke"](
        cx, cy, dx, dy, length, edges, radius, approach_gap, bound_radius, t0, stroke, overlap
    )
    return t0, stroke, overlap


def table_lookup(
    model: Any,
    cx: np.ndarray,
    cy: np.ndarray,
    dx: np.ndarray,
    dy: np.ndarray,
    length: np.ndarray,
    layer: np.ndarray | None,
    lead: float,
    tolerance: float,
) -> tuple[np.ndarray, np.ndarray]:
    """``TabulatedModel.displacement``'s table part by the compiled kernel (:func:`backend`
    must be ``"numba"``): each line's displacement read from the table (N, 3), zero where
    the table does not serve it, and whether it does (N,). ``lead``, ``tolerance``: the
    table's ``NODE_LEAD`` and ``TOUCH_TOLERANCE`` [m]."""
    n = len(cx)
    rel, ok = np.zeros((n, 3)), np.empty(n, dtype=np.bool_)
    convex = bool(model.polygon.is_convex)
    exact = stroke = cx  # unread for a convex outline
    if not convex:
        exact, stroke = model._stroke(cx, cy, dx, dy, length)
    seg, offs, last = (np.ascontiguousarray(v[0]) for v in model._grid_full(1))
    layers = np.zeros(n, np.intp) if layer is None else np.ascontiguousarray(layer, np.intp)
    geometry = np.array(
        [
            model.max_angle,
            math.cos(model.max_angle) - 1e-12,
            model.pusher_radius,
            model.approach_gap,
            model.lengths[1],
            model.lengths[-1],
            lead,
            tolerance,
        ]
    )
    _state["table"](
        cx, cy, dx, dy, length, layers, model._outline.edges, seg, offs, last,
        model._counts, model._first, model._touch_flat, model._flat,
        model._flat.shape[0] // model.n_layers, model.touch.shape[1], len(model.lengths),
        geometry, convex, exact, stroke, rel, ok,
    )  # fmt: skip
    return rel, ok


def project(path_consts: tuple[np.ndarray, ...], points: np.ndarray) -> tuple[np.ndarray, ...]:
    """``Path.project``'s progress and lateral distance of points (N, 2) by the compiled
    kernel (:func:`backend` must be ``"numba"``); ``path_consts``: ``path_arrays(path)``."""
    p = np.asarray(points, dtype=float)
    px, py = np.ascontiguousarray(p[:, 0]), np.ascontiguousarray(p[:, 1])
    progress, lateral = np.empty(len(p)), np.empty(len(p))
    _state["project"](px, py, *path_consts, progress, lateral)
    return progress, lateral


def observe(
    consts: tuple[np.ndarray, ...],
    pose: np.ndarray,
    progress: np.ndarray,
    pushes: np.ndarray,
) -> np.ndarray:
    """``step_terms.observe``'s observations (N, 8 + 2K) float32 by the compiled kernel
    (:func:`backend` must be ``"numba"``); ``consts``: lookahead [m], ``path_points(path)``,
    (path length [m], max pushes) and the observation bounds as float64 arrays."""
    pose = np.ascontiguousarray(pose, dtype=float)
    progress = np.ascontiguousarray(progress, dtype=float)
    pushes = np.ascontiguousarray(pushes, dtype=float)
    out = np.empty((len(pose), len(consts[-1])), dtype=np.float32)
    _state["observe"](pose, progress, pushes, *consts, out)
    return out


def paper_predict(
    model: Any, pose: np.ndarray, contact: np.ndarray, direction: np.ndarray, length: np.ndarray
) -> np.ndarray:
    """``model.predict(pose, contact, direction, length)`` on (N, .) rows: by the compiled
    kernel for a one-piece :class:`~push_env.mechanics.models.paper.PaperModel` when
    :func:`backend` is ``"numba"``, else (and for inputs the model rejects) by the model."""
    from push_env.mechanics.models.paper import PaperModel

    if backend() == "numba" and type(model) is PaperModel and model.substeps == 1:
        rows = [np.ascontiguousarray(v, dtype=float) for v in (pose, contact, direction)]
        ln = np.ascontiguousarray(length, dtype=float)
        if rows[0].ndim == rows[1].ndim == rows[2].ndim == 2 and ln.shape == (len(rows[0]),):
            out = np.empty((len(ln), 3))
            if len(ln) and _state["paper"](*rows, ln, out):
                return out
    return model.predict(pose, contact, direction, length)


def layers(batch: Any, rows: np.ndarray) -> np.ndarray:
    """``ModelBatch._layers(rows)`` by the compiled kernel (:func:`backend` must be
    ``"numba"`` and the batch's physics drawn): each env's nearest layer."""
    rows = np.ascontiguousarray(rows, dtype=np.intp)
    has = batch.patches is not None
    patches = batch.patches if has else np.zeros((1, 1, 1))
    origin, side = batch._patch_grid if has else (np.zeros(2), 1.0)
    grid = np.array([origin[0], origin[1], side], dtype=float)
    out = np.empty(len(rows), dtype=np.intp)
    _state["layers"](
        rows, batch.com, batch.contact_mu, batch.floor_mu, batch.true, patches, has, grid,
        batch.coords, batch._inv_scale, out,
    )  # fmt: skip
    return out


def push_lines(
    consts: tuple[np.ndarray, ...],
    s: np.ndarray,
    belief: np.ndarray,
    true: np.ndarray,
    z: np.ndarray,
    noise: tuple[float, float],
) -> np.ndarray | None:
    """``ModelBatch.step``'s pusher lines (14, N) by the compiled kernel (see
    ``_push_kernel.push_rows``; ``consts``: ``polygon_arrays(polygon)``), or None where
    ``Polygon.point_at`` would raise (the caller's numpy path does)."""
    rows = [np.ascontiguousarray(v, dtype=float) for v in (s, belief, true, z)]
    out = np.empty((14, len(rows[0])))
    ok = _state["push"](*rows, np.array(noise, dtype=float), *consts, out)
    return out if ok else None


def disc_displacement(
    model: Any, cx: Any, cy: Any, dx: Any, dy: Any, length: Any
) -> np.ndarray | None:
    """``DiscPushModel.displacement`` (N, 3) by the compiled kernel (:func:`backend` must be
    ``"numba"``), or None for inputs it leaves to the numpy path (other shapes, a zero
    direction: that path broadcasts or raises)."""
    rows = [np.ascontiguousarray(v, dtype=float) for v in (cx, cy, dx, dy)]
    n = rows[0].shape
    ln = np.ascontiguousarray(length, dtype=float)
    if len(n) != 1 or any(v.shape != n for v in rows) or ln.shape not in ((), n):
        return None
    if ln.shape != n:
        ln = np.full(n, float(ln))
    p = model.params
    geometry = np.array([model.pusher_radius, model.approach_gap, model._bound_radius])
    params = np.array([p.friction_radius**2, p.contact_friction, p.slide, p.slide_rotation])
    out = np.empty((n[0], 3))
    ok = _state["disc"](*rows, ln, model._outline.edges, geometry, int(model.substeps), params, out)
    return out if ok else None


def move(
    batch: Any, rows: np.ndarray, rel: np.ndarray, z: np.ndarray, length: np.ndarray, std: Any
) -> None:
    """``ModelBatch.step``'s update of the true poses of ``rows`` by their displacements
    ``rel`` and model-error noise (``_push_kernel.move_rows``), in place, compiled
    (:func:`backend` must be ``"numba"``)."""
    rows = np.ascontiguousarray(rows, dtype=np.intp)
    rel = np.ascontiguousarray(rel, dtype=float)
    step = float(batch.config.step_size)
    length = np.ascontiguousarray(length, dtype=float)
    _state["move"](rows, rel, z, length, np.asarray(std, dtype=float), step, batch.true)
