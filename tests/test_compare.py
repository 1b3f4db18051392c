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
        # IQM of two runs trims nothing: their mean; the bootstrap's resamples are {a, a}, {a, b},
        # {b, b}, so its 2.5 and 97.5 percentiles over 50 resamples are the two errors
        assert len(errors) == 2 and q["point"] == pytest.approx(sum(errors) / 2)
        assert (q["lo"], q["hi"]) == pytest.approx((min(errors), max(errors)))
        assert len(row["profile"]["share"]) == len(doc["statistics"]["taus_m"])
        assert (row["randomize"], row["physics"]) == ("nominal", "pymunk")
    (imp,) = doc["improvement"]
    assert (imp["agent"], imp["best_planner"], imp["training_seeds"]) == ("learned", "robust", 1)
    xs, ys = learned["per_episode"]["final_error_m"], robust["per_episode"]["final_error_m"]
    by_hand = sum((x < y) + 0.5 * (x == y) for x in xs for y in ys) / (len(xs) * len(ys))
    assert imp["probability"]["point"] == pytest.approx(by_hand)  # P(learned ends closer)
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
    # a shipped agent trained on the box alone has no cell on another shape (its seeds neither)
    assert C.cell_policy("learned-true", "triangle", "true") is None
    assert C.cell_policy("learned-calibrated@seed1", "z_shape", "belief") is None
    assert C.cell_policy("learned-calibrated", "box", "belief")[0] == "learned-calibrated"


def test_a_bad_policy_or_world_is_one_line_and_exit_2(capsys) -> None:
    for bad, named in (
        (["--policies", "robust,nope"], "unknown policy 'nope'"),
        (["--randomize", "nominal,everything"], "randomize must be among"),
        (["--physics", "bullet"], "physics must be among"),
        (["--reps", "0"], "--reps: must be at least 1, got 0"),
    ):
        assert cli.main(["compare", "--episodes", "1", "--no-plot", *bad]) == 2
        err = capsys.readouterr().err
        assert err.startswith("sensorless-push") and named in err
        assert err.count("\n") == 1


def test_without_the_arena_extra_compare_says_so_in_one_line(monkeypatch, capsys) -> None:
    for name in ("rliable", "rliable.library", "rliable.metrics"):
        monkeypatch.setitem(sys.modules, name, None)  # as on an install without rliable
    argv = ["compare", "--episodes", "1", "--policies", "analytic", "--no-plot", "--json"]
    assert cli.main(argv) == 2
    out = capsys.readouterr()
    assert out.err == 'sensorless-push compare needs the arena extra: pip install -e ".[arena]"\n'
    assert out.out == ""


# ------------------------------------------------------------ multi-seed agents pool seeds
@pytest.fixture(scope="module")
def seed_runs(tmp_path_factory):
    """Two seed<S>/ runs of a tiny residual on robust-nominal (seed 1's weights perturbed, so
    the seeds act differently), as train.py --seeds writes them."""
    import shutil

    import torch
    import yaml
    from stable_baselines3 import PPO

    from agents.training import train

    root = tmp_path_factory.mktemp("trials")
    run = train(["--algo", "ppo", "--residual", "robust-nominal", "--timesteps", "32",
                 "--out", str(root / "seed0"), "--eval-freq", "32", "--eval-episodes", "1",
                 "--n-envs", "1", "--no-progress", "--no-analytic", "-params", "n_steps:32",
                 "batch_size:32", "n_epochs:1"])  # fmt: skip
    shutil.copytree(run, root / "seed1", ignore=shutil.ignore_patterns("tb", "checkpoints"))
    cfg = yaml.safe_load((root / "seed1" / "config.yml").read_text())
    cfg["seed"] = 1
    (root / "seed1" / "config.yml").write_text(yaml.safe_dump(cfg, sort_keys=False))
    model = PPO.load(root / "seed1" / "model.zip", device="cpu")
    with torch.no_grad():
        model.policy.action_net.bias.fill_(0.5)  # another residual: another seed's behaviour
    model.save(root / "seed1" / "model.zip")
    return root


def test_a_folder_of_seed_runs_is_one_row_whose_runs_are_its_seeds(seed_runs):
    from experiments import arena_stats

    kw = {"tasks": ["default"], "observations": ["belief"], "episodes": 2, "progress": False}
    assert C.training_runs(str(seed_runs)) == [
        (0, str(seed_runs / "seed0" / "model.zip")), (1, str(seed_runs / "seed1" / "model.zip"))
    ]  # fmt: skip
    best = C.training_runs(str(seed_runs / "best_model.zip"))
    assert [name for _, name in best] == [str(seed_runs / f"seed{s}" / "best_model.zip")
                                          for s in (0, 1)]  # fmt: skip
    (row,) = C.compare(policies=[str(seed_runs)], **kw)
    assert (row["kind"], row["episodes"]) == ("learned", 2)
    assert [r["training_seed"] for r in row["training_runs"]] == [0, 1]
    assert row["per_episode"]["training_seed"] == [0, 0, 1, 1]
    alone = [C.compare(policies=[str(seed_runs / f"seed{s}")], **kw)[0] for s in (0, 1)]
    pooled = row["per_episode"]["final_error_m"]
    assert pooled == [e for r in alone for e in r["per_episode"]["final_error_m"]]
    assert pooled[:2] != pooled[2:]  # the seeds differ: the row holds both
    doc = arena_stats.with_statistics([row], reps=50)
    (out,) = doc["rows"]
    assert [s["training_seed"] for s in out["iqm_per_seed"]] == [0, 1]
    for s, r in zip(out["iqm_per_seed"], alone, strict=True):
        assert s["final_error_m"] == arena_stats.iqm(r["per_episode"]["final_error_m"], reps=50)
    assert "| 2 seeds x 2 ep |" in arena_stats.format_iqm(doc)


def test_installed_planner_information_agents_are_default_and_not_learned(
    seed_runs, tmp_path, monkeypatch
):
    import shutil

    from agents import pretrained, ship
    from baselines import registry

    shipped = "robust+residual" in pretrained.available()
    assert ("robust+residual" in C.default_policies()) == shipped
    folder = tmp_path / "pretrained"
    folder.mkdir()
    for f in ("learned.zip", "learned.yml"):  # the plain agent of the box, beside the hybrid
        shutil.copy(pretrained.PRETRAINED_DIR / f, folder / f)
    ship.ship_seeds(seed_runs, "robust+residual", folder=folder)
    monkeypatch.setattr(pretrained, "PRETRAINED_DIR", folder)
    pretrained.config_of.cache_clear()
    try:
        monkeypatch.setitem(registry._REGISTRY, "robust+residual", pretrained.spec_of(
            "robust+residual"))  # fmt: skip
        names = C.default_policies()
        assert names.index("learned") < names.index("robust+residual") < names.index("random")
        assert C.learned_agent_for("box", "belief") == "learned"  # never the hybrid
        assert [s for s, _ in C.training_runs("robust+residual")] == [0, 1]
        label, units = C.cell_units(C.TASKS["default"], "belief", "robust+residual", 1, 0)
        assert label == "robust+residual" and len(units) == 2  # one episode per seed
    finally:
        pretrained.config_of.cache_clear()


def _shown_row(policy: str, observation: str, episodes: int) -> dict:
    cell = {"mean": 0.1, "lo": 0.05, "hi": 0.2}
    path = [[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]]
    return {
        "task": "default", "observation": observation, "randomize": "nominal",
        "physics": "pymunk", "policy": policy, "agent": policy, "episodes": episodes,
        "seeds": list(range(episodes)),
        "summary": {"final_error_m": cell, "mean_lateral_error_m": cell},
        "example": {"path_xy": path, "true_xy": path, "final_error_m": 0.1},
    }  # fmt: skip


@pytest.mark.parametrize("episodes", [1, 20])
def test_the_figure_keeps_its_legend_inside_and_counts_episodes_in_words(episodes) -> None:
    from experiments.compare_view import figure

    policies = [f"policy-with-a-long-name-{k}" for k in range(13)]
    rows = [_shown_row(p, o, episodes) for o in ("belief", "true") for p in policies]
    fig = figure(rows)
    fig.canvas.draw()
    box = fig.legends[0].get_window_extent()
    page = fig.bbox
    assert page.x0 <= box.x0 and box.x1 <= page.x1 and page.y0 <= box.y0 and box.y1 <= page.y1
    for ax in fig.axes[:2]:  # the bars stay below the legend
        assert ax.get_tightbbox().y1 <= box.y0 + 1
    word = "1 episode" if episodes == 1 else "20 episodes"
    assert fig.axes[0].get_title().endswith(word)


def test_learned_stands_for_the_newest_agent_of_fewest_shapes(monkeypatch):
    """With the true pose on the box, ``learned`` is the newest box-only agent; listing the
    agents the other way round changes which one (so the rule, not the names' order, decides)."""
    from agents import pretrained

    fits = [n for n in pretrained.available() if pretrained.trained_for(n) == (("box",), "true")]
    assert len(fits) >= 2, fits  # learned-true and learned-model-true ship
    order = list(pretrained.AGENTS)
    newest = max(fits, key=order.index)
    assert C.learned_agent_for("box", "true") == newest
    monkeypatch.setattr(pretrained, "AGENTS", dict(reversed(pretrained.AGENTS.items())))
    assert C.learned_agent_for("box", "true") == min(fits, key=order.index)
