"""``sensorless-push compare``, the arena: robust and learned rows with rliable's statistics,
the same JSON on 1 and 2 workers, and one-line errors (bad policy, missing extra)."""

from __future__ import annotations

import json
import sys

import pytest

pytest.importorskip("rliable")
pytest.importorskip("stable_baselines3")

from experiments import compare as C  # noqa: E402
from sensorless_push import cli  # noqa: E402

QUICK = ("--tasks", "default", "--observations", "belief", "--no-plot", "--json", "--reps", "50")


def _json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict:
    assert cli.main(["compare", *argv]) == 0
    return json.loads(capsys.readouterr().out)


def _untimed(doc: dict) -> dict:
    for row in doc["rows"]:
        row.pop("wall_s")
    return doc


def test_robust_and_learned_rows_have_iqm_profiles_and_improvement(capsys) -> None:
    doc = _json(capsys, "--episodes", "2", "--policies", "robust,learned", *QUICK)
    robust, learned = doc["rows"]
    assert (robust["agent"], robust["kind"], robust["training_runs"]) == ("robust", "planner", [])
    assert (learned["agent"], learned["kind"]) == ("learned", "learned")
    assert learned["training_runs"] == [{"training_seed": 0, "agent": "learned"}]
    assert learned["per_episode"]["training_seed"] == [0, 0]
    for row in doc["rows"]:
        errors = row["per_episode"]["final_error_m"]
        q = row["iqm"]["final_error_m"]
        assert len(errors) == 2 and min(errors) <= q["lo"] <= q["point"] <= q["hi"] <= max(errors)
        assert len(row["profile"]["share"]) == len(doc["statistics"]["taus_m"])
        assert (row["randomize"], row["physics"]) == ("nominal", "pymunk")
    (imp,) = doc["improvement"]
    assert (imp["agent"], imp["best_planner"], imp["training_seeds"]) == ("learned", "robust", 1)
    assert 0.0 <= imp["probability"]["point"] <= 1.0
    assert doc["statistics"]["reps"] == 50


def test_one_and_two_workers_write_the_same_json(capsys) -> None:
    argv = ("--episodes", "2", "--policies", "analytic,random,learned", "--randomize",
            "nominal,all", *QUICK)  # fmt: skip
    one = _json(capsys, *argv, "--workers", "1")
    two = _json(capsys, *argv, "--workers", "2")
    assert [(r["randomize"], r["agent"]) for r in one["rows"]] == [
        (w, a) for w in ("nominal", "all") for a in ("analytic", "random", "learned")
    ]
    assert _untimed(two) == _untimed(one)
    nominal, randomized = one["rows"][0], one["rows"][3]  # analytic in two worlds, same seeds
    assert nominal["per_episode"] != randomized["per_episode"]


def test_the_default_policies_are_every_planner_but_the_slow_ones_and_learned() -> None:
    names = C.default_policies()
    assert {"robust", "robust-point", "particles", "calibrated", "learned"} <= set(names)
    assert "world-model" not in names and names[-1] == "random"
    assert not set(names) & {"learned-true", "learned-multi", "learned-multi-true"}


def test_a_named_agent_runs_only_with_its_observation() -> None:
    assert C.cell_policy("learned-true", "box", "belief") is None
    assert C.cell_policy("learned-true", "box", "true")[0] == "learned-true"
    assert C.cell_policy("learned", "triangle", "belief")[0] == "learned-multi"


def test_a_bad_policy_or_world_is_one_line_and_exit_2(capsys) -> None:
    for bad, named in (
        (["--policies", "robust,nope"], "unknown policy 'nope'"),
        (["--randomize", "nominal,everything"], "randomize must be among"),
        (["--physics", "bullet"], "physics must be among"),
        (["--reps", "0"], "--reps must be at least 1, got 0"),
    ):
        assert cli.main(["compare", "--episodes", "1", "--no-plot", *bad]) == 2
        err = capsys.readouterr().err
        assert err.startswith("sensorless-push: error: ") and named in err
        assert err.count("\n") == 1


def test_without_the_arena_extra_compare_says_so_in_one_line(monkeypatch, capsys) -> None:
    for name in ("rliable", "rliable.library", "rliable.metrics"):
        monkeypatch.setitem(sys.modules, name, None)  # as on an install without rliable
    argv = ["compare", "--episodes", "1", "--policies", "analytic", "--no-plot", "--json"]
    assert cli.main(argv) == 2
    out = capsys.readouterr()
    assert out.err == 'sensorless-push compare needs the arena extra: pip install -e ".[arena]"\n'
    assert out.out == ""
