"""Drawing only: top-down RGB frames (PIL), episode plots in the style of the paper's Fig. 7/8
(matplotlib) and a small live viewer. Inputs are world-frame arrays in metres, y up; nothing here
touches the physics. PIL and matplotlib are imported lazily, inside the functions that use them.
"""

from __future__ import annotations

import os
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:  # pragma: no cover
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

__all__ = ["COLOURS", "HumanViewer", "frame_bounds", "plot_episode", "render_frame"]

# RGB colours of the frames (and, scaled to [0, 1], of the plots).
COLOURS: dict[str, tuple[int, int, int]] = {
    "background": (255, 255, 255),
    "path": (150, 150, 150),
    "object": (70, 110, 170),
    "belief": (220, 60, 40),
    "pusher": (245, 170, 30),
    "pusher_edge": (90, 60, 0),
    "contact": (20, 20, 20),
    "com_trail": (30, 60, 110),
    "belief_trail": (220, 60, 40),
}
_PAD = 1.0  # [m] default margin round the path's bounding box in frames


def _import_pil() -> tuple[Any, Any]:
    try:
        from PIL import Image, ImageDraw
    except ImportError as err:  # pragma: no cover - depends on the installation
        raise ImportError(
            "render_frame needs Pillow: pip install pillow (it is a core dependency of "
            "sensorless-push; reinstall the package)"
        ) from err
    return Image, ImageDraw


def _import_matplotlib() -> Any:
    try:
        import matplotlib
    except ImportError as err:  # pragma: no cover - depends on the installation
        raise ImportError(
            "plotting needs matplotlib: pip install matplotlib (it is a core dependency of "
            "sensorless-push; reinstall the package)"
        ) from err
    return matplotlib


def _points(a: ArrayLike | None, name: str) -> np.ndarray | None:
    if a is None:
        return None
    arr = np.asarray(a, dtype=float)
    if arr.size == 0:
        return None
    arr = arr.reshape(-1, arr.shape[-1])
    if arr.shape[1] < 2:
        raise ValueError(f"{name} must be (N, 2) points, got shape {np.shape(a)}")
    return arr[:, :2]


def frame_bounds(
    path: ArrayLike, pad: float = _PAD, size: tuple[int, int] = (600, 600)
) -> tuple[float, float, float, float]:
    """Default frame bounds ``(xmin, xmax, ymin, ymax)``: the path's bounding box padded by ``pad``
    and widened to the aspect of ``size = (W, H)``, so one metre is as many pixels in x as in y.
    Compute it once per episode and pass it to every ``render_frame`` call for a fixed view.
    """
    pts = _points(path, "path")
    if pts is None:
        raise ValueError("path is empty")
    xmin, ymin = pts.min(axis=0) - pad
    xmax, ymax = pts.max(axis=0) + pad
    w, h = size
    cx, cy = (xmin + xmax) / 2, (ymin + ymax) / 2
    half_w = max((xmax - xmin) / 2, (ymax - ymin) / 2 * w / h)
    half_h = half_w * h / w
    return (float(cx - half_w), float(cx + half_w), float(cy - half_h), float(cy + half_h))


def grow_bounds(
    bounds: tuple[float, float, float, float],
    points: ArrayLike,
    margin: float,
    size: tuple[int, int],
) -> tuple[float, float, float, float]:
    """``bounds`` grown (never shrunk) so that every point lies at least ``margin`` inside, at
    the aspect of ``size``: the object and the pusher stay in view when they leave the path's
    neighbourhood, and the view does not change while they stay in it."""
    pts = _points(points, "points")
    if pts is None:
        return bounds
    xmin, xmax, ymin, ymax = bounds
    lo = np.minimum(pts.min(axis=0) - margin, (xmin, ymin))
    hi = np.maximum(pts.max(axis=0) + margin, (xmax, ymax))
    if np.all(lo == (xmin, ymin)) and np.all(hi == (xmax, ymax)):
        return bounds
    return frame_bounds(np.array([lo, hi]), 0.0, size)


def render_frame(
    *,
    object_outline: ArrayLike,
    belief_outline: ArrayLike | None,
    pusher: ArrayLike | None,
    pusher_radius: float,
    path: ArrayLike,
    contacts: ArrayLike | None = None,
    com_trail: ArrayLike | None = None,
    belief_trail: ArrayLike | None = None,
    size: tuple[int, int] = (600, 600),
    bounds: tuple[float, float, float, float] | None = None,
) -> np.ndarray:
    """Top-down ``uint8 (H, W, 3)`` frame, ``size = (W, H)``.

    Draw order (later on top): desired path (thin line), CoM trails, true object (filled),
    believed outline (unfilled), contact points (dots), pusher disc (``pusher = [x, y]`` or
    ``[x, y, theta]``, which adds a heading tick).
    ``bounds = (xmin, xmax, ymin, ymax)`` in metres, y up; the scale is equal in x and y (the
    bounds are centred in the frame if their aspect differs). Default: ``frame_bounds(path)``.
    Timing: about 0.6 ms per 600 x 600 frame with a 200-point path, 21 contacts and both trails
    (mean of 500 calls on the 2-core dev machine, idle; about 2 ms under load).
    """
    Image, ImageDraw = _import_pil()
    w, h = int(size[0]), int(size[1])
    if w <= 0 or h <= 0:
        raise ValueError(f"size must be positive, got {size}")
    xmin, xmax, ymin, ymax = bounds if bounds is not None else frame_bounds(path, size=(w, h))
    if not (xmax > xmin and ymax > ymin):
        raise ValueError(f"bounds must have xmax > xmin and ymax > ymin, got {bounds}")
    scale = min(w / (xmax - xmin), h / (ymax - ymin))  # [px/m]
    cx, cy = (xmin + xmax) / 2, (ymin + ymax) / 2

    def px(a: np.ndarray) -> list[tuple[float, float]]:
        u = (a[:, 0] - cx) * scale + w / 2
        v = h / 2 - (a[:, 1] - cy) * scale
        return list(zip(u.tolist(), v.tolist(), strict=True))

    img = Image.new("RGB", (w, h), COLOURS["background"])
    draw = ImageDraw.Draw(img)
    line_w = max(1, round(min(w, h) / 300))

    path_pts = _points(path, "path")
    if path_pts is not None and len(path_pts) > 1:
        draw.line(px(path_pts), fill=COLOURS["path"], width=line_w)
    for trail, colour in ((com_trail, "com_trail"), (belief_trail, "belief_trail")):
        pts = _points(trail, colour)
        if pts is not None and len(pts) > 1:
            draw.line(px(pts), fill=COLOURS[colour], width=line_w)

    obj = _points(object_outline, "object_outline")
    if obj is None or len(obj) < 3:
        raise ValueError("object_outline must have at least 3 vertices")
    draw.polygon(px(obj), fill=COLOURS["object"])
    belief = _points(belief_outline, "belief_outline")
    if belief is not None and len(belief) >= 3:
        ring = px(belief)
        draw.line([*ring, ring[0]], fill=COLOURS["belief"], width=line_w + 1, joint="curve")

    pts = _points(contacts, "contacts")
    if pts is not None:
        r = line_w + 1
        for u, v in px(pts):
            draw.ellipse((u - r, v - r, u + r, v + r), fill=COLOURS["contact"])

    if pusher is not None:
        ((u, v),) = px(np.asarray(pusher, dtype=float)[None, :2])
        r = pusher_radius * scale
        draw.ellipse(
            (u - r, v - r, u + r, v + r),
            fill=COLOURS["pusher"],
            outline=COLOURS["pusher_edge"],
            width=line_w,
        )
        if np.size(pusher) >= 3:  # heading tick
            th = float(np.asarray(pusher, dtype=float)[2])
            draw.line(
                (u, v, u + r * np.cos(th), v - r * np.sin(th)),
                fill=COLOURS["pusher_edge"],
                width=line_w,
            )
    return np.asarray(img, dtype=np.uint8)


def _rgb(name: str) -> tuple[float, float, float]:
    r, g, b = COLOURS[name]
    return (r / 255, g / 255, b / 255)


def plot_episode(
    *,
    path: ArrayLike,
    outlines: list[ArrayLike],
    true_com: ArrayLike,
    belief_com: ArrayLike | None,
    contacts: ArrayLike | None,
    title: str = "",
    out: str | os.PathLike | None = None,
    ax: Axes | None = None,
) -> Figure:
    """Episode figure in the style of the paper's Fig. 7/8.

    Desired path, the object's outline at every push (thin, light to dark along the episode),
    true CoM path (solid), believed CoM path (dashed), contact points (dots); equal aspect,
    metres on the axes, legend. Saves a PNG to ``out`` if given. Without ``ax`` a new figure is
    made without pyplot (no display, no global state); with ``ax`` it draws into that axes (for
    multi-panel figures) and returns ``ax.figure``.
    """
    matplotlib = _import_matplotlib()
    from matplotlib.collections import PolyCollection
    from matplotlib.figure import Figure

    if ax is None:
        fig = Figure(figsize=(7.0, 6.0), layout="constrained")
        ax = fig.add_subplot()
    else:
        fig = ax.figure

    path_pts = _points(path, "path")
    if path_pts is not None:
        ax.plot(*path_pts.T, color="0.25", lw=2.0, alpha=0.5, label="desired path", zorder=1)

    rings = [r for r in (_points(o, "outlines") for o in outlines) if r is not None]
    if rings:
        cmap = matplotlib.colormaps["Blues"]
        shades = cmap(np.linspace(0.35, 1.0, len(rings)))
        ax.add_collection(
            PolyCollection(
                rings,
                closed=True,
                facecolors="none",
                edgecolors=shades,
                linewidths=0.6,
                zorder=2,
                label=f"object at each push ({len(rings)})",
            )
        )

    com = _points(true_com, "true_com")
    if com is not None:
        ax.plot(*com.T, color=_rgb("com_trail"), lw=1.6, label="true CoM", zorder=4)
    bel = _points(belief_com, "belief_com")
    if bel is not None:
        ax.plot(*bel.T, color=_rgb("belief"), lw=1.4, ls="--", label="believed CoM", zorder=4)
    con = _points(contacts, "contacts")
    if con is not None:
        ax.scatter(
            *con.T, s=6, color=_rgb("contact"), label="contact points", zorder=5, linewidths=0
        )

    ax.set_aspect("equal", adjustable="box")
    ax.autoscale_view()
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(True, lw=0.4, alpha=0.4)
    if title:
        ax.set_title(title)
    # Below the axes: a long path leaves no free corner inside them.
    ax.legend(
        loc="upper center", bbox_to_anchor=(0.5, -0.17), ncol=3, fontsize="small", frameon=False
    )
    if out is not None:
        fig.savefig(os.fspath(out), dpi=150, bbox_inches="tight")
    return fig


class HumanViewer:
    """Live window for ``render_mode="human"``: ``show(frame)`` draws a frame, ``close()`` ends it.

    The matplotlib window opens lazily on the first ``show``. With a non-interactive backend
    (headless, e.g. Agg) nothing is displayed: the last frame is only kept in ``last_frame``.
    """

    def __init__(self, title: str = "sensorless-push", fps: float = 30.0) -> None:
        self.title = title
        self.pause = 1.0 / fps if fps > 0 else 1e-3  # [s] GUI event time per frame
        self.last_frame: np.ndarray | None = None
        self._plt: Any = None
        self._fig: Any = None
        self._image: Any = None
        self._headless: bool | None = None

    def _open(self) -> None:
        _import_matplotlib()
        import matplotlib.pyplot as plt

        try:  # matplotlib >= 3.9
            from matplotlib.backends import BackendFilter, backend_registry

            non_interactive = backend_registry.list_builtin(BackendFilter.NON_INTERACTIVE)
        except ImportError:  # pragma: no cover - older matplotlib
            from matplotlib.rcsetup import non_interactive_bk as non_interactive
        self._headless = plt.get_backend().lower() in non_interactive
        if self._headless:
            return
        self._plt = plt
        self._fig, ax = plt.subplots(num=self.title)
        ax.set_axis_off()
        self._fig.tight_layout(pad=0)
        plt.ion()

    def show(self, frame: ArrayLike) -> None:
        """Display one ``uint8 (H, W, 3)`` frame."""
        self.last_frame = np.asarray(frame)
        if self._headless is None:
            self._open()
        if self._headless:
            return
        if self._image is None or self._image.get_array().shape != self.last_frame.shape:
            self._fig.axes[0].clear()
            self._fig.axes[0].set_axis_off()
            self._image = self._fig.axes[0].imshow(self.last_frame)
        else:
            self._image.set_data(self.last_frame)
        self._fig.canvas.draw_idle()
        self._plt.pause(self.pause)

    def close(self) -> None:
        """Close the window, if one was opened; safe to call twice."""
        if self._fig is not None and self._plt is not None:
            self._plt.close(self._fig)
        self._fig = self._image = None
        self._headless = None
