"""``sensorless-push robustness``: its document's structure, the same JSON on any backend and
worker count, its defaults and errors, and the report section rendered from it."""

from __future__ import annotations

import json
import sys
import time

import numpy as np
import pytest

import agents.pretrained  # noqa: F401  (registers the learned policies)
from baselines import registry
from experiments.compare import SLOW
from experiments.evaluation import SUCCESS_M, evaluate_spec
from experiments.report import robustness as report
from experiments.robustness import (
    NOMINAL,
    QUICK,
    Setup,
    all_presets,
    default_policies,
    robustness,
    untimed,
)
from push_env.randomize import PRESETS
from sensorless_push import cli
from sensorless_push.commands.robustness import add_parser, setup_of

SMALL = ("--policies", "analytic,random", "--presets", "nominal,actuation", "--episodes", "2")


def _json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict:
    assert cli.main(["robustness", *argv, "--json", "--no-plot", "--no-progress"]) == 0
    return json.loads(capsys.readouterr().out)


def _parse(*argv: str):
    import argparse

    p = argparse.ArgumentParser()
    add_parser(p.add_subparsers())
    return p.parse_args(["robustness", *argv])


def test_the_document_keeps_every_episode_and_its_statistics(capsys):
    doc = _json(capsys, *SMALL, "--seed", "7")
    assert doc["policies"] == ["analytic", "random"] and doc["presets"] == ["nominal", "actuation"]
    assert doc["randomize"] == {"nominal": {}, "actuation": PRESETS["actuation"]}
    assert doc["seeds"] == [7, 8] and doc["observation"] == "belief" and not doc["quick"]
    assert [(r["policy"], r["preset"]) for r in doc["rows"]] == [
        ("analytic", "nominal"),
        ("analytic", "actuation"),
        ("random", "nominal"),
        ("random", "actuation"),
    ]
    for row in doc["rows"]:
        final = np.array([e["final_error_m"] for e in row["episodes"]])
        assert [e["seed"] for e in row["episodes"]] == [7, 8]
        s = row["summary"]
        assert s["final_error_median_m"] == pytest.approx(np.median(final))
        assert s["final_error_p90_m"] == pytest.approx(np.percentile(final, 90))
        assert s["final_error_mean_m"] == pytest.approx(final.mean())
        # the intervals, computed here by their formulas: the bootstrap of the mean of two
        # episodes (BCa is undefined for two values; the percentile interval of the resampled
        # means min, mean, max, each at least 25 % likely, is [min, max]; zero width when the
        # errors are equal) and Wilson's score interval of the success rate
        from scipy.stats import norm

        n = len(final)
        assert n == 2
        ci = (final.min(), final.max())
        assert s["final_error_ci95_m"] == pytest.approx(ci, rel=1e-9, abs=1e-12)
        rate, z = np.mean(final <= SUCCESS_M), norm.ppf(0.975)
        centre = rate + z * z / (2 * n)
        spread = z * np.sqrt(rate * (1 - rate) / n + z * z / (4 * n * n))
        wilson = ((centre - spread) / (1 + z * z / n), (centre + spread) / (1 + z * z / n))
        assert s["success_rate"] == rate
        assert s["success_ci95"] == pytest.approx(wilson, rel=1e-9, abs=1e-12)
    assert set(doc["run"]) >= {"backend", "workers", "wall_s", "episode_wall_s"}
    assert doc["command"].startswith("sensorless-push robustness --policies analytic,random")
    assert doc["training"] == {}  # planners: no training seeds
    # actuation errors are no part of robust's prior (computed: push_env.prior_check)
    assert doc["inside_prior"]["nominal"] == {"inside": True, "outside": []}
    assert not doc["inside_prior"]["actuation"]["inside"]
    assert [r["inside_prior"] for r in doc["rows"]] == [True, False, True, False]


def test_the_document_names_a_shipped_agents_training_seeds():
    """A multi-seed agent runs as its median seed; the JSON says which, and all of them."""
    name = "learned-calibrated"
    cfg = agents.pretrained.config_of(name)
    doc = robustness(Setup((name,), (NOMINAL,), episodes=1, seed=1000), progress=False)
    assert doc["training"][name] == {
        "model": "learned_calibrated.zip",
        "training_seeds": [s["seed"] for s in cfg["seeds"]],
        "shipped_seed": cfg["median_seed"],
    }
    assert doc["training"][name]["shipped_seed"] in doc["training"][name]["training_seeds"]


def test_a_randomized_world_differs_from_nominal_on_the_same_seeds(capsys):
    """The same sensorless plan (analytic pushes the same contacts whatever the world) ends
    elsewhere in each seed's randomized world: the preset really reaches the world."""
    doc = _json(capsys, "--policies", "analytic", "--presets", "nominal,com", "--episodes", "3")
    nominal, com = ([e["final_error_m"] for e in r["episodes"]] for r in doc["rows"])
    assert all(abs(a - b) > 1e-3 for a, b in zip(nominal, com, strict=True))


def test_one_and_two_workers_write_the_same_json(capsys):
    one = _json(capsys, *SMALL, "--workers", "1")
    two = _json(capsys, *SMALL, "--workers", "2")
    assert two["run"]["workers"] == 2
    assert untimed(one) == untimed(two)


def test_the_nominal_cell_is_what_evaluate_measures():
    """A nominal cell is the evaluate run of the same policy and seeds (one episode layer)."""
    setup = Setup(("analytic",), (NOMINAL, "floor"), episodes=2, seed=1000)
    doc = robustness(setup, progress=False)
    ev = evaluate_spec("analytic", registry.make("analytic"), {}, episodes=2, seed=1000,
                       progress=False)  # fmt: skip
    want = [e["final_error_m"] for e in ev["episodes"]]
    assert [e["final_error_m"] for e in doc["rows"][0]["episodes"]] == want
    assert [e["final_error_m"] for e in doc["rows"][1]["episodes"]] != want


def test_quick_and_the_defaults_say_what_runs():
    quick = setup_of(_parse("--quick"))
    assert quick.policies == QUICK.policies and quick.episodes == QUICK.episodes
    assert quick.presets == tuple(all_presets()) == (NOMINAL, *PRESETS)
    full = setup_of(_parse())
    assert full.policies == tuple(default_policies()) and full.episodes == 20
    assert set(full.policies) <= set(registry.installed())
    # the planners all run but the arena's slow ones; a shipped agent only with the
    # observation it was trained for
    planners = [n for n in registry.names() if registry.make(n).extra is None]
    assert set(planners) - set(full.policies) == set(SLOW)
    if "learned-true" in registry.installed():
        assert "learned-true" not in full.policies
        assert "learned-true" in default_policies(observation="true")
        assert "learned" in full.policies


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (("--presets", "nominal,windy"), "unknown preset 'windy'"),
        (("--policies", "analytic,nope"), "unknown policy 'nope'"),
        (("--episodes", "0"), "--episodes: must be at least 1"),
        (("--shape", "[[0,0],[1,0]]"), "shape"),
    ],
)
def test_bad_options_are_one_line_and_exit_2(capsys, argv, message):
    assert cli.main(["robustness", *argv, "--no-progress"]) == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and message in err and "Traceback" not in err


def test_a_policy_needing_the_true_pose_is_refused_sensorless(capsys):
    if "learned-true" not in registry.installed():
        pytest.skip("the shipped agents need the rl extra")  # pragma: no cover
    assert cli.main(["robustness", "--policies", "learned-true", "--no-progress"]) == 2
    assert "needs observation 'true'" in capsys.readouterr().err


def test_files_table_and_figure(tmp_path, capsys):
    out = tmp_path / "rob"
    argv = ["robustness", "--policies", "analytic", "--presets", "nominal,patches"]
    assert cli.main([*argv, "--episodes", "1", "--out", str(out), "--no-progress"]) == 0
    doc = json.loads((out / "robustness.json").read_text())
    md = (out / "robustness.md").read_text()
    assert md == report.markdown(doc, "robustness.png")
    assert "| `analytic` |" in md and "patches" in md
    assert (out / "robustness.png").read_bytes()[:4] == b"\x89PNG"
    assert "| policy | nominal | patches |" in capsys.readouterr().out


def test_the_report_section_says_a_quick_run_is_one():
    doc = {
        "command": "sensorless-push robustness --quick",
        "quick": True,
        "policies": ["analytic"],
        "presets": ["nominal"],
        "randomize": {"nominal": {}},
        "task": {},
        "observation": "belief",
        "episodes": 1,
        "seeds": [1000, 1000],
        "success_m": SUCCESS_M,
        "interval": "Student t",
        "rows": [],
    }
    text = report.provenance(doc, "sensorless-push robustness")
    assert "**This is a `--quick` run**" in text and "reporting seeds" in text
    assert "This is a `--quick` run" not in report.provenance({**doc, "quick": False})


@pytest.fixture(scope="module")
def local_ray():
    """A local Ray for this module's tests (started once, shut down after)."""
    ray = pytest.importorskip("ray")
    t0 = time.perf_counter()
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    print(f"ray.init: {time.perf_counter() - t0:.1f} s", file=sys.stderr)
    yield ray
    ray.shutdown()


def test_ray_writes_the_local_json(local_ray, capsys):
    local = _json(capsys, *SMALL, "--workers", "1")
    on_ray = _json(capsys, *SMALL, "--backend", "ray", "--workers", "2")
    assert on_ray["run"]["backend"] == "ray"
    assert untimed(on_ray) == untimed(local)


@pytest.mark.slow
def test_quick_writes_every_world_for_its_policies(tmp_path, capsys):
    doc = _json(capsys, "--quick", "--out", str(tmp_path))
    assert doc["quick"] and doc["policies"] == list(QUICK.policies)
    assert len(doc["rows"]) == len(QUICK.policies) * len(all_presets())
    assert all(len(r["episodes"]) == QUICK.episodes for r in doc["rows"])


def test_the_contact_study_sees_one_plan_in_worlds_that_differ():
    """studies.contact_study.study's premise, on two tuning seeds: sensorless, robust pushes the
    same plan whatever the world drew, so where it ends follows the world."""
    from studies.contact_study.study import open_loop

    a, b = open_loop(seeds=(0, 1))
    assert a["plan"] == b["plan"]
    assert abs(a["contact_friction"] - b["contact_friction"]) > 0.05
    assert a["final_error_m"] != b["final_error_m"]


def test_the_end_study_measures_the_truth_the_belief_and_the_particles():
    """studies/end_bias on one tuning seed: the truth's offset is the final error, and
    without a prior the particles' mean is the only world's (one world, one range end)."""
    from studies.end_bias.study import end_offsets

    (row,) = end_offsets("robust-point", seeds=(0,))
    assert np.hypot(*row["truth_m"]) == pytest.approx(row["final_error_m"], abs=1e-9)
    assert row["worlds_along_m"] == [row["particles_m"][0]]
    (prior,) = end_offsets(({}, {}), seeds=(0,))
    assert len(prior["worlds_along_m"]) == registry.PRIOR.n_variants  # the shipped prior's
    assert min(prior["worlds_along_m"]) < prior["particles_m"][0] < max(prior["worlds_along_m"])
