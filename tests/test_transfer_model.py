"""The model world's transfer: ``compare --physics model`` runs a planner in the model world
(the rows say so and are that world's episodes), a policy whose env the model world cannot
give is refused in one line, and the rendered table refuses worlds that ran other seeds."""

from __future__ import annotations

import json
from typing import Any

import pytest
from compare_rows import compare_row

from baselines import registry
from baselines.registry import PolicySpec
from experiments import compare as C
from experiments.evaluation import evaluate
from experiments.report import model_world as MW
from push_env.seeds import VALIDATION
from sensorless_push import cli

SEED = VALIDATION.start


def test_compare_runs_a_planner_in_the_model_world_and_its_rows_say_so(capsys) -> None:
    argv = ["compare", "--tasks", "default", "--observations", "belief", "--policies"]
    argv += ["analytic", "--physics", "pymunk,model", "--episodes", "1", "--seed", str(SEED)]
    assert cli.main([*argv, "--json", "--no-plot", "--reps", "20"]) == 0
    pymunk, model = json.loads(capsys.readouterr().out)["rows"]
    assert (pymunk["physics"], model["physics"]) == ("pymunk", "model")
    assert pymunk["seeds"] == model["seeds"] == [SEED, SEED]
    # the model row is the model world's episode (not pymunk's under another label)
    spec = registry.make("analytic")
    (direct,) = evaluate(
        lambda env: spec.build(env.unwrapped.task),
        spec.env_kwargs(physics="model"),
        episodes=1,
        seed=SEED,
        progress=False,
    )
    assert model["per_episode"]["final_error_m"] == [pytest.approx(direct.final_error_m)]
    assert model["per_episode"]["final_error_m"] != pymunk["per_episode"]["final_error_m"]


def test_a_policy_the_model_world_cannot_drive_is_refused_in_one_line() -> None:
    drives = {"transit": "unicycle"}
    spec = PolicySpec("test-unicycle", "drives its robot", lambda task: None, drives)
    registry.register(spec, replace=True)
    try:
        C.check_names(["belief"], ["test-unicycle"], physics=("pymunk",))  # pymunk drives it
        with pytest.raises(ValueError) as err:
            C.compare(["default"], ["belief"], ["test-unicycle"], episodes=1, physics=("model",))
    finally:
        registry._REGISTRY.pop("test-unicycle")
    msg = str(err.value)
    assert "\n" not in msg
    assert msg.startswith("policy 'test-unicycle' cannot run with physics 'model': transit=")


# --- the rendered table ---------------------------------------------------------------------
def _row(task: str, agent: str, world: str, finals: list[float], seed: int = SEED) -> dict:
    return compare_row(task, agent, world, finals, seed)


class _Results:
    """What the renderer reads of :class:`experiments.report.tables.Results`: one result."""

    def __init__(self, rows: list[dict[str, Any]]) -> None:
        self.rows = rows

    def record(self, name: str) -> dict[str, Any]:
        assert name == "transfer_model/default"
        command = "sensorless-push compare --physics pymunk,model"
        return {"command": command, "output": {"rows": self.rows}}

    def output(self, name: str) -> dict[str, Any]:
        return self.record(name)["output"]


ROWS = [
    _row("default", "robust", "pymunk", [0.01, 0.02, 0.03]),
    _row("default", "robust", "model", [0.01, 0.02, 0.05]),
    _row("default", "analytic", "pymunk", [0.6, 0.7, 0.8]),
    _row("default", "analytic", "model", [0.2, 0.3, 0.4]),
    _row("default", "particles", "pymunk", [0.02] * 3),
    _row("default", "particles", "model", [0.004] * 3),
]


def test_the_table_names_its_seed_block_and_reads_the_ratios() -> None:
    text = MW.transfer_table(_Results(ROWS), ["transfer_model/default"])
    assert "seeds 10000-10002 (validation block)" in text
    assert "| `robust` | default | 0.020 / 0.028 | 0.020 / 0.044 |" in text
    assert text.rstrip().endswith("| 0.2x |")  # particles: 0.004 / 0.02
    v = MW.transfer_verdicts(ROWS)
    assert v == {
        "agrees": [("robust", "default"), ("analytic", "default")],  # analytic: both fail
        "optimistic": [("particles", "default")],
        "pessimistic": [],
    }


@pytest.mark.parametrize(
    "bad",
    [
        _row("default", "robust", "model", [0.01, 0.02, 0.05], seed=SEED + 1),  # other seeds
        _row("default", "robust", "model", [0.01, 0.02]),  # fewer episodes
    ],
)
def test_the_table_refuses_worlds_that_ran_other_seeds(bad: dict) -> None:
    rows = [bad if (r["agent"], r["physics"]) == ("robust", "model") else r for r in ROWS]
    with pytest.raises(ValueError, match="robust on default ran seeds .* in pymunk but"):
        MW.transfer_table(_Results(rows), ["transfer_model/default"])


class _Source:
    """The one-push record as :meth:`experiments.report.tables.Results.source` gives it."""

    def __init__(self, std: list[float]) -> None:
        self.doc = {"noise_refit": {"seed": 1, "pushes": 400, "std": std}}

    def source(self, path: str) -> dict[str, Any]:
        assert path == MW.ONE_PUSH
        return self.doc


def test_the_noise_sentence_says_when_the_constant_is_no_longer_what_the_model_measures() -> None:
    from push_env.model_world import MODEL_ERROR_STD

    same = MW.noise_sentence(_Source([float(x) for x in MODEL_ERROR_STD]))
    assert "gives again" in same and "stale" not in same
    moved = MW.noise_sentence(_Source([float(x) * 1.1 for x in MODEL_ERROR_STD]))
    assert moved.endswith("the constant is stale")
