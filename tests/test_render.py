"""Tests of push_env.render: PIL frames, the episode plot and the headless viewer."""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest

from push_env.constants import PUSHER_RADIUS
from push_env.render import COLOURS, HumanViewer, frame_bounds, plot_episode, render_frame


@pytest.fixture(autouse=True)
def _agg_backend() -> None:
    matplotlib.use("Agg")  # no display in tests (HumanViewer would otherwise open a window)


BOX = np.array([[-0.35, -0.35], [0.35, -0.35], [0.35, 0.35], [-0.35, 0.35]])
PATH = np.stack([np.linspace(0.0, 4.0, 50), 0.5 * np.sin(np.linspace(0.0, np.pi, 50))], axis=1)


def _rot(theta: float) -> np.ndarray:
    c, s = np.cos(theta), np.sin(theta)
    return np.array([[c, -s], [s, c]])


def _outline(x: float, y: float, theta: float) -> np.ndarray:
    return BOX @ _rot(theta).T + [x, y]


def _frame(pose: tuple[float, float, float] = (1.0, 0.3, 0.2), **kw) -> np.ndarray:
    args = dict(
        object_outline=_outline(*pose),
        belief_outline=_outline(pose[0] + 0.05, pose[1], pose[2] + 0.1),
        pusher=[pose[0] - 0.6, pose[1], 0.0],
        pusher_radius=PUSHER_RADIUS,
        path=PATH,
        contacts=[[pose[0] - 0.35, pose[1]]],
        com_trail=[[0.0, 0.0], [0.5, 0.1], [pose[0], pose[1]]],
        belief_trail=[[0.0, 0.0], [0.5, 0.12], [pose[0] + 0.05, pose[1]]],
    )
    args.update(kw)
    return render_frame(**args)


def _pixel(bounds: tuple[float, float, float, float], size: tuple[int, int], x: float, y: float):
    """Pixel (row, col) of a world point, for bounds whose aspect matches size."""
    xmin, xmax, ymin, ymax = bounds
    w, h = size
    return int((ymax - y) / (ymax - ymin) * h), int((x - xmin) / (xmax - xmin) * w)


@pytest.mark.parametrize("size", [(600, 600), (320, 240)])
def test_frame_shape_dtype_and_object_colour(size: tuple[int, int]) -> None:
    bounds = frame_bounds(PATH, size=size)
    frame = _frame(size=size, bounds=bounds)
    assert frame.dtype == np.uint8
    assert frame.shape == (size[1], size[0], 3)
    row, col = _pixel(bounds, size, 1.0, 0.3)
    assert tuple(frame[row, col]) == COLOURS["object"]
    assert tuple(frame[0, 0]) == COLOURS["background"]
    # Default bounds are the same as frame_bounds(path).
    np.testing.assert_array_equal(_frame(size=size), frame)


def test_y_is_up() -> None:
    bounds = (-2.0, 2.0, -2.0, 2.0)
    high = _frame(pose=(0.0, 1.0, 0.0), bounds=bounds, pusher=None, belief_outline=None)
    row, col = _pixel(bounds, (600, 600), 0.0, 1.0)
    assert tuple(high[row, col]) == COLOURS["object"]
    assert row < 300  # world y = +1 is above the centre of the image
    low_row, _ = _pixel(bounds, (600, 600), 0.0, -1.0)
    assert tuple(high[low_row, col]) == COLOURS["background"]


def test_frames_differ_with_pose_and_repeat_exactly() -> None:
    # Timing (not asserted): one _frame() call takes about 0.6 ms on the 2-core dev machine.
    a = _frame((1.0, 0.3, 0.2))
    assert not np.array_equal(a, _frame((1.1, 0.3, 0.2)))
    assert not np.array_equal(a, _frame((1.0, 0.3, 0.5)))
    np.testing.assert_array_equal(a, _frame((1.0, 0.3, 0.2)))


def test_optional_layers_can_be_left_out() -> None:
    frame = render_frame(
        object_outline=BOX, belief_outline=None, pusher=None, pusher_radius=PUSHER_RADIUS, path=PATH
    )
    assert frame.shape == (600, 600, 3)
    assert not np.array_equal(frame, _frame())


def test_bad_bounds_raise() -> None:
    with pytest.raises(ValueError):
        _frame(bounds=(1.0, 0.0, 0.0, 1.0))


def test_plot_episode_writes_png(tmp_path) -> None:
    poses = [(x, 0.5 * np.sin(x * np.pi / 4), 0.1 * x) for x in np.linspace(0.0, 4.0, 12)]
    outlines = [_outline(*p) for p in poses]
    com = np.array([p[:2] for p in poses])
    out = tmp_path / "episode.png"
    fig = plot_episode(
        path=PATH,
        outlines=outlines,
        true_com=com,
        belief_com=com + 0.02,
        contacts=com - [0.35, 0.0],
        title="test",
        out=out,
    )
    assert out.stat().st_size > 1000
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    ax = fig.axes[0]
    assert ax.get_aspect() == 1.0
    assert ax.get_xlabel() == "x [m]"
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"desired path", "true CoM", "believed CoM", "contact points"} <= set(labels)


def test_plot_episode_draws_into_given_axes() -> None:
    from matplotlib.figure import Figure

    fig = Figure()
    axes = fig.subplots(1, 2)
    got = plot_episode(
        path=PATH, outlines=[BOX], true_com=[[0.0, 0.0]], belief_com=None, contacts=None, ax=axes[1]
    )
    assert got is fig
    assert len(axes[1].lines) >= 2 and not axes[0].lines


def test_human_viewer_headless_is_harmless() -> None:
    viewer = HumanViewer()
    frame = _frame()
    viewer.show(frame)
    viewer.show(frame)
    assert viewer.last_frame is frame
    viewer.close()
    viewer.close()
