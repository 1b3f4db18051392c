"""The generated sections inside the hand-written documents, and the one fully rendered
document: render them from ``docs/results`` (:func:`write`) or say which are stale
(:func:`check`).

A generated section sits between ``<!-- report:NAME -->`` and ``<!-- /report:NAME -->``; the
text between the markers is what :data:`SECTIONS` renders from the stored results, everything
around them is hand-written. ``docs/reproduction/results.md`` is rendered whole from
``docs/reproduction/results.json`` by :mod:`experiments.reproduce.document`. A figure of
:data:`FIGURES` is drawn from its result and holds the digest of what it was drawn from.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from experiments.report import (
    arena,
    arena_targets,
    ensemble,
    figures,
    floor,
    learned,
    model_world,
    observations,
    physics,
    readme,
    records,
    robust,
    robust_prior,
    robustness,
    search,
    studies,
)
from experiments.report.manifest import ROOT, MissingResult
from experiments.report.tables import Results, wrap


@dataclass(frozen=True)
class Section:
    """A generated section: its renderer, and whether it sits inside a sentence."""

    render: Callable[[Results], str]
    inline: bool = False


SECTIONS: dict[str, Section] = {
    "readme-headline": Section(arena.iqm_table),
    "overview-results": Section(readme.results_table),
    "overview-robust": Section(robust.readme),
    "overview-calibration": Section(robust.calibration_sentence, inline=True),
    "overview-reproduction-time": Section(readme.reproduction_time, inline=True),
    "overview-reproduction": Section(readme.reproduction),
    "overview-learned": Section(readme.comparison),
    "robust-summary": Section(robust.summary),
    "robust-default": Section(robust.default_table),
    "robust-targets": Section(robust.targets, inline=True),
    "robust-shape-target": Section(robust.shape_target, inline=True),
    "robust-tasks": Section(robust.tasks_table),
    "robust-tail": Section(robust.tail_table),
    "robust-levers": Section(robust.levers_table),
    "robust-calibration": Section(robust.calibration_table),
    "learned-summary": Section(learned.summary),
    "learned-table": Section(learned.full_table),
    "learned-reading": Section(learned.reading),
    "learned-arena": Section(arena.iqm_table),
    "learned-headline": Section(arena.headline, inline=True),
    "learned-targets": Section(arena_targets.targets_section),
    **{name: Section(arena.held_out_section(name)) for name in arena.HELD_OUT},
    **{f"learned-search-{a}": Section(search.section(a)) for a in search.SEARCHES},
    "learned-spread": Section(observations.spread_section),
    "robustness-summary": Section(robustness.summary_section),
    "robustness-median": Section(robustness.median_section),
    "robustness-cells": Section(robustness.cells_section),
    "robustness-targets": Section(robustness.targets_section),
    "robustness-prior": Section(robustness.prior_section),
    "robustness-tasks": Section(robustness.tasks_section),
    "robustness-decisions": Section(robustness.decisions_section),
    "robustness-study": Section(studies.study_section),
    "robustness-end": Section(studies.end_section),
    "robustness-tuning": Section(studies.tuning_section),
    "physics-fidelity": Section(physics.fidelity_summary),
    "physics-fidelity-bounds": Section(floor.fidelity_bounds),
    "physics-quadrature": Section(floor.quadrature_table),
    "physics-fuzz": Section(floor.fuzz_sentence, inline=True),
    "physics-ensemble": Section(ensemble.ensemble_table),
    "physics-ensemble-changes": Section(ensemble.changes),
    "physics-transfer": Section(physics.transfer_table),
    "physics-transfer-reading": Section(physics.transfer_reading),
    "model-world-noise": Section(model_world.noise_sentence, inline=True),
    "model-world-one-push": Section(model_world.one_push_table),
    "model-world-transfer": Section(model_world.transfer_table),
    "model-world-transfer-reading": Section(model_world.transfer_reading),
    "robust-prior-priors": Section(robust_prior.priors_table),
    "robust-prior-worlds": Section(robust_prior.worlds_section),
    "robust-prior-tails": Section(robust_prior.tails_section),
    "provenance-records": Section(records.records_section),
}
#: Document -> the generated sections it must hold (in any order).
DOCUMENTS: dict[str, tuple[str, ...]] = {
    "README.md": ("readme-headline",),
    "docs/overview.md": (
        "overview-results",
        "overview-robust",
        "overview-calibration",
        "overview-reproduction-time",
        "overview-reproduction",
        "overview-learned",
    ),
    "docs/robust.md": (
        "robust-summary",
        "robust-default",
        "robust-targets",
        "robust-shape-target",
        "robust-tasks",
        "robust-tail",
        "robust-levers",
        "robust-calibration",
        "robustness-decisions",
    ),
    "docs/learned.md": (
        "learned-headline",
        "learned-targets",
        "learned-summary",
        "learned-table",
        "learned-reading",
        "learned-arena",
    ),
    "docs/learning-experiments.md": (
        "learned-randomized",
        "learned-strokes",
        "learned-spread",
        "learned-hybrid-v3",
    ),
    "docs/tuned-agents.md": (
        *(f"learned-search-{a}" for a in search.SEARCHES),
        "learned-tuned",
        "learned-tuned-ppo",
        "learned-tuned-sac",
    ),
    "docs/robustness/README.md": (
        "robustness-summary",
        "robustness-targets",
        "robustness-prior",
        "robustness-tasks",
        "robustness-decisions",
        "robustness-median",
        "robustness-cells",
    ),
    "studies/tune_robust/README.md": ("robustness-tuning",),
    "studies/contact_study/README.md": ("robustness-study",),
    "studies/end_bias/README.md": ("robustness-end",),
    "docs/physics/README.md": (
        "physics-fidelity",
        "physics-fidelity-bounds",
        "physics-quadrature",
        "physics-fuzz",
        "physics-transfer",
        "physics-transfer-reading",
        "physics-ensemble",
        "physics-ensemble-changes",
    ),
    "docs/model-world.md": (
        "model-world-noise",
        "model-world-one-push",
        "model-world-transfer",
        "model-world-transfer-reading",
    ),
    "docs/robust-prior.md": ("robust-prior-priors", "robust-prior-worlds", "robust-prior-tails"),
    "docs/provenance.md": ("provenance-records",),
}
RENDERED = {"docs/reproduction/results.md": "docs/reproduction/results.json"}
#: Files outside docs/results that sections read (benchmarks' committed output).
SOURCES = (
    physics.FIDELITY,
    floor.QUADRATURE,
    floor.FUZZ,
    *ensemble.STUDIES,
    robustness.DECISIONS,
    studies.STUDY,
    studies.END_BIAS,
    studies.TUNING,
    *(h.source for h in arena.HELD_OUT.values()),
    *(s.trials for s in search.SEARCHES.values()),
    *(a.trials for a in observations.SPREAD),
    robust.CALIBRATION,
    model_world.ONE_PUSH,
)
#: Figure -> its module: ``write_figure(results, path)``, ``digest(results)``, ``figure_digest``.
FIGURES = {arena.FIGURE: arena}

MARKERS = re.compile(
    r"(?P<open><!-- report:(?P<name>[\w.-]+) -->)(?P<body>.*?)"
    r"(?P<close><!-- /report:(?P=name) -->)",
    re.DOTALL,
)


def section_names(text: str) -> list[str]:
    """The generated sections of a document, in order."""
    return [match["name"] for match in MARKERS.finditer(text)]


def render_text(text: str, results: Results) -> str:
    """``text`` with every generated section rendered anew (ValueError for an unknown name)."""

    def fill(match: re.Match[str]) -> str:
        name = match["name"]
        if name not in SECTIONS:
            raise ValueError(f"unknown generated section {name!r}; known: {sorted(SECTIONS)}")
        section = SECTIONS[name]
        body = section.render(results).strip()
        body = body if section.inline else f"\n\n{wrap(body)}\n\n"
        return f"{match['open']}{body}{match['close']}"

    return MARKERS.sub(fill, text)


def _rendered(path: str, root: Path) -> str:
    from experiments.reproduce import render_file

    source = root / RENDERED[path]
    if not source.is_file():
        raise MissingResult(
            f"{RENDERED[path]} is missing: run sensorless-push report --run reproduction"
        )
    return render_file(source)


def check(root: Path | str = ROOT) -> list[str]:
    """One line per stale document or figure (or a result it cannot be rendered without); none
    when every document and figure is what the JSON renders to."""
    return _check(Path(root))[0]


def checked(root: Path | str = ROOT) -> tuple[list[str], str]:
    """:func:`check`'s problems and one line saying what was checked."""
    return _check(Path(root))


def _check(root: Path) -> tuple[list[str], str]:
    problems = []
    results = Results(root)
    sections = 0
    for path in (*DOCUMENTS, *RENDERED):
        try:
            want = _one(path, root, results)
        except ValueError as exc:  # MissingResult included
            problems.append(f"{path}: cannot render: {exc}")
            continue
        sections += len(section_names(want)) if path in DOCUMENTS else 0
        text = (root / path).read_text()
        if text != want:
            stale = _stale_sections(text, want) if path in DOCUMENTS else []
            where = f" (sections {', '.join(stale)})" if stale else ""
            problems.append(
                f"{path} is stale{where}: it differs from what docs/results renders to; "
                "run sensorless-push report"
            )
    for path, figure in FIGURES.items():
        try:
            want = figure.digest(results)
        except ValueError as exc:  # MissingResult included
            problems.append(f"{path}: cannot render: {exc}")
            continue
        if figure.figure_digest(root / path) != want:
            problems.append(
                f"{path} is missing or stale: it was not drawn from what docs/results holds; "
                "run sensorless-push report"
            )
    problems += figures.check(root)
    n_figures = len(FIGURES) + len(figures.FIGURES)
    records = len(results.read)
    summary = (
        f"checked {len(DOCUMENTS)} documents ({sections} generated sections), "
        f"{len(RENDERED)} rendered whole, {n_figures} figures, from {records} JSON records: "
        + ("up to date" if not problems else f"{len(problems)} stale or missing")
    )
    return problems, summary


def _one(path: str, root: Path, results: Results) -> str:
    if path in RENDERED:
        return _rendered(path, root)
    text = (root / path).read_text()
    found = section_names(text)
    wanted = DOCUMENTS[path]
    if sorted(found) != sorted(wanted):
        raise ValueError(f"generated sections {found} do not match {list(wanted)}")
    return render_text(text, results)


def _stale_sections(text: str, want: str) -> list[str]:
    have = {m["name"]: m["body"] for m in MARKERS.finditer(text)}
    return [m["name"] for m in MARKERS.finditer(want) if have.get(m["name"]) != m["body"]]


def write(root: Path | str = ROOT) -> list[str]:
    """Render every document under ``root``; the paths that changed."""
    root = Path(root)
    results = Results(root)
    wanted = {path: _one(path, root, results) for path in (*DOCUMENTS, *RENDERED)}
    changed = []
    for path, text in wanted.items():
        if (root / path).read_text() != text:
            (root / path).write_text(text)
            changed.append(path)
    for path, figure in FIGURES.items():
        if figure.figure_digest(root / path) != figure.digest(results):
            figure.write_figure(results, root / path)
            changed.append(path)
    return changed + figures.write(root)
