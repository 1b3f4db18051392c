"""Fidelity of the pymunk world against the exact quasi-static reference.

Each case pushes a shape's bottom face (the edge with the lowest y, the object at the origin)
along +y, ``offset`` to the right of the centroid, for ``stroke`` past first contact, with
contact friction ``mu_c`` and the default floor. The reference is
`push_env.mechanics.quasistatic.quasistatic_push` (uniform pressure, Coulomb at every cell of
a 200 x 200 grid, no slide after the push: one integration of the longest stroke gives every
shorter one). Each world is a `PushWorld` pushed from the env's start point (contact minus
the normal times ``pusher_radius + approach_gap``) and simulated to rest.

    python benchmarks/fidelity.py [--out FILE] [--markdown FILE] [--quick] [--worlds ...]
    python benchmarks/fidelity.py --render docs/physics/fidelity.json --markdown FILE

``--worlds`` names ``MODEL@SPEED``; models: ``pymunk`` (the world as shipped), ``coulomb`` and
``joints`` (its two ``floor_model`` values: the Coulomb floor, the default, and the joint grid
before it).
The default compares the two floors at quasi-static speed, and the world
at its own pushing speed. Prints Markdown tables (per-case and worst-case summaries), writes
everything as JSON with ``--out`` and the tables with ``--markdown``; ``--render`` rebuilds the
tables from a JSON file without running anything (the committed ``docs/physics/`` pair is
checked by tests/test_fidelity.py).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from push_env.mechanics.quasistatic import quasistatic_push
from push_env.world import PushWorld
from push_env.world_params import WorldParams, floor_params

try:
    from push_env.mechanics.geometry import Polygon, make_shape
except ImportError:  # before the move into push_env/mechanics
    from push_env.geometry import Polygon, make_shape

SHAPES = ("box", "triangle", "z_shape")
OFFSETS = (0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3)  # [m] contact right of the centroid
CONTACT_FRICTIONS = (0.2, 0.35, 0.8)  # [-] a range around the paper's 0.35
STROKES = (0.1, 0.2, 0.3, 0.4)  # [m] push length past first contact
QUICK = {"offsets": (0.05, 0.2), "mu_c": (0.35,), "strokes": (0.18,)}
SPEEDS = {"0.02": 0.02, "0.2": 0.2}  # [m/s] quasi-static speed and the world's default
ROT_FLOOR = 1.0  # [deg] below this reference rotation only the absolute error is meaningful
LAT_FLOOR = 5e-3  # [m] the same for the lateral displacement

WorldFactory = Callable[[Polygon, WorldParams], object]


def _models() -> dict[str, WorldFactory]:
    models: dict[str, WorldFactory] = {
        "pymunk": lambda poly, params: PushWorld(poly, params),  # the world as shipped
        "coulomb": lambda poly, params: PushWorld(poly, floor_params(params, "coulomb")),
        "joints": lambda poly, params: PushWorld(poly, floor_params(params, "joints")),
    }
    return models


def face_start(poly: Polygon, offset: float, gap: float, radius: float) -> tuple:
    """Contact point on the bottom face at ``offset``, push direction +y, pusher start."""
    v = poly.vertices
    y0 = float(v[:, 1].min())
    contact = np.array([offset, y0])
    direction = np.array([0.0, 1.0])
    return contact, direction, contact - direction * (radius + gap)


def _motion(pose: np.ndarray) -> dict[str, float]:
    return {
        "rotation_deg": math.degrees(float(pose[2])),
        "lateral": float(pose[0]),
        "forward": float(pose[1]),
    }


def face_push(poly: Polygon, offset: float, mu_c: float, stroke: float, **cells_or_grid):
    """The quasi-static push of a case (``face_start``, the default world's floor and disc),
    on ``grid=`` cells across or on given ``cells=``."""
    params = WorldParams()
    _, d, start = face_start(poly, offset, params.approach_gap, params.pusher_radius)
    return quasistatic_push(
        poly.vertices,
        np.zeros(3),
        start,
        d,
        stroke,
        floor_friction=params.floor_friction,
        contact_friction=mu_c,
        pusher_radius=params.pusher_radius,
        **cells_or_grid,
    )


def reference_cases(shapes, offsets, mu_cs, strokes, grid: int) -> list[dict]:
    rows = []
    for name in shapes:
        poly = make_shape(name)
        for mu_c in mu_cs:
            for off in offsets:
                t0 = time.perf_counter()
                ref = face_push(poly, off, mu_c, max(strokes), grid=grid)
                wall = time.perf_counter() - t0
                for stroke in strokes:
                    rows.append(
                        {
                            "shape": name,
                            "offset": off,
                            "mu_c": mu_c,
                            "stroke": stroke,
                            "reference": _motion(ref.pose_at(stroke)),
                            "reference_slid": bool(
                                np.any(ref.modes[1:][ref.travel[1:] <= stroke + 1e-12] == 2)
                            ),
                            "reference_s": wall,
                        }
                    )
    return rows


def world_case(factory: WorldFactory, row: dict, speed: float) -> dict:
    poly = make_shape(row["shape"])
    params = WorldParams(contact_friction=row["mu_c"], push_speed=speed)
    world = factory(poly, params)
    world.set_pose(np.zeros(3))
    _, d, start = face_start(poly, row["offset"], params.approach_gap, params.pusher_radius)
    res = world.push(start, d, row["stroke"])
    return _motion(res.pose_after)


def errors(ref: dict, sim: dict) -> dict[str, float]:
    """Relative rotation and lateral errors (None below the floors), absolute ones, forward."""
    out = {
        "rotation_abs_deg": sim["rotation_deg"] - ref["rotation_deg"],
        "lateral_abs": sim["lateral"] - ref["lateral"],
        "forward_abs": sim["forward"] - ref["forward"],
    }
    r, lat = ref["rotation_deg"], ref["lateral"]
    out["rotation_rel"] = out["rotation_abs_deg"] / r if abs(r) >= ROT_FLOOR else None
    out["lateral_rel"] = out["lateral_abs"] / lat if abs(lat) >= LAT_FLOOR else None
    return out


def summarize(rows: list[dict], world: str) -> dict[str, float]:
    """Worst and median errors of one world over the rows."""

    def stats(key: str) -> tuple[float, float]:
        vals = [abs(r["errors"][world][key]) for r in rows if r["errors"][world][key] is not None]
        return (max(vals), float(np.median(vals))) if vals else (math.nan, math.nan)

    out = {}
    for key in ("rotation_rel", "lateral_rel", "forward_abs", "rotation_abs_deg", "lateral_abs"):
        out[f"{key}_max"], out[f"{key}_median"] = stats(key)
    return out


def _pct(x: float | None) -> str:
    return "" if x is None else f"{100 * x:+.1f}"


def markdown(rows: list[dict], worlds: list[str], summary: dict) -> str:
    """The worst-case summary, then every case."""
    lines = [
        f"Worst (median) over the cases; relative errors where |rotation| >= {ROT_FLOOR} deg "
        f"and |lateral| >= {1e3 * LAT_FLOOR:.0f} mm:",
        "",
        "| world | rotation [%] | lateral [%] | forward [mm] | rotation [deg] | lateral [mm] |",
        "|---|---|---|---|---|---|",
    ]
    for w in worlds:
        s = summary[w]
        lines.append(
            f"| {w} | {100 * s['rotation_rel_max']:.1f} ({100 * s['rotation_rel_median']:.1f}) "
            f"| {100 * s['lateral_rel_max']:.1f} ({100 * s['lateral_rel_median']:.1f}) "
            f"| {1e3 * s['forward_abs_max']:.2f} ({1e3 * s['forward_abs_median']:.2f}) "
            f"| {s['rotation_abs_deg_max']:.2f} ({s['rotation_abs_deg_median']:.2f}) "
            f"| {1e3 * s['lateral_abs_max']:.1f} ({1e3 * s['lateral_abs_median']:.1f}) |"
        )
    head = "| shape | offset | mu_c | stroke | ref rot [deg] | ref lat [mm] | ref fwd [mm] | slid |"
    sep = "|---|---|---|---|---|---|---|---|"
    for w in worlds:
        head += f" {w} rot [deg] (%) | lat [mm] (%) | fwd err [mm] |"
        sep += "---|---|---|"
    lines += ["", "Every case:", "", head, sep]
    for r in rows:
        ref = r["reference"]
        line = (
            f"| {r['shape']} | {r['offset']:.2f} | {r['mu_c']:.2f} | {r['stroke']:.2f} "
            f"| {ref['rotation_deg']:.2f} | {1e3 * ref['lateral']:.1f} "
            f"| {1e3 * ref['forward']:.1f} "
            f"| {'yes' if r['reference_slid'] else 'no'} |"
        )
        for w in worlds:
            s, e = r["worlds"][w], r["errors"][w]
            line += (
                f" {s['rotation_deg']:.2f} ({_pct(e['rotation_rel'])}) "
                f"| {1e3 * s['lateral']:.1f} ({_pct(e['lateral_rel'])}) "
                f"| {1e3 * e['forward_abs']:+.1f} |"
            )
        lines.append(line)
    return "\n".join(lines)


def render(payload: dict) -> str:
    """The Markdown page of a results file written with ``--out``."""
    names = list(payload["summary"])
    return (
        "# Fidelity of the pymunk world (generated by benchmarks/fidelity.py; do not edit)\n\n"
        f"Reference: `push_env.mechanics.quasistatic` on a {payload['grid']} x "
        f"{payload['grid']} grid. Command: `{payload['command']}`\n\n"
        + markdown(payload["rows"], names, payload["summary"])
        + "\n"
    )


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, help="write the results as JSON here")
    ap.add_argument("--quick", action="store_true", help="a few cases only")
    ap.add_argument("--grid", type=int, default=200, help="reference grid (cells across)")
    ap.add_argument("--shapes", nargs="+", default=list(SHAPES))
    ap.add_argument("--worlds", nargs="+", default=["joints@0.02", "pymunk@0.02", "pymunk@0.2"])
    ap.add_argument("--markdown", type=Path, help="write the tables as Markdown here")
    ap.add_argument("--render", type=Path, help="only render the tables of this JSON file")
    args = ap.parse_args(argv)
    if args.render:
        text = render(json.loads(args.render.read_text()))
        if args.markdown:
            args.markdown.write_text(text)
        else:
            print(text)
        return
    models = _models()
    worlds = []
    for w in args.worlds:
        model, _, speed = w.partition("@")
        if model not in models or speed not in SPEEDS:
            ap.error(f"unknown world {w!r}: models {sorted(models)}, speeds {sorted(SPEEDS)}")
        worlds.append((w, models[model], SPEEDS[speed]))
    if args.quick:
        grid = (QUICK["offsets"], QUICK["mu_c"], QUICK["strokes"])
    else:
        grid = (OFFSETS, CONTACT_FRICTIONS, STROKES)
    t0 = time.perf_counter()
    rows = reference_cases(args.shapes, grid[0], grid[1], grid[2], args.grid)
    t_ref = time.perf_counter() - t0
    timing = {"reference_s": t_ref}
    for name, factory, speed in worlds:
        t0 = time.perf_counter()
        for r in rows:
            sim = world_case(factory, r, speed)
            r.setdefault("worlds", {})[name] = sim
            r.setdefault("errors", {})[name] = errors(r["reference"], sim)
        timing[f"{name}_s"] = time.perf_counter() - t0
    names = [w[0] for w in worlds]
    summary = {w: summarize(rows, w) for w in names}
    print(markdown(rows, names, summary))
    print(f"\ntiming [s]: {json.dumps({k: round(v, 1) for k, v in timing.items()})}")
    given = argv if argv is not None else sys.argv[1:]
    command = " ".join(["python benchmarks/fidelity.py", *given])
    payload = {
        "rows": rows,
        "summary": summary,
        "timing": timing,
        "grid": args.grid,
        "command": command,
    }
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        from experiments.provenance import provenance, stamp

        payload = stamp(payload, provenance(Path(__file__).resolve().parents[1]))
        args.out.write_text(json.dumps(payload, indent=1))
    if args.markdown:
        args.markdown.parent.mkdir(parents=True, exist_ok=True)
        args.markdown.write_text(render(payload))


if __name__ == "__main__":
    main()
