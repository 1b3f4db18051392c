"""How well point cells integrate the floor's friction: the quadrature limit of issue 11.

The pymunk world's floor is a set of point cells (anchors and load shares); on the same cells
the exact quasi-static reference agrees with the world to ~0.1 % (benchmarks/
fidelity_prototype.py), so what is left of its error at quasi-static speed is the quadrature.
This study measures that part alone, fast: each layout's cells are handed to the reference
(``quasistatic_push(..., cells=...)``) and its pushes compared with the committed 200 x 200
reference of docs/physics/fidelity.json (issue 11's 252 pushes: box, triangle, Z; offsets
0-0.3 m; contact friction 0.2, 0.35, 0.8; strokes 0.1-0.4 m).

Layouts (every one spread to the footprint's mean distance, as the world does):

- ``grid``: ``Polygon.friction_cells(k)``, the square grid from the bounding box's corner that
  the world ships (k = 36; the triangle then has 45 cells);
- ``cvt``: a centroidal Voronoi tessellation of the footprint with exactly ``n`` cells (Lloyd's
  iterations on a 100 x 100 pressure grid from a farthest-point start): equal-ish areas, cells
  that follow slanted faces.

    python benchmarks/quadrature.py [--cells 16,25,36,49,64] [--out FILE] [--markdown FILE]
    python benchmarks/quadrature.py --render docs/physics/quadrature.json --markdown FILE

The pymunk world adds its own ~0.2 mm of forward motion (the slide and the contact slop), so a
layout needs about 0.8 mm here to meet issue 11's 1 mm there.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

from push_env.mechanics.floor_cells import spread_anchors
from push_env.mechanics.geometry import Polygon, make_shape
from push_env.mechanics.quasistatic import FrictionGrid, pressure_grid, quasistatic_push
from push_env.world_params import WorldParams

sys.path.insert(0, str(Path(__file__).parent))
from fidelity import CONTACT_FRICTIONS, OFFSETS, SHAPES, STROKES, errors, face_start  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "docs/physics/fidelity.json"
CVT_GRID = 100  # [-] the fine pressure grid the tessellation is computed on
CVT_ITERATIONS = 100  # [-] Lloyd iterations (the layouts stop moving well before)
LAYOUTS = ("grid", "cvt")


def cvt_cells(poly: Polygon, n: int) -> tuple[np.ndarray, np.ndarray]:
    """``n`` anchors and load shares of a centroidal Voronoi tessellation of ``poly``."""
    fine = pressure_grid(poly.vertices, grid=CVT_GRID)
    pts, load = fine.points, fine.weights
    first = int(np.argmin((pts**2).sum(1)))  # farthest-point start from the centroid
    idx, near = [first], ((pts - pts[first]) ** 2).sum(1)
    for _ in range(n - 1):
        idx.append(int(np.argmax(near)))
        near = np.minimum(near, ((pts - pts[idx[-1]]) ** 2).sum(1))
    anchors = pts[idx].copy()
    for _ in range(CVT_ITERATIONS + 1):
        label = ((pts[:, None, :] - anchors[None]) ** 2).sum(-1).argmin(1)
        mass = np.bincount(label, load, n)
        centre = np.stack([np.bincount(label, load * pts[:, k], n) for k in (0, 1)], 1)
        anchors = centre / mass[:, None]
    weights = mass / mass.sum()
    return anchors - weights @ anchors, weights


def layout_cells(poly: Polygon, layout: str, n: int) -> FrictionGrid:
    """The cells of ``layout`` with ``n`` (at least ``n`` for ``grid``), spread as the world's."""
    anchors, weights = poly.friction_cells(n) if layout == "grid" else cvt_cells(poly, n)
    return FrictionGrid(spread_anchors(anchors, weights, poly.friction_radius), weights)


def measure(rows: list[dict], shape: str, cells: FrictionGrid) -> dict[str, float]:
    """Worst relative rotation and lateral errors and absolute forward error on ``rows``."""
    poly, params = make_shape(shape), WorldParams()
    errs = []
    for mu_c in CONTACT_FRICTIONS:
        for off in OFFSETS:
            _, d, start = face_start(poly, off, params.approach_gap, params.pusher_radius)
            push = quasistatic_push(
                poly.vertices,
                np.zeros(3),
                start,
                d,
                max(STROKES),
                floor_friction=params.floor_friction,
                contact_friction=mu_c,
                pusher_radius=params.pusher_radius,
                cells=cells,
            )
            for r in rows:
                if (r["shape"], r["offset"], r["mu_c"]) == (shape, off, mu_c):
                    p = push.pose_at(r["stroke"])
                    sim = {"rotation_deg": math.degrees(p[2]), "lateral": p[0], "forward": p[1]}
                    errs.append(errors(r["reference"], sim))

    def worst(key: str) -> float:
        return max(abs(e[key]) for e in errs if e[key] is not None)

    return {
        "rotation_rel": worst("rotation_rel"),
        "lateral_rel": worst("lateral_rel"),
        "forward_abs": worst("forward_abs"),
    }


def render(payload: dict) -> str:
    """The Markdown page of a results file written with ``--out``."""
    lines = [
        "# Quadrature of the floor (generated by benchmarks/quadrature.py; do not edit)",
        "",
        f"Worst error of the quasi-static reference on each layout's cells against the "
        f"{payload['grid']} x {payload['grid']} reference, over issue 11's pushes "
        f"(docs/physics/fidelity.json). Command: `{payload['command']}`",
        "",
        "| layout | cells asked | shape | cells | rotation [%] | lateral [%] | forward [mm] |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in payload["rows"]:
        lines.append(
            f"| {r['layout']} | {r['asked']} | {r['shape']} | {r['cells']} "
            f"| {100 * r['rotation_rel']:.2f} | {100 * r['lateral_rel']:.2f} "
            f"| {1e3 * r['forward_abs']:.2f} |"
        )
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", default="16,25,36,49,64", help="comma list of cell counts")
    ap.add_argument("--layouts", default=",".join(LAYOUTS))
    ap.add_argument("--out", type=Path, help="write the results as JSON here")
    ap.add_argument("--markdown", type=Path, help="write the table as Markdown here")
    ap.add_argument("--render", type=Path, help="only render the table of this JSON file")
    args = ap.parse_args(argv)
    if args.render:
        text = render(json.loads(args.render.read_text()))
        args.markdown.write_text(text) if args.markdown else print(text, end="")
        return
    counts = [int(c) for c in args.cells.split(",")]
    layouts = args.layouts.split(",")
    if bad := sorted(set(layouts) - set(LAYOUTS)):
        ap.error(f"unknown layouts {bad}: choose from {LAYOUTS}")
    reference = json.loads(REFERENCE.read_text())
    out = []
    for layout in layouts:
        for n in counts:
            for shape in SHAPES:
                t0 = time.perf_counter()
                cells = layout_cells(make_shape(shape), layout, n)
                row = {"layout": layout, "asked": n, "shape": shape, "cells": len(cells.weights)}
                row.update(measure(reference["rows"], shape, cells))
                row["seconds"] = round(time.perf_counter() - t0, 1)
                out.append(row)
                print(json.dumps(row), flush=True)
    given = argv if argv is not None else sys.argv[1:]
    payload = {
        "rows": out,
        "grid": reference["grid"],
        "command": " ".join(["python benchmarks/quadrature.py", *given]),
    }
    if args.out:
        args.out.write_text(json.dumps(payload, indent=1) + "\n")
    if args.markdown:
        args.markdown.write_text(render(payload))


if __name__ == "__main__":
    main()
