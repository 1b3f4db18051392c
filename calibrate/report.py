"""The ``calibrate`` report: identify a task's calibrated model and measure held-out errors.

:func:`calibration_report` returns the data (models, timings, error rows);
:func:`cmd_calibrate` prints it and, with ``--save``, stores the parameters and the residual
table. :func:`add_parser` is the thin argparse part (to move to the CLI floor).
"""

from __future__ import annotations

import argparse
import sys
import time
from typing import Any

import numpy as np

from calibrate.identify import TaskModels, error_summary, identify, residual_file, world_key
from calibrate.storage import save_params
from push_env.mechanics.geometry import Polygon, make_shape
from push_env.world import WorldParams

__all__ = ["PointModel", "add_parser", "cmd_calibrate"]


def cmd_calibrate(args: argparse.Namespace) -> int:
    """Identify the calibrated model of a task and report held-out one-push errors."""
    from pathlib import Path as FsPath

    import push_env
    from push_env.mechanics.models import make_model

    polygon = make_shape(args.shape)
    params = WorldParams()
    t0 = time.perf_counter()
    base, fitted, train, test = identify(
        polygon,
        params,
        n_fit=args.pushes,
        n_test=args.held_out,
        seed=args.seed,
        step_size=args.step_size,
    )
    t_fit = time.perf_counter() - t0
    tm = TaskModels(polygon, params, args.step_size, args.shape)
    tm._cache["parametric"] = fitted
    t0 = time.perf_counter()
    residual = calibrated = None
    if args.residual:
        residual = tm.build_residual()
        tm._cache["residual"] = residual
        calibrated = tm.calibrated
    t_res = time.perf_counter() - t0
    p = fitted.params
    print(
        f"calibrate {args.shape}: fitted on {len(train)} random world pushes ({t_fit:.1f} s), "
        + (
            f"residual from {np.isfinite(residual.touch).sum() * (len(residual.lengths) - 1)} "
            f"grid pushes ({t_res:.1f} s); "
            if residual is not None
            else "no residual; "
        )
        + f"{len(test)} held-out pushes (seed {args.seed + 10_000})"
    )
    print(
        f"  friction radius c {p.friction_radius:.4f} m (uniform footprint "
        f"{polygon.friction_radius:.4f}), contact mu {p.contact_friction:.3f}, "
        f"slide {1e3 * p.slide:.2f} mm, slide rotation {1e3 * p.slide_rotation:.2f} mm"
    )
    rows: list[tuple[str, dict[str, float]]] = []
    for name in ("paper", "limit_surface"):
        model = make_model(
            name, friction_radius=polygon.friction_radius, contact_friction=params.contact_friction
        )
        rows.append((f"{name} (point contact)", error_summary(PointModel(model, polygon), test)))
    rows.append(("disc, uncalibrated", error_summary(base, test)))
    rows.append(("disc, fitted (parametric)", error_summary(fitted, test)))
    if calibrated is not None:
        rows.append(("calibrated (+ residual)", error_summary(calibrated, test)))
    print(
        f"  {'held-out one-push error':<28} {'pos mean':>9} {'pos p90':>8} "
        f"{'ang mean':>9} {'ang p90':>8}"
    )
    for name, e in rows:
        print(
            f"  {name:<28} {e['pos_mean_mm']:>6.2f} mm {e['pos_p90_mm']:>5.2f} mm "
            f"{e['ang_mean_deg']:>5.2f} deg {e['ang_p90_deg']:>4.2f} deg"
        )
    if args.save:
        folder = FsPath(push_env.__file__).parent / "data"
        folder.mkdir(exist_ok=True)
        best = fitted if calibrated is None else calibrated
        summary = {k: round(v, 4) for k, v in error_summary(best, test).items()}
        key = world_key(args.shape, params)
        save_params(key, p, str(folder / "calibration.json"), {"held_out": summary})
        print(f"  saved {folder / 'calibration.json'}")
        if residual is not None:
            name = residual_file(args.shape, tm.residual_digest)
            for old in folder.glob(f"residual_{args.shape}_*.npz"):
                old.unlink()
            residual.save(str(folder / name), dtype=np.float16, key=key)
            print(f"  saved {folder / name}")
    return 0


class PointModel:
    """A point-contact model of :mod:`push_env.mechanics.models` seen through the disc models'
    interface (for the error report): the planned contact is the contact, its edge gives the
    normal."""

    def __init__(self, model: Any, polygon: Polygon) -> None:
        self.model = model
        self.polygon = polygon

    def displacement(self, cx: Any, cy: Any, dx: Any, dy: Any, length: Any) -> np.ndarray:
        """(N, 3) pose changes of pushes along lines (c, d) stroking ``length`` [m]."""
        c = np.stack([cx, cy], axis=1)
        d = np.stack([dx, dy], axis=1)
        a, b = self.polygon.edge_starts, self.polygon.edge_ends
        e = b - a
        t = np.clip(((c[:, None] - a) * e).sum(-1) / (e * e).sum(-1), 0, 1)
        gap = np.linalg.norm(c[:, None] - (a + t[..., None] * e), axis=-1)
        normal = -self.polygon.edge_outward_normals[np.argmin(gap, axis=1)]
        return np.atleast_2d(
            self.model.predict(np.zeros(3), c, d, np.asarray(length), normal=normal)
        )


def add_parser(subparsers: Any) -> None:
    """The ``calibrate`` sub-command."""
    p = subparsers.add_parser(
        "calibrate",
        help="identify the calibrated push model from world pushes; held-out errors",
    )
    p.add_argument("--shape", default="box", choices=["box", "triangle", "z_shape"])
    p.add_argument("--pushes", type=int, default=400, help="pushes to fit on (400)")
    p.add_argument("--held-out", type=int, default=200, help="held-out pushes (200)")
    p.add_argument("--step-size", type=float, default=0.18, help="push length [m] (0.18)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--no-residual",
        dest="residual",
        action="store_false",
        help="skip the residual table (its ~20k grid pushes); report the fitted model only",
    )
    p.add_argument(
        "--save",
        action="store_true",
        help="store the fitted parameters and the residual table in push_env/data",
    )
    p.set_defaults(func=cmd_calibrate)


if __name__ == "__main__":  # pragma: no cover
    from sensorless_push.cli import main

    sys.exit(main(["calibrate", *sys.argv[1:]]))
