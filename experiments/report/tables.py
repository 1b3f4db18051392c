"""What every generated section shares: reading the stored results, their statistics, and the
number formats of the documents."""

from __future__ import annotations

import json
import textwrap
from collections.abc import Callable, Mapping, Sequence
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np

from experiments.evaluation import SUCCESS_M
from experiments.report import manifest
from experiments.stats import MEAN_INTERVAL, mean_ci, proportion_ci


class Results:
    """The stored results under ``root`` (read once each); :class:`manifest.MissingResult` for
    one that is not there."""

    def __init__(self, root: Path | str = manifest.ROOT) -> None:
        self.root = Path(root)
        self._cache: dict[str, Any] = {}

    @property
    def read(self) -> list[str]:
        """The records read so far: result names, and ``source:PATH`` for other files."""
        return list(self._cache)

    def record(self, name: str) -> dict[str, Any]:
        """The stored record: ``command``, ``version``, ``commit``, ``date``, ``output``."""
        return manifest.load(name, self.root, self._cache)

    def source(self, path: str) -> dict[str, Any]:
        """A committed benchmark's JSON (``documents.SOURCES``: outside docs/results), read once."""
        key = f"source:{path}"
        if key not in self._cache:
            self._cache[key] = json.loads((self.root / path).read_text())
        return self._cache[key]

    def output(self, name: str) -> dict[str, Any]:
        """The command's JSON document."""
        return self.record(name)["output"]

    def ev(self, policy: str, observation: str = "belief", variant: str = "") -> Evaluation:
        """The ``evaluate`` result of ``policy`` (see :func:`manifest._evaluate` for names)."""
        name = f"evaluate/{policy}_{observation}" + (f"_{variant}" if variant else "")
        return Evaluation(self.output(name), self.record(name)["command"])


class Evaluation:
    """One ``evaluate --json`` document: its summary and per-episode values."""

    def __init__(self, doc: dict[str, Any], command: str) -> None:
        self.doc = doc
        self.command = command
        self.s = doc["summary"]
        self.final = np.array([e["final_error_m"] for e in doc["episodes"]])

    def per_episode(self, key: str) -> np.ndarray:
        """One metric of every episode."""
        return np.array([float(e[key]) for e in self.doc["episodes"]])

    @property
    def seeds(self) -> tuple[int, int]:
        """First and last episode seed."""
        seeds = [e["seed"] for e in self.doc["episodes"]]
        return min(seeds), max(seeds)

    @property
    def median(self) -> float:
        return float(self.s["final_error_median_m"])

    @property
    def p90(self) -> float:
        return float(self.s["final_error_p90_m"])

    @property
    def mean(self) -> float:
        return float(self.s["final_error_m"])

    @property
    def lateral(self) -> float:
        return float(self.s["mean_lateral_error_m"])

    @property
    def pushes(self) -> float:
        return float(self.s["pushes"])

    @property
    def ms(self) -> float:
        return float(self.s["decision_ms"])

    @property
    def worst(self) -> float:
        return float(self.final.max())

    @property
    def share_over(self) -> float:
        """Share of episodes ending farther than the success radius."""
        return float(np.mean(self.final > SUCCESS_M))

    def cells(self) -> dict[str, dict[str, float]]:
        """Mean and interval of the comparison's metrics, as ``compare`` stores them."""
        per = {
            k: self.per_episode(k)
            for k in ("final_error_m", "mean_lateral_error_m", "max_lateral_error_m", "pushes")
        }
        out = {k: dict(zip(("mean", "lo", "hi"), mean_ci(v), strict=True)) for k, v in per.items()}
        success = (per["final_error_m"] <= SUCCESS_M).astype(float)
        out["success"] = dict(zip(("mean", "lo", "hi"), proportion_ci(success), strict=True))
        return out


#: The per-episode metrics of a ``compare`` row whose mean and interval the tables print.
COMPARE_METRICS = ("final_error_m", "mean_lateral_error_m", "max_lateral_error_m", "pushes")


@lru_cache(maxsize=4096)
def _mean_cell(values: tuple[float, ...]) -> tuple[float, float, float]:
    return mean_ci(values)


def compare_cells(row: Mapping[str, Any]) -> dict[str, dict[str, float]]:
    """Mean and interval of each metric of a ``compare`` row, computed anew from its
    per-episode values (:func:`experiments.stats.mean_ci`; Wilson for the success rate), not
    read from the row's stored summary: a record made before the intervals were bootstrap
    ones holds Student-t intervals, which can leave [0, inf)."""
    per = row["per_episode"]
    out = {
        k: dict(zip(("mean", "lo", "hi"), _mean_cell(tuple(map(float, per[k]))), strict=True))
        for k in COMPARE_METRICS
    }
    success = (np.asarray(per["final_error_m"], dtype=float) <= SUCCESS_M).astype(float)
    out["success"] = dict(zip(("mean", "lo", "hi"), proportion_ci(success), strict=True))
    return out


def final_error_cells(final: Sequence[float], success_m: float = SUCCESS_M) -> dict[str, Any]:
    """A robustness cell's statistics of its final errors, computed anew from them: mean and
    its :func:`experiments.stats.mean_ci` interval, success rate and its Wilson interval
    (success: within ``success_m``; ``final_error_ci95_m``, ``success_ci95`` as ``robustness``
    stores them)."""
    v = tuple(map(float, final))
    mean, lo, hi = _mean_cell(v)
    rate, slo, shi = proportion_ci((np.asarray(v) <= success_m).astype(float))
    return {
        "final_error_mean_m": mean,
        "final_error_ci95_m": [lo, hi],
        "success_rate": rate,
        "success_ci95": [slo, shi],
    }


def m(value: float, digits: int = 3) -> str:
    """A length in metres, as the tables print it."""
    return f"{value:.{digits}f}"


def ms(value: float) -> str:
    """Milliseconds per decision: one decimal below 100 ms, whole above."""
    return f"{value:.1f}" if value < 100 else f"{value:.0f}"


def share(value: float) -> str:
    """A share of episodes in percent (``0`` for none)."""
    return "0" if value == 0 else f"{100 * value:.2g} %"


def bold(text: str, on: bool = True) -> str:
    """``**text**`` when ``on``."""
    return f"**{text}**" if on else text


def interval(cell: dict[str, float], fmt: str, scale: float = 1.0) -> str:
    """``mean [lo, hi]``."""
    return f"{cell['mean'] * scale:{fmt}} [{cell['lo'] * scale:{fmt}}, {cell['hi'] * scale:{fmt}}]"


def table(headers: Sequence[str], rows: Sequence[Sequence[Any]]) -> str:
    """A Markdown table."""
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def seeds_text(first: int, last: int) -> str:
    """``seeds 0-19``."""
    return f"seeds {first}-{last}"


def seeds_phrase(first: int, last: int) -> str:
    """``seeds 1000-1019 (the reporting seeds, never used for tuning)``, or which tuning seeds."""
    if first >= manifest.HELD_OUT_SEED:
        kind = "the reporting seeds, never used for tuning"
    elif last < manifest.EPISODES:
        kind = "the tuning seeds of the planners"
    else:
        kind = "partly the tuning seeds 0-19 of the planners"
    return f"{seeds_text(first, last)} ({kind})"


def wrap(text: str, width: int = 96) -> str:
    """Markdown prose wrapped at ``width`` (bullets with a hanging indent); tables, headings
    and code blocks as they are."""
    out = []
    for para in text.split("\n\n"):
        if para.startswith(("|", "#", "```")):
            out.append(para)
            continue
        lines = []
        for line in para.split("\n"):
            bullet = line.startswith("- ")
            lines.append(
                textwrap.fill(
                    line,
                    width,
                    subsequent_indent="  " if bullet else "",
                    break_long_words=False,
                    break_on_hyphens=False,
                )
            )
        out.append("\n".join(lines))
    return "\n\n".join(out)


def minutes(seconds: float) -> str:
    """A wall time in words: ``1 min 50 s`` or ``45 s``."""
    whole = int(round(seconds))
    return f"{whole // 60} min {whole % 60} s" if whole >= 60 else f"{whole} s"


__all__ = [
    "COMPARE_METRICS",
    "MEAN_INTERVAL",
    "SUCCESS_M",
    "Evaluation",
    "Results",
    "bold",
    "compare_cells",
    "final_error_cells",
    "interval",
    "m",
    "minutes",
    "ms",
    "seeds_phrase",
    "seeds_text",
    "share",
    "table",
    "wrap",
]


def sourced(
    render: Callable[[Any, str], str], source: str, command: str, doc: str
) -> Callable[[Results], str]:
    """A section renderer: ``render`` of the committed result ``source`` (a path under the
    project, read through :class:`Results`) and the ``command`` that made it."""

    def section(r: Results) -> str:
        return render(r.source(source), command)

    section.__doc__ = doc
    return section


def policy_tasks(pairs: list[tuple[str, str]]) -> str:
    """``(policy, task)`` pairs as one phrase, the tasks of each policy together ("none")."""
    if not pairs:
        return "none"
    by: dict[str, list[str]] = {}
    for agent, task in pairs:
        by.setdefault(agent, []).append(task)
    return "; ".join(f"`{a}` ({', '.join(t)})" for a, t in by.items())


# --- a compare row's final errors (the transfer pages) ---------------------------------------
def row_errors(row: dict[str, Any]) -> np.ndarray:
    """The final error of every episode of a ``compare`` row [m]."""
    return np.asarray(row["per_episode"]["final_error_m"], dtype=float)


def row_median(row: dict[str, Any] | None) -> float | None:
    """The median final error of a ``compare`` row [m] (None: no row)."""
    return None if row is None else float(np.median(row_errors(row)))


def median_p90(row: dict[str, Any] | None) -> str:
    """ "median / p90" of a ``compare`` row's final errors ("–": no row)."""
    if row is None:
        return "–"
    f = row_errors(row)
    return f"{m(float(np.median(f)))} / {m(float(np.percentile(f, 90)))}"


def row_iqm(row: dict[str, Any] | None) -> str:
    """The IQM of a ``compare`` row's final errors ("–": no row)."""
    return "–" if row is None else m(row["iqm"]["final_error_m"]["point"])
