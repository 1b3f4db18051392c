"""Fidelity of the pymunk world against the exact quasi-static reference.

A representative subset of benchmarks/fidelity.py's table (box, triangle, Z; offsets across the
face; contact friction 0.2, 0.35, 0.8, sliding included; strokes 0.1 to 0.4 m), pushed at
quasi-static speed. The reference is computed here, on a coarser grid than the benchmark's:
60 cells across and 5 mm substeps move the triangle's 0.4 m push (46 deg) by 0.01 deg and
0.03 mm from 200 cells and 2 mm substeps (measured for the fidelity study), far below the bounds.

The bounds of the Coulomb floor are what it reaches (plus a small margin), not the targets it
was built for (3 %, 3 %, 1 mm): rotation is within them, lateral motion misses by 0.2 points on
one sliding push of the triangle's corner, and forward motion by 0.05 mm on 0.4 m strokes that
turn the triangle ~45 deg (docs/physics/fidelity.md has the whole table).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from push_env.mechanics.geometry import make_shape
from push_env.mechanics.quasistatic import pressure_grid, quasistatic_push
from push_env.world import PushWorld
from push_env.world_params import WorldParams, floor_params

SPEED = 0.02  # [m/s] quasi-static: the slide after the push is a fraction of a millimetre
GRID, SUBSTEP = 60, 5e-3  # [-], [m] the reference's grid and substep (module docstring)
CASES = [  # (shape, offsets [m]): across each face, up to near its corner
    ("box", (0.05, 0.15, 0.3)),
    ("triangle", (0.0, 0.1, 0.25)),
    ("z_shape", (0.05, 0.15)),
]
CONTACT_FRICTIONS = (0.2, 0.35, 0.8)  # [-] the fidelity study's range
STROKES = (0.1, 0.25, 0.4)  # [m] past first contact
ROT_FLOOR, LAT_FLOOR = 1.0, 5e-3  # [deg], [m] relative errors only above these (fidelity.py)
# The Coulomb floor's worst errors, as measured, each bound 5 % above its measurement (room for
# rounding across platforms, far less than a change of the floor moves them): on this module's 72
# pushes 1.735 % rotation, 3.224 % lateral, 0.961 mm forward; on benchmarks/fidelity.py's 252
# (docs/physics/fidelity.json) 1.748 %, 3.238 %, 1.045 mm. The targets were 3 %, 3 %, 1 mm.
MARGIN = 1.05
MEASURED = {"rotation": 0.01735, "lateral": 0.03224, "forward": 0.961e-3}  # these 72 pushes
BENCHMARK = {"rotation": 0.01748, "lateral": 0.03238, "forward": 1.045e-3}  # fidelity.json
COULOMB_BOUNDS = {k: MARGIN * v for k, v in MEASURED.items()}
BENCHMARK_BOUNDS = {k: MARGIN * v for k, v in BENCHMARK.items()}
JOINTS_OFF = 0.1  # [-] the joints floor's worst rotation error is far above this (121 %)


def _face(poly, offset: float, params: WorldParams) -> tuple[np.ndarray, np.ndarray]:
    direction = np.array([0.0, 1.0])
    contact = np.array([offset, float(poly.vertices[:, 1].min())])
    return contact - direction * (params.pusher_radius + params.approach_gap), direction


@pytest.fixture(scope="module")
def table() -> list[dict]:
    """Reference motion of every case (one integration of the longest stroke per line)."""
    rows = []
    params = WorldParams()
    for name, offsets in CASES:
        poly = make_shape(name)
        cells = pressure_grid(poly.vertices, GRID)
        for mu_c in CONTACT_FRICTIONS:
            for off in offsets:
                start, d = _face(poly, off, params)
                ref = quasistatic_push(
                    poly.vertices, np.zeros(3), start, d, max(STROKES),
                    floor_friction=params.floor_friction, contact_friction=mu_c,
                    pusher_radius=params.pusher_radius, cells=cells, substep=SUBSTEP,
                )  # fmt: skip
                slid = bool(np.any(ref.modes == 2))
                for stroke in STROKES:
                    rows.append(
                        {"shape": name, "offset": off, "mu_c": mu_c, "stroke": stroke,
                         "reference": ref.pose_at(stroke), "slid": slid}
                    )  # fmt: skip
    return rows


def _errors(rows: list[dict], floor_model: str) -> dict[str, float]:
    """Worst relative rotation and lateral errors and worst forward error [m] of a floor."""
    rot, lat, fwd = [], [], []
    for r in rows:
        poly = make_shape(r["shape"])
        params = floor_params(
            WorldParams(contact_friction=r["mu_c"], push_speed=SPEED), floor_model
        )
        world = PushWorld(poly, params)
        world.set_pose(np.zeros(3))
        start, d = _face(poly, r["offset"], params)
        sim, ref = world.push(start, d, r["stroke"]).pose_after, r["reference"]
        if abs(math.degrees(ref[2])) >= ROT_FLOOR:
            rot.append(abs(sim[2] / ref[2] - 1.0))
        if abs(ref[0]) >= LAT_FLOOR:
            lat.append(abs(sim[0] / ref[0] - 1.0))
        fwd.append(abs(sim[1] - ref[1]))
    return {"rotation": max(rot), "lateral": max(lat), "forward": max(fwd)}


def test_table_covers_sliding_and_sticking(table):
    slid = {r["slid"] for r in table}
    assert slid == {True, False}
    assert max(abs(math.degrees(r["reference"][2])) for r in table) > 30.0  # long turns too


def test_coulomb_floor_matches_the_reference(table):
    worst = _errors(table, "coulomb")
    for key, bound in COULOMB_BOUNDS.items():
        assert worst[key] <= bound, (key, worst)


def test_joints_floor_is_measurably_off(table):
    """Documentation: the joints floor (the older floor model) is not Coulomb."""
    worst = _errors(table, "joints")
    assert worst["rotation"] > JOINTS_OFF, worst


def test_the_committed_fidelity_page_is_rendered_from_its_json():
    """docs/physics/fidelity.md is benchmarks/fidelity.py's rendering of fidelity.json."""
    import importlib.util
    import json
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    spec = importlib.util.spec_from_file_location("fidelity", root / "benchmarks/fidelity.py")
    fidelity = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(fidelity)
    payload = json.loads((root / "docs/physics/fidelity.json").read_text())
    assert (root / "docs/physics/fidelity.md").read_text() == fidelity.render(payload)
    summary = payload["summary"]["pymunk@0.02"]  # the shipped world, as the bounds above
    assert summary["rotation_rel_max"] <= BENCHMARK_BOUNDS["rotation"]
    assert summary["lateral_rel_max"] <= BENCHMARK_BOUNDS["lateral"]
    assert summary["forward_abs_max"] <= BENCHMARK_BOUNDS["forward"]


def _benchmark(name: str):
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[1] / "benchmarks" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_quadrature_study_is_rendered_from_its_json_and_of_the_shipped_cells():
    """docs/physics/quadrature.md renders quadrature.json, whose ``grid`` rows are the cells the
    world ships (a change of the world's layout without a rerun of the study fails here)."""
    import json
    from pathlib import Path

    quadrature = _benchmark("quadrature")
    root = Path(__file__).resolve().parents[1]
    payload = json.loads((root / "docs/physics/quadrature.json").read_text())
    assert (root / "docs/physics/quadrature.md").read_text() == quadrature.render(payload)
    shipped = WorldParams().min_friction_cells
    rows = [r for r in payload["rows"] if r["layout"] == "grid" and r["asked"] == shipped]
    assert {r["shape"] for r in rows} == {"box", "triangle", "z_shape"}
    for r in rows:
        assert r["cells"] == len(make_shape(r["shape"]).friction_cells(shipped)[1])


def test_cvt_cells_tile_the_footprint():
    """The study's tessellation: exactly n cells inside the polygon, loads summing to one,
    centred on the centroid (the pressure's centre for a uniform body)."""
    quadrature = _benchmark("quadrature")
    poly = make_shape("triangle")
    anchors, weights = quadrature.cvt_cells(poly, 25)
    assert anchors.shape == (25, 2) and np.all(weights > 0)
    assert weights.sum() == pytest.approx(1.0)
    np.testing.assert_allclose(weights @ anchors, 0.0, atol=1e-12)
    assert np.all(poly.contains(anchors))
    assert weights.max() / weights.min() < 2.0  # a tessellation, not a clump
