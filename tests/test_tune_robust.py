"""studies/tune_robust: the replay is the planner's episode, the sample and the score."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from baselines import registry
from push_env.rollout import run_episode
from studies.tune_robust import study as tune_robust


def test_candidates_are_distinct_and_start_with_the_shipped_settings() -> None:
    cands = tune_robust.candidates(12)
    assert cands[0].name == "shipped" and cands[0].settings == () and cands[0].prior == ()
    keys = {(c.settings, c.prior) for c in cands}
    assert len(keys) == 12
    base = tune_robust.BASE_SETTINGS, tune_robust.BASE_PRIOR
    for c in cands[1:]:
        s = replace(base[0], **dict(c.settings))
        p = replace(base[1], **dict(c.prior))
        assert (s, p) != base
        assert p.com_offset == base[1].com_offset  # the prior's ranges are not tuned
        assert (p.contact_friction, p.floor_friction) == (
            base[1].contact_friction,
            base[1].floor_friction,
        )
    assert [c.name for c in tune_robust.candidates(12)] == [c.name for c in cands]  # seeded


def test_score_is_the_worst_target_ratio() -> None:
    cells = {
        tune_robust.cell_name(*k): {"median_m": 0.01, "p90_m": 0.02} for k in tune_robust.CELLS
    }
    cells["com"] = {"median_m": 0.036, "p90_m": 0.04}  # 1.2x its median bound of 0.03
    worst, mean = tune_robust.score(cells)
    assert worst == pytest.approx(1.2)
    assert mean < worst
    cells["z_shape/all"] = {"median_m": 0.12, "p90_m": 9.0}  # 1.5x; the Z has no p90 bound
    assert tune_robust.score(cells)[0] == pytest.approx(1.5)
    assert {"triangle/all median", "z_shape/all median"} <= set(tune_robust.ratios(cells))
    assert tune_robust.score(cells, tasks=("default",))[0] == pytest.approx(1.2)  # no Z


def test_replay_raises_on_an_observation_the_plan_did_not_see() -> None:
    obs = [np.zeros(3, dtype=np.float32), np.ones(3, dtype=np.float32)]
    replay = tune_robust.PlanReplay(obs, [np.array([1]), np.array([2])])
    start = np.ones(1, dtype=bool)
    assert replay.predict(obs[0], episode_start=start)[0][0] == 1
    with pytest.raises(tune_robust.ReplayMismatch):
        replay.predict(obs[0], episode_start=np.zeros(1, dtype=bool))  # step 1 saw ones
    assert replay.predict(obs[0], episode_start=start)[0][0] == 1  # a new episode restarts it


def test_a_replayed_candidate_is_the_planner_pushing_itself() -> None:
    """A candidate's replayed episodes end where its planner's own episodes end, bit for
    bit, in a randomized world and on seeds other than the one that was planned."""
    cand = replace(tune_robust.candidates(3)[2], seeds=(0, 3))
    row = tune_robust.run_candidate(cand)
    assert row["replanned"] == 0
    for task, preset in (("default", "com"), ("z_shape", "all")):
        env = tune_robust.env(task, preset)
        policy = tune_robust.build(env.unwrapped.task, cand)
        direct = [run_episode(env, policy, seed).final_error_m for seed in (0, 3)]
        assert row["cells"][tune_robust.cell_name(task, preset)]["final_errors_m"] == direct
    assert row["cells"]["com"]["final_errors_m"] != row["cells"]["nominal"]["final_errors_m"]
    assert row["plans"]["default"] != row["plans"]["z_shape"]


def test_robust_ships_the_tunings_pick() -> None:
    """studies/tune_robust/tuning.json is self-consistent (each score recomputes from its
    episodes, the pick has the least) and registry's robust is the pick's settings."""
    import json
    from pathlib import Path

    doc = json.loads((Path(__file__).parents[1] / "studies/tune_robust/tuning.json").read_text())
    assert doc["seeds"][1] < 1000  # tuning seeds only: the reporting seeds start at 1000
    rows = {r["name"]: r for r in doc["candidates"]}
    for row in rows.values():
        cells = {
            p: {
                "median_m": float(np.median(v["final_errors_m"])),
                "p90_m": float(np.percentile(v["final_errors_m"], 90)),
            }
            for p, v in row["cells"].items()
        }
        assert tune_robust.score(cells) == pytest.approx((row["worst_ratio"], row["mean_ratio"]))
        # the scores the report shows are written in, and are what the cells give
        assert row["ratios"] == pytest.approx(tune_robust.ratios(cells))
        assert tune_robust.score(cells, tasks=("default",)) == pytest.approx(
            (row["default_worst_ratio"], row["default_mean_ratio"])
        )
    best = min(rows.values(), key=tune_robust.rank)
    assert doc["picked"] == best["name"]
    settings = replace(tune_robust.BASE_SETTINGS, **best["settings"])
    prior = replace(tune_robust.BASE_PRIOR, **best["prior"])
    assert (registry.ROBUST_SETTINGS, registry.PRIOR) == (settings, prior)
