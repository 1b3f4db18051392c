"""Input checks shared by every push model: validation, broadcasting over a batch of N pushes,
unit directions, and the write-back of body-frame results as world poses.

One definition for the paper model, the limit surface and the disc models (the disc
models once had a copy). A batch is a :class:`_Batch` of contiguous (N,) rows, or Python floats for
an unbatched pose or length (numpy's per-call cost dominates length-1 arrays).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from push_env.mechanics.frames import wrap_angle

_PI = math.pi

try:  # np.clip's ufunc, called without np.clip's per-call Python checks (the same results)
    clip = np._core.umath.clip  # numpy >= 2
except AttributeError:  # pragma: no cover - numpy 1.x
    clip = np.core.umath.clip
_MIN_NORM = 1e-12  # [-] direction / normal vectors shorter than this are rejected as zero


class _Batch:
    """Validated inputs: (n,) contiguous rows (or floats for an unbatched pose / length)."""

    __slots__ = ("px", "py", "th", "rx", "ry", "dx", "dy", "nx", "ny", "length", "n", "batched")

    def __init__(
        self,
        px: Any,
        py: Any,
        th: Any,
        rx: np.ndarray,
        ry: np.ndarray,
        dx: np.ndarray,
        dy: np.ndarray,
        nx: np.ndarray,
        ny: np.ndarray,
        length: Any,
        n: int,
        batched: bool,
    ) -> None:
        self.px, self.py, self.th = px, py, th
        self.rx, self.ry, self.dx, self.dy, self.nx, self.ny = rx, ry, dx, dy, nx, ny
        self.length, self.n, self.batched = length, n, batched


def check_substeps(value: Any) -> None:
    """The models' ``substeps``: a positive integer, else a ValueError naming it."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 1:
        raise ValueError(f"substeps must be a positive integer, got {value!r}")


def _vector_input(label: str, value: ArrayLike, width: int) -> np.ndarray:
    arr = np.asarray(value, dtype=float)
    if (arr.ndim == 1 or arr.ndim == 2) and arr.shape[-1] == width:
        return arr
    raise ValueError(f"{label} must have shape ({width},) or (N, {width}), got {arr.shape}")


def _normalize_rows(label: str, rows: np.ndarray) -> None:
    """Scale the (2, n) ``rows`` to unit vectors in place; zero vectors raise ValueError."""
    n2 = np.square(rows[0])
    n2 += np.square(rows[1])
    if n2.min() < _MIN_NORM * _MIN_NORM:
        raise ValueError(f"{label} must be a non-zero vector (norm >= {_MIN_NORM:g})")
    np.sqrt(n2, out=n2)
    np.divide(rows, n2, out=rows)


def _prepare(
    pose: ArrayLike,
    contact: ArrayLike,
    direction: ArrayLike,
    length: ArrayLike,
    normal: ArrayLike | None = None,
    normalize: bool = True,
) -> _Batch:
    """Validate, broadcast over N and normalize; one np.isfinite over all the batched inputs.

    ``normalize=False`` leaves direction (and normal) as given, not checked for zero (the disc
    models normalize in :func:`line_inputs`, whose rounding their pinned bits depend on).
    """
    p = _vector_input("pose", pose, 3)
    c = _vector_input("contact", contact, 2)
    d = _vector_input("direction", direction, 2)
    ln = np.asarray(length, dtype=float)
    if ln.ndim > 1:
        raise ValueError(f"length must be a scalar or have shape (N,), got {ln.shape}")
    named = [("contact", c), ("direction", d)]
    if normal is not None:
        named.append(("normal", _vector_input("normal", normal, 2)))
    named.append(("pose", p))
    named.append(("length", ln))

    sizes = [a.shape[0] for lab, a in named if a.ndim == (1 if lab == "length" else 2)]
    batched = bool(sizes)
    n = max(sizes) if batched else 1
    if any(m != n and m != 1 for m in sizes):
        shapes = ", ".join(f"{lab} {a.shape}" for lab, a in named)
        raise ValueError(f"inputs have mismatched batch sizes: {shapes}")

    # one (rows, n) buffer: contact, direction, [normal], [pose], [length]; then one isfinite
    pose_rows = p.ndim == 2
    len_rows = ln.ndim == 1
    width = 2 * len(named) - 4 + (3 if pose_rows else 0) + (1 if len_rows else 0)
    buf = np.empty((width, n))
    row = 0
    for lab, a in named:
        if lab == "length":
            if len_rows:
                buf[row] = a
                row += 1
        elif lab != "pose" or pose_rows:
            w = a.shape[-1]
            np.copyto(buf[row : row + w], a.T if a.ndim == 2 else a[:, None])
            row += w
    scalars = ([] if pose_rows else p.tolist()) + ([] if len_rows else [float(ln)])
    if not (np.isfinite(buf).all() and all(math.isfinite(v) for v in scalars)):
        bad = [lab for lab, a in named if not np.isfinite(a).all()]
        raise ValueError(f"non-finite value in {', '.join(bad)}")
    if len_rows:
        lval: Any = buf[-1]
        if lval.min() < 0.0:
            raise ValueError(f"length must be >= 0, got min {lval.min()}")
    else:
        lval = float(ln)
        if lval < 0.0:
            raise ValueError(f"length must be >= 0, got {lval}")
    if normalize:
        _normalize_rows("direction", buf[2:4])
    if normal is not None:
        if normalize:
            _normalize_rows("normal", buf[4:6])
        nx, ny = buf[4], buf[5]
    else:
        nx, ny = buf[2], buf[3]
    if pose_rows:
        k = 2 * len(named) - 4
        px, py, th = buf[k], buf[k + 1], buf[k + 2]
    else:
        px, py, th = float(p[0]), float(p[1]), float(p[2])
    return _Batch(px, py, th, buf[0], buf[1], buf[2], buf[3], nx, ny, lval, n, batched)


def _scalar_inputs(
    pose: ArrayLike,
    contact: ArrayLike,
    direction: ArrayLike,
    length: float,
    normal: ArrayLike | None,
) -> tuple[float, ...]:
    """Unpack and normalize one candidate as Python floats (scalar twin of _prepare)."""
    x, y, th = (float(v) for v in pose)
    rx, ry = (float(v) for v in contact)
    dx, dy = (float(v) for v in direction)
    ln = float(length)
    vals = (x, y, th, rx, ry, dx, dy, ln)
    if not all(math.isfinite(v) for v in vals):
        raise ValueError(f"non-finite input in {vals}")
    if ln < 0.0:
        raise ValueError(f"length must be >= 0, got {ln}")
    dn = math.sqrt(dx * dx + dy * dy)
    if not dn >= _MIN_NORM:
        raise ValueError("direction must be a non-zero vector")
    dx, dy = dx / dn, dy / dn
    if normal is None:
        nx, ny = dx, dy
    else:
        nx, ny = (float(v) for v in normal)
        nn = math.sqrt(nx * nx + ny * ny)
        if not nn >= _MIN_NORM:
            raise ValueError("normal must be a finite non-zero vector")
        nx, ny = nx / nn, ny / nn
    return x, y, th, rx, ry, dx, dy, nx, ny, ln


def _to_world(
    b: _Batch, bx: np.ndarray, by: np.ndarray, rot: np.ndarray, moving: np.ndarray | None
) -> np.ndarray:
    """Poses G + R(theta) (bx, by), theta + rot wrapped; rows not ``moving`` keep the input."""
    n = b.n
    out = np.empty((n, 3))
    tmp = np.empty(n)
    tmp2 = np.empty(n)
    if isinstance(b.th, float):
        c0: Any = math.cos(b.th)
        s0: Any = math.sin(b.th)
    else:
        c0, s0 = np.cos(b.th), np.sin(b.th)
    mul, add = np.multiply, np.add
    mul(bx, c0, tmp)
    mul(by, s0, tmp2)
    np.subtract(tmp, tmp2, tmp)
    add(tmp, b.px, out[:, 0])
    mul(bx, s0, tmp)
    mul(by, c0, tmp2)
    add(tmp, tmp2, tmp)
    add(tmp, b.py, out[:, 1])
    th = add(rot, b.th, tmp)
    if not (th.min() >= -_PI and th.max() < _PI):  # wrap_angle is identity on [-pi, pi)
        th = wrap_angle(th)
    out[:, 2] = th
    if moving is not None and not moving.all():
        still = np.flatnonzero(~moving)
        for col, value in enumerate((b.px, b.py, b.th)):
            v = value if isinstance(value, float) else value[still]
            out[still, col] = v if col < 2 else wrap_angle(v)
    return out if b.batched else out[0]


def _unchanged(b: _Batch) -> np.ndarray:
    """The input pose(s), theta wrapped: the result of a zero-length push."""
    out = np.empty((b.n, 3))
    out[:, 0] = b.px
    out[:, 1] = b.py
    out[:, 2] = wrap_angle(b.th)
    return out if b.batched else out[0]


def pose_rows(b: _Batch) -> np.ndarray:
    """The batch's poses as an (N, 3) array (a broadcast view for an unbatched pose)."""
    if isinstance(b.th, float):
        return np.broadcast_to(np.array([b.px, b.py, b.th]), (b.n, 3))
    return np.stack([b.px, b.py, b.th], axis=1)


def line_inputs(
    cx: ArrayLike, cy: ArrayLike, dx: ArrayLike, dy: ArrayLike, length: ArrayLike
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Pusher lines as flat float arrays, the direction normalized, the length broadcast."""
    cx, cy, dx, dy = (np.asarray(v, dtype=float).reshape(-1) for v in (cx, cy, dx, dy))
    length = np.asarray(length, dtype=float)
    if length.shape != cx.shape:  # (read as given when it has the lines' shape: no view)
        length = np.broadcast_to(length, cx.shape)
    dn = np.hypot(dx, dy)
    if (dn < _MIN_NORM).any():
        raise ValueError("direction must be a non-zero vector")
    return cx, cy, dx / dn, dy / dn, length
