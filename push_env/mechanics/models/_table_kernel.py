"""The table lookup of :class:`push_env.mechanics.models.table.TabulatedModel`, row by row for
numba (compiled by :mod:`._kernels`, which documents the bit-for-bit rules): the same
arithmetic in the order of ``TabulatedModel._locate`` and ``displacement``'s table part."""

from __future__ import annotations

import math

import numpy as np

__all__ = ["table_rows"]


def table_rows(
    cx: np.ndarray,
    cy: np.ndarray,
    dx: np.ndarray,
    dy: np.ndarray,
    length: np.ndarray,
    layer: np.ndarray,
    edges: np.ndarray,
    seg: np.ndarray,
    offs: np.ndarray,
    last: np.ndarray,
    counts: np.ndarray,
    first: np.ndarray,
    touch: np.ndarray,
    flat: np.ndarray,
    layer_size: int,
    na: int,
    nl: int,
    geometry: np.ndarray,
    convex: bool,
    exact: np.ndarray,
    stroke_exact: np.ndarray,
    rel: np.ndarray,
    ok: np.ndarray,
) -> None:  # pragma: no cover - compiled (the numpy twin is TabulatedModel.displacement)
    """Each line's table displacement into ``rel`` (N, 3, zero where unserved) and whether
    the table serves it into ``ok``. ``geometry``: max angle [rad], its cosine less 1e-12,
    pusher radius, approach gap, first and last stroke node, node lead and touch tolerance
    [m]; ``exact``, ``stroke_exact``: the line's first touch and stroke (concave only)."""
    max_angle, cmax, rad, gap = geometry[0], geometry[1], geometry[2], geometry[3]
    dl, l_last, lead0, tol = geometry[4], geometry[5], geometry[6], geometry[7]
    two_ma = 2 * max_angle
    span = float(na - 1)
    pa_hi = na - 1 - 1e-9
    li_hi = nl - 1 - 1e-9
    t_start = -(rad + gap)
    concave_min = -(rad + gap) - lead0
    for i in range(cx.size):
        x, y, ux, uy = cx[i], cy[i], dx[i], dy[i]
        # _locate: the first extended edge the line enters within the table's angles
        best = 0
        tk = np.inf
        fk = sk = ck = 0.0
        for j in range(edges.shape[1]):
            a0, a1, u0, u1, ln = edges[0, j], edges[1, j], edges[2, j], edges[3, j], edges[4, j]
            o0, o1 = edges[5, j], edges[6, j]
            rx = x - a0
            ry = y - a1
            md = ux * o0 + uy * o1
            cos_psi = -md
            sin_psi = -(uy * o0 - ux * o1)
            good = cos_psi > cmax
            t = -(rx * o0 + ry * o1)
            t = t / (md if good else -1.0)
            f = (rx + t * ux) * u0 + (ry + t * uy) * u1
            f = f / ln
            f = f * seg[j]
            f = f + offs[j]
            good = good and f >= 0.0 and f <= last[j]
            if not convex:  # the first crossing ahead of the disc's start
                lead = rad / (cos_psi if cos_psi >= 1e-3 else 1e-3) + lead0
                good = good and t - lead >= concave_min
            if not good:
                t = np.inf
            if t < tk or j == 0:
                best, tk, fk, sk, ck = j, t, f, sin_psi, cos_psi
        served = math.isfinite(tk)
        i0 = j0 = 0
        w00 = w01 = w10 = w11 = 0.0
        if served:
            e = best
            f = fk
            cap = (counts[e] - 1) - 1e-9
            f = f if f <= cap else cap
            i0 = int(math.floor(f))
            wf = f - i0
            i0 += first[e]
            psi = math.atan2(sk, ck)
            pa = (psi + max_angle) / two_ma * span
            pa = pa if pa > 0.0 else 0.0
            pa = pa if pa < pa_hi else pa_hi
            j0 = int(math.floor(pa))
            wp = pa - j0
            w00 = (1 - wf) * (1 - wp)
            w01 = (1 - wf) * wp
            w10 = wf * (1 - wp)
            w11 = wf * wp
            cell = i0 * na + j0
            tau = 0.0
            finite = True
            for c in range(4):
                wgt = w00 if c == 0 else w01 if c == 1 else w10 if c == 2 else w11
                node = touch[cell + ((c // 2) * na + c % 2)]
                if wgt > 0:
                    if math.isfinite(node):
                        tau = tau + wgt * node
                    else:
                        finite = False
            served = finite
            t0 = tk + tau if served else np.inf
        else:
            t0 = np.inf
        ln_i = length[i]
        if convex:
            s = t_start + gap + ln_i - t0 if t0 < t_start else ln_i
            s = s if s >= 0.0 else 0.0
        else:
            s = stroke_exact[i]
            served = served and abs(t0 - exact[i]) < tol
        served = served and s <= l_last
        ok[i] = served
        if not served:
            continue
        li = s / dl
        li = li if li <= li_hi else li_hi
        k0 = int(math.floor(li))
        wl = li - k0
        base = (i0 * na + j0) * nl + k0 + layer[i] * layer_size
        r0 = r1 = r2 = 0.0
        for c in range(4):
            wgt = w00 if c == 0 else w01 if c == 1 else w10 if c == 2 else w11
            idx = base + ((c // 2) * na + c % 2) * nl
            lo = wgt * (1 - wl)
            hi = wgt * wl
            r0 = r0 + lo * flat[idx, 0]
            r1 = r1 + lo * flat[idx, 1]
            r2 = r2 + lo * flat[idx, 2]
            r0 = r0 + hi * flat[idx + 1, 0]
            r1 = r1 + hi * flat[idx + 1, 1]
            r2 = r2 + hi * flat[idx + 1, 2]
        rel[i, 0] = r0
        rel[i, 1] = r1
        rel[i, 2] = r2
