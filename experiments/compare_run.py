"""One ``sensorless-push compare`` as a request: what to run (:class:`CompareRequest`) and
its rows and statistics (:func:`compare_request`), handed over by the CLI once."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from experiments import arena_stats
from experiments.compare import (
    NOMINAL,
    OBSERVATIONS,
    TASKS,
    CompareInterrupted,
    Task,
    check_names,
    compare,
    default_policies,
)


@dataclass(frozen=True)
class CompareRequest:
    """One ``sensorless-push compare``: tasks (names of :data:`TASKS` or :class:`Task`
    objects), observations, policies (None: :func:`default_policies`), worlds (randomize
    presets x physics), the episode seeds ``seed, seed+1, ...``, the bootstrap's replications
    and seed, and the backend. ValueError naming a bad field, before anything runs."""

    tasks: tuple[Any, ...] = tuple(TASKS)
    observations: tuple[str, ...] = OBSERVATIONS
    policies: tuple[str, ...] | None = None
    randomize: tuple[str, ...] = (NOMINAL,)
    physics: tuple[str, ...] = ("pymunk",)
    episodes: int = 20
    seed: int = 0
    reps: int = arena_stats.REPS
    bootstrap_seed: int = arena_stats.SEED
    backend: str = "local"
    workers: int = 1
    address: str | None = None
    progress: bool = True

    def __post_init__(self) -> None:
        for t in self.tasks:
            if not isinstance(t, Task) and t not in TASKS:
                raise ValueError(f"unknown task {t!r}; known: {list(TASKS)}")
        if self.episodes < 1:
            raise ValueError(f"episodes must be at least 1, got {self.episodes}")
        if self.reps < 1:
            raise ValueError(f"reps must be at least 1, got {self.reps}")
        check_names(self.observations, self.chosen, self.randomize, self.physics)

    @property
    def chosen(self) -> list[str]:
        """The policies to run (:func:`default_policies` when none were named)."""
        return default_policies() if self.policies is None else list(self.policies)


def compare_request(request: CompareRequest) -> tuple[list[dict[str, Any]], dict[str, Any]]:
    """(rows, document) of ``request``: :func:`compare`'s rows (each with its example episode,
    for the figure) and the arena document of their statistics
    (:func:`experiments.arena_stats.with_statistics`); on Ctrl-C, those of the complete rows,
    the document marked ``"interrupted": true`` (no rows: an empty document)."""
    interrupted = False
    try:
        rows = compare(
            request.tasks,
            request.observations,
            request.chosen,
            episodes=request.episodes,
            seed=request.seed,
            randomize=request.randomize,
            physics=request.physics,
            progress=request.progress,
            backend=request.backend,
            workers=request.workers,
            address=request.address,
        )
    except CompareInterrupted as exc:  # Ctrl-C: the rows whose episodes all finished
        rows, interrupted = exc.rows, True
    if not rows:
        return rows, {"rows": [], "interrupted": True}
    slim = [{k: v for k, v in r.items() if k != "example"} for r in rows]
    doc = arena_stats.with_statistics(
        slim, reps=request.reps, seed=request.bootstrap_seed, progress=request.progress
    )
    if interrupted:
        doc["interrupted"] = True
    return rows, doc
