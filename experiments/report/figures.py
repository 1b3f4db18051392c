"""Every committed figure: the committed files it is drawn from, and how it is drawn.

A figure holds, in its PNG ``Source`` text field, the digest of what it was drawn from
(:func:`digest`: the drawing's version and each source file, a JSON record without its
provenance keys). ``sensorless-push report`` redraws a figure whose digest is not its sources'
(``report --run`` does after rerunning), and ``report --check`` names it. A figure whose
drawing needs more than its sources (the reproduction's episode grids need the episodes) is
drawn, and stamped, by the command that writes its sources (:attr:`Figure.by`), which
``report --run`` runs too.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import tempfile
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from experiments.provenance import KEYS

DRAWING = 1  # bump when a drawing changes, so that every committed figure is stale


@dataclass(frozen=True)
class Figure:
    """A committed figure: its path, the files it is drawn from, and its drawing
    (``draw(root, out)``), or None when the command :attr:`by` draws it."""

    path: str
    sources: tuple[str, ...]
    draw: Callable[[Path, Path], None] | None = None
    by: str = "sensorless-push report"


def _json(root: Path, path: str) -> Any:
    return json.loads((root / path).read_text())


def _content(file: Path) -> bytes:
    """What a source contributes to the digest: a JSON object without its provenance keys
    (stamping a record does not make its figures stale), any other file as it is."""
    if file.suffix == ".json":
        doc = json.loads(file.read_text())
        if isinstance(doc, dict):
            doc = {k: v for k, v in doc.items() if k not in KEYS}
        return json.dumps(doc, sort_keys=True, separators=(",", ":")).encode()
    return file.read_bytes()


def digest(figure: Figure, root: Path | str) -> str:
    """SHA-256 of the drawing's version and ``figure``'s sources (ValueError naming a missing
    one)."""
    root = Path(root)
    h = hashlib.sha256(f"drawing {DRAWING}".encode())
    for source in figure.sources:
        file = root / source
        if not file.is_file():
            raise ValueError(f"{source} is missing (the source of {figure.path})")
        h.update(Path(source).name.encode())  # the name: the folder may be another
        h.update(_content(file))
    return h.hexdigest()


def figure_digest(path: Path) -> str | None:
    """The ``Source`` digest a committed figure holds (None: no file, or none recorded)."""
    if not path.is_file():
        return None
    from PIL import Image

    with Image.open(path) as image:
        return image.info.get("Source")


def stamp_png(path: Path, value: str) -> None:
    """Write ``value`` into the PNG's ``Source`` text field (the pixels unchanged)."""
    from PIL import Image, PngImagePlugin

    info = PngImagePlugin.PngInfo()
    info.add_text("Source", value)
    with Image.open(path) as image:
        image.load()
        image.save(path, pnginfo=info)


# ------------------------------------------------------------------------------ drawings
DEMO_RECORD = "docs/results/evaluate/analytic_belief.json"


def _demo(root: Path, out: Path) -> None:
    """The demo's episode (the paper's planner, default task, seed 0), which must be the first
    episode of the committed evaluation of the same planner."""
    from experiments.demo import demo

    first = _json(root, DEMO_RECORD)["output"]["episodes"][0]
    with tempfile.TemporaryDirectory() as tmp:
        res, png = demo(tmp, seed=first["seed"])
        if abs(res.final_error_m - first["final_error_m"]) > 1e-9:
            raise ValueError(
                f"the demo ends {res.final_error_m:.6f} m from the goal but {DEMO_RECORD} says "
                f"{first['final_error_m']:.6f} m: run sensorless-push report --run "
                "evaluate/analytic_belief"
            )
        shutil.copyfile(png, out)


def _robustness(root: Path, out: Path) -> None:
    from experiments.report.robustness import figure

    figure(_json(root, "docs/results/robustness.json")["output"], out)


def _search(folder: str) -> Callable[[Path, Path], None]:
    def draw(root: Path, out: Path) -> None:
        from experiments.search import plot

        rows = _json(root, f"{folder}/trials.json")
        with tempfile.TemporaryDirectory() as tmp:
            shutil.copyfile(plot(rows, Path(tmp)), out)

    return draw


def _curves(folder: str, seeds: int) -> Callable[[Path, Path], None]:
    """The curves of ``folder``'s runs ``seed0`` .. ``seed<seeds - 1>``, labelled by seed."""
    runs = tuple(f"{folder}/seed{s}" for s in range(seeds))
    return _runs_curves(runs, labels=False)


def _seed_runs(folder: str, pattern: str) -> tuple[str, ...]:
    """The ``seed<S>/`` runs of ``folder``'s subfolders matching ``pattern`` in this repository,
    by subfolder and seed (a run's seeds join the figure as their logs are committed)."""
    from experiments.compare import seed_folders

    base = Path(__file__).resolve().parents[2]
    found = [
        run.relative_to(base)
        for group in sorted((base / folder).glob(pattern))
        for _, run in seed_folders(group)
        if (run / "evaluations.csv").is_file()
    ]
    return tuple(str(p) for p in found)


def _runs_curves(runs: tuple[str, ...], labels: bool = True) -> Callable[[Path, Path], None]:
    """The curves of ``runs`` in one figure, each labelled ``group/seed<S>`` (``labels``) or as
    :func:`agents.curves.plot_curves` labels runs of one group."""

    def draw(root: Path, out: Path) -> None:
        from agents.curves import plot_curves

        names = [f"{Path(r).parent.name}/{Path(r).name}" for r in runs] if labels else None
        plot_curves([root / r for r in runs], out, labels=names)

    return draw


_SEARCHES = ("dqn", "ppo", "sac")
_HYBRID = "studies/residual_ppo_all_v3"
_MODEL_TRUE = "studies/ppo_model_true"  # PPO trained in the model world, closed loop
_MODEL_AGENTS = "studies/model_world_agents"  # sensorless, model world, --randomize all
_MODEL_RUNS = _seed_runs(_MODEL_AGENTS, "*_all")
REPRODUCTION = "docs/reproduction"
REPRODUCE = "sensorless-push report --run reproduction"
#: the reproduction's figures, drawn by ``reproduce`` beside its results.json
REPRODUCTION_FIGURES = (
    "step_sizes.png",
    "objects.png",
    "literal_criterion.png",
    *(
        f"assumption_{a}.png"
        for a in (
            "floor_friction",
            "floor_patches",
            "com_offset",
            "push_angle_noise",
            "contact_noise",
            "contact_friction",
        )
    ),
    "assumptions.png",
)

FIGURES: tuple[Figure, ...] = (
    Figure("docs/figures/demo.png", (DEMO_RECORD,), _demo),
    Figure("docs/robustness/robustness.png", ("docs/results/robustness.json",), _robustness),
    *(
        Figure(
            f"studies/{a}_search_calibrated_all/search.png",
            (f"studies/{a}_search_calibrated_all/trials.json",),
            _search(f"studies/{a}_search_calibrated_all"),
        )
        for a in _SEARCHES
    ),
    Figure(
        f"{_HYBRID}/curve.png",
        tuple(
            f"{_HYBRID}/seed{s}/{f}" for s in range(3) for f in ("evaluations.csv", "config.yml")
        ),
        _curves(_HYBRID, 3),
    ),
    Figure(
        f"{_MODEL_TRUE}/curve.png",
        tuple(
            f"{_MODEL_TRUE}/seed{s}/{f}"
            for s in range(3)
            for f in ("evaluations.csv", "config.yml")
        ),
        _curves(_MODEL_TRUE, 3),
    ),
    Figure(  # the same with the path reward, two seeds
        f"{_MODEL_TRUE}/path/curve.png",
        tuple(
            f"{_MODEL_TRUE}/path/seed{s}/{f}"
            for s in range(2)
            for f in ("evaluations.csv", "config.yml")
        ),
        _curves(f"{_MODEL_TRUE}/path", 2),
    ),
    Figure(
        f"{_MODEL_AGENTS}/curves.png",
        tuple(f"{r}/{f}" for r in _MODEL_RUNS for f in ("evaluations.csv", "config.yml")),
        _runs_curves(_MODEL_RUNS),
    ),
    *(
        Figure(f"{REPRODUCTION}/{name}", (f"{REPRODUCTION}/results.json",), None, REPRODUCE)
        for name in REPRODUCTION_FIGURES
    ),
)


def check(root: Path | str) -> list[str]:
    """One line per figure that is missing or was not drawn from its sources as committed."""
    root = Path(root)
    problems = []
    for f in FIGURES:
        try:
            want = digest(f, root)
        except ValueError as exc:
            problems.append(f"{f.path}: cannot check: {exc}")
            continue
        if figure_digest(root / f.path) != want:
            problems.append(
                f"{f.path} is missing or stale: it was not drawn from {', '.join(f.sources)} "
                f"as committed; run {f.by}"
            )
    return problems


def write(root: Path | str) -> list[str]:
    """Redraw every stale figure that the report draws; the paths redrawn."""
    root = Path(root)
    changed = []
    for f in FIGURES:
        if f.draw is None:
            continue
        want = digest(f, root)
        out = root / f.path
        if figure_digest(out) != want:
            out.parent.mkdir(parents=True, exist_ok=True)
            f.draw(root, out)
            stamp_png(out, want)
            changed.append(f.path)
    return changed
