"""Every committed result: its JSON file under ``docs/results/`` and the exact command that
produces it.

A :class:`Result` is a ``sensorless-push`` command line whose ``--json`` output is stored, with
the command, the package version, the git commit and the date, in ``docs/results/<name>.json``.
``sensorless-push report --run [NAMES]`` reruns them; every generated section of the documents
is rendered from these files only.
"""

from __future__ import annotations

import fnmatch
import json
import shlex
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from push_env.seeds import VALIDATION

ROOT = Path(__file__).resolve().parents[2]  # the repository (docs/ and README.md live here)
RESULTS_DIR = "docs/results"
EPISODES = 20  # seeds per reported row, 0..19 (the tuning seeds of the planners)
HELD_OUT_SEED = 1000  # first of the reporting seeds never used for tuning (1000..1019)
TAIL_EPISODES = 200  # seeds 0..199 for the tail estimate


class MissingResult(ValueError):
    """A result's JSON file is not there (say which, and the command that makes it)."""


@dataclass(frozen=True)
class Result:
    """One committed result: ``name`` (its path under ``docs/results`` without ``.json``) and
    the arguments of ``sensorless-push`` that print it as JSON; ``slow`` ones run last."""

    name: str
    args: tuple[str, ...]
    slow: bool = False
    writes: str | None = None  # the record the command writes itself (no JSON on stdout)

    @property
    def path(self) -> Path:
        """The JSON file, relative to the repository."""
        return Path(self.writes) if self.writes else Path(RESULTS_DIR) / f"{self.name}.json"

    @property
    def command(self) -> str:
        """The command line, as a user types it."""
        return shlex.join(("sensorless-push", *self.args))


def _evaluate(
    policy: str,
    observation: str = "belief",
    variant: str = "",
    *extra: str,
    episodes: int = EPISODES,
    slow: bool = False,
) -> Result:
    """``evaluate --policy P --episodes N --json [--observation true] [extra]`` as
    ``evaluate/<policy>_<observation>[_<variant>]``."""
    args = ["evaluate", "--policy", policy, "--episodes", str(episodes), "--json"]
    if observation != "belief":
        args += ["--observation", observation]
    args += extra
    name = f"evaluate/{policy}_{observation}" + (f"_{variant}" if variant else "")
    return Result(name, tuple(args), slow)


#: The default task, sensorless, every planner of the registry but ``random`` and the agents
#: (those are in the comparison).
DEFAULT_PLANNERS = (
    "analytic",
    "analytic-ls",
    "calibrated",
    "particles-point",
    "particles",
    "robust-point",
    "robust-nominal",
    "robust",
    "robust-parametric",
)
SHAPE_PLANNERS = ("analytic", "analytic-ls", "calibrated", "particles", "robust")
SENSING_PLANNERS = ("analytic", "analytic-ls", "robust")
TASK_VARIANTS = {  # variant -> evaluate options (robust.md's other paths and step)
    "straight": ("--path", "straight"),
    "arc": ("--path", "arc"),
    "step0.1": ("--step-size", "0.1"),
}


#: The sim-to-sim transfer (docs/physics/README.md): every planner but world-model (slow)
#: and random (not a planner; ~300 pushes an episode), and the shipped agents, in both worlds on
#: the reporting seeds; models identified in pymunk only. One compare per task on one worker (the
#: quasi-static world is the cost), the Z agent's 280-push episodes in one of their own; the
#: ablations are not run yet.
TRANSFER_PLANNERS = ("analytic", "analytic-ls", "calibrated", "particles", "robust")
TRANSFER_POLICIES = (*TRANSFER_PLANNERS, "learned")
#: robust's ablations (docs/robust.md), in both worlds on the default task and the triangle
TRANSFER_ABLATIONS = ("robust-nominal", "particles-point", "robust-point", "robust-parametric")


def _transfer(name: str, task: str, policies: Sequence[str], workers: int = 1) -> Result:
    """``compare`` of ``policies`` on ``task`` over both physics, as ``transfer/<name>``, on
    ``workers`` processes (the results do not depend on them)."""
    return Result(
        f"transfer/{name}",
        ("compare", "--tasks", task, "--observations", "belief")
        + ("--physics", "pymunk,quasistatic", "--policies", ",".join(policies))
        + ("--episodes", str(EPISODES), "--seed", str(HELD_OUT_SEED))
        + ("--workers", str(workers), "--json", "--no-plot"),
        slow=True,
    )


#: The model world's transfer (docs/model-world.md): the same policies in pymunk and in the
#: model world (``physics="model"``: the object moved by the calibrated push model) on the
#: validation seeds, which tune nothing of the planners and are not the reporting seeds.
MODEL_TRANSFER = "transfer_model/"  # prefix of its results, one per task (and the ablations)
MODEL_TRANSFER_SEED = VALIDATION.start


def _transfer_model(name: str, task: str, policies: Sequence[str]) -> Result:
    """``compare`` of ``policies`` on ``task`` over pymunk and the model world, on the
    validation seeds, as ``transfer_model/<name>`` (one worker)."""
    return Result(
        f"{MODEL_TRANSFER}{name}",
        ("compare", "--tasks", task, "--observations", "belief")
        + ("--physics", "pymunk,model", "--policies", ",".join(policies))
        + ("--episodes", str(EPISODES), "--seed", str(MODEL_TRANSFER_SEED))
        + ("--workers", "1", "--json", "--no-plot"),
        slow=True,
    )


#: robust's other tasks (docs/robustness/README.md), under --randomize all on the reporting
#: seeds. robust's tuning (studies/tune_robust) ran the triangle and the Z on its tuning
#: seeds; the L-shape, the pentagon, the straight path and the arc it never saw
PRIOR_TASKS = {
    "triangle": ("--shape", "triangle"),
    "z_shape": ("--shape", "z_shape"),
    "l_shape": ("--shape", "[[0,0],[0.6,0],[0.6,0.2],[0.2,0.2],[0.2,0.5],[0,0.5]]"),
    "pentagon": (
        "--shape",
        "[[0.0,0.3],[-0.285,0.093],[-0.176,-0.243],[0.176,-0.243],[0.285,0.093]]",
    ),
    "straight": ("--path", "straight"),
    "arc": ("--path", "arc"),
}
PRIOR_POLICIES = ("robust", "robust-nominal")  # with and without the physics prior
PRIOR_PRESET = "all"


def prior_name(policy: str, task: str) -> str:
    """The name of the other-task result of ``policy`` on ``task`` (a key of PRIOR_TASKS)."""
    return f"evaluate/{policy}_belief_{PRIOR_PRESET}_{task}"


#: robust beyond its prior (docs/robust-prior.md): robust (a plan chosen in the wide prior)
#: against robust-narrow (the single plan before it), in every world of the robustness suite
#: (in and out of robust's prior) and on the tails of the other tasks under --randomize all, on
#: the reporting seeds, read once after robust's tuning ended (on the tuning and validation
#: seeds)
PRIOR_EVIDENCE = "robust_prior/"  # prefix of its results
PRIOR_EVIDENCE_SEED = HELD_OUT_SEED
PRIOR_EVIDENCE_EPISODES = 50  # a cell: enough to read a p90 and a worst case
PRIOR_EVIDENCE_POLICIES = ("robust", "robust-narrow")  # after, before
PRIOR_EVIDENCE_PRESETS = (  # the in-prior presets, then the worlds outside the prior
    ("nominal", "floor", "contact", "com", "all")
    + ("com_5cm", "com_8cm", "contact_0.1", "contact_0.7", "floor_0.15", "floor_0.6")
    + ("actuation_2x",)
)
PRIOR_EVIDENCE_WORLDS = f"{PRIOR_EVIDENCE}worlds"


def prior_evidence_tail(policy: str, task: str) -> str:
    """The name of the tail result of ``policy`` on ``task`` (a key of PRIOR_TASKS)."""
    return f"{PRIOR_EVIDENCE}{policy}_{task}"


def _prior_evidence() -> tuple[Result, ...]:
    """The robustness record of both policies and one ``evaluate`` per policy and tail task."""
    worlds = Result(
        PRIOR_EVIDENCE_WORLDS,
        ("robustness", "--presets", ",".join(PRIOR_EVIDENCE_PRESETS))
        + ("--policies", ",".join(PRIOR_EVIDENCE_POLICIES))
        + ("--episodes", str(PRIOR_EVIDENCE_EPISODES), "--seed", str(PRIOR_EVIDENCE_SEED))
        + ("--workers", "1", "--json", "--no-plot", "--no-progress"),
        slow=True,
    )
    tails = tuple(
        Result(
            prior_evidence_tail(p, task),
            ("evaluate", "--policy", p, "--episodes", str(PRIOR_EVIDENCE_EPISODES), "--json")
            + (*opts, "--randomize", PRIOR_PRESET, "--seed", str(PRIOR_EVIDENCE_SEED)),
            slow=True,
        )
        for task, opts in PRIOR_TASKS.items()
        for p in PRIOR_EVIDENCE_POLICIES
    )
    return (worlds, *tails)


MANIFEST: tuple[Result, ...] = (
    Result("compare", ("compare", "--episodes", str(EPISODES), "--json", "--no-plot")),
    Result(  # the arena's default task, nominal and randomized: the profile figure
        "compare_arena",
        ("compare", "--tasks", "default", "--randomize", "nominal,all")
        + ("--episodes", str(EPISODES), "--seed", str(HELD_OUT_SEED), "--json", "--no-plot"),
    ),
    *(_evaluate(p) for p in DEFAULT_PLANNERS),
    *(_evaluate(p, "true") for p in SENSING_PLANNERS),
    _evaluate("robust", "belief", f"seed{HELD_OUT_SEED}", "--seed", str(HELD_OUT_SEED)),
    *(
        _evaluate(p, "belief", shape, "--shape", shape)
        for shape in ("triangle", "z_shape")
        for p in SHAPE_PLANNERS
    ),
    *(_evaluate("robust", "true", shape, "--shape", shape) for shape in ("triangle", "z_shape")),
    *(
        _evaluate(p, "belief", v, *o)
        for v, o in TASK_VARIANTS.items()
        for p in ("analytic", "robust")
    ),
    *(
        _evaluate(p, "belief", v, *o, episodes=TAIL_EPISODES)
        for p, v, o in (
            ("robust", f"{TAIL_EPISODES}ep", ()),
            ("robust-point", f"{TAIL_EPISODES}ep", ()),
            ("robust", f"triangle_{TAIL_EPISODES}ep", ("--shape", "triangle")),
            ("robust", f"z_shape_{TAIL_EPISODES}ep", ("--shape", "z_shape")),
        )
    ),
    *(
        _evaluate(
            p,
            "belief",
            f"{PRIOR_PRESET}_{task}",
            *opts,
            "--randomize",
            PRIOR_PRESET,
            "--seed",
            str(HELD_OUT_SEED),
        )
        for task, opts in PRIOR_TASKS.items()
        for p in PRIOR_POLICIES
    ),
    _transfer("default", "default", TRANSFER_POLICIES),
    _transfer("triangle", "triangle", TRANSFER_POLICIES),
    # on two workers: its quasi-static episodes are the longest of the transfer runs
    _transfer("z_shape", "z_shape", TRANSFER_POLICIES, workers=2),
    _transfer("ablations", "default,triangle", TRANSFER_ABLATIONS, workers=2),
    *(_transfer_model(t, t, TRANSFER_POLICIES) for t in ("default", "triangle", "z_shape")),
    _transfer_model("ablations", "default,triangle", TRANSFER_ABLATIONS),
    _evaluate("world-model", slow=True),  # ~0.5 s per decision: about 8 minutes
    # the paper's experiments in simulation: results.json, results.md and the figures beside them
    Result(
        "reproduction",
        ("reproduce", "--out", "docs/reproduction", "--seed", "0", "--workers", "2"),
        slow=True,
        writes="docs/reproduction/results.json",
    ),
    # The robustness table (docs/robustness/README.md), on the reporting seeds: every
    # policy but world-model (compare's SLOW: ~40 s an episode), 20 seeds, every preset
    Result(
        "robustness",
        (
            "robustness",
            "--seed",
            str(HELD_OUT_SEED),
            "--json",
            "--out",
            "docs/robustness",
            "--no-progress",
        ),
        slow=True,
    ),
    *_prior_evidence(),
)
_BY_NAME = {r.name: r for r in MANIFEST}
assert len(_BY_NAME) == len(MANIFEST), "two results share a name"


def names() -> list[str]:
    """Every result's name, in manifest order."""
    return list(_BY_NAME)


def get(name: str) -> Result:
    """The result called ``name`` (ValueError naming the known ones)."""
    if name not in _BY_NAME:
        raise ValueError(f"unknown result {name!r}; known: {names()}")
    return _BY_NAME[name]


def select(patterns: Sequence[str] | None) -> list[Result]:
    """The results matching any of ``patterns`` (names or shell globs, e.g. ``evaluate/robust*``;
    none: all), slow ones last; ValueError for a pattern that matches nothing."""
    if not patterns:
        chosen = list(MANIFEST)
    else:
        chosen = []
        for pattern in patterns:
            hits = [r for r in MANIFEST if fnmatch.fnmatchcase(r.name, pattern)]
            if not hits:
                raise ValueError(f"no result matches {pattern!r}; known: {names()}")
            chosen += [r for r in hits if r not in chosen]
    return sorted(chosen, key=lambda r: r.slow)


def load(name: str, root: Path | str = ROOT, cache: dict[str, Any] | None = None) -> dict[str, Any]:
    """The stored record of result ``name`` (``command``, ``version``, ``commit``, ``date``,
    ``output``); :class:`MissingResult` if its file is not there."""
    if cache is not None and name in cache:
        return cache[name]
    result = get(name)
    file = Path(root) / result.path
    if not file.is_file():
        raise MissingResult(
            f"{result.path} is missing: run sensorless-push report --run {name} "
            f"(it runs {result.command})"
        )
    record = json.loads(file.read_text())
    if cache is not None:
        cache[name] = record
    return record


def all_paths(results: Iterable[Result] = MANIFEST) -> list[Path]:
    """The JSON files of ``results``, relative to the repository."""
    return [r.path for r in results]
