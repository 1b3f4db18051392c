"""The paper's sampling planner: SB3 predict interface, sensorlessness, and regression numbers."""

import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import push_env
from baselines import RandomPolicy, SamplingPlanner
from experiments.evaluation import evaluate, run_episode, summarize
from push_env.seeds import check_not_reporting, command_seeds

ENV_ID = push_env.ENV_ID


def test_predict_follows_sb3_signature_single_and_batched():
    env = gym.make(ENV_ID)
    planner = SamplingPlanner.from_env(env, model="paper", n_candidates=1000)
    obs, _ = env.reset(seed=0)
    a, state = planner.predict(obs, state=None, episode_start=np.array([True]))
    assert a.shape == (1,) and a.dtype == np.float32 and -1 <= a[0] <= 1 and state is None
    batch, _ = planner.predict(np.stack([obs, obs]), deterministic=True)
    assert batch.shape == (2, 1)
    np.testing.assert_array_equal(batch[0], a)


def _episode_returns(env: gym.Env, policy, episodes: int) -> list[float]:
    """Each episode's summed reward, resetting ``env`` without a seed as SB3's evaluate_policy
    does after the test's seeded reset."""
    returns = []
    for _ in range(episodes):
        obs, _ = env.reset()
        total, done, first = 0.0, False, True
        while not done:
            action, _ = policy.predict(obs, episode_start=np.array([first]))  # one, unbatched
            obs, reward, terminated, truncated, _ = env.step(action)
            reward = float(np.float32(reward))  # a VecEnv keeps rewards as float32
            total, done, first = total + reward, terminated or truncated, False
        returns.append(total)
    return returns


def test_evaluate_policy_runs_the_planner_unchanged():
    """SB3's evaluate_policy drives the planner through predict and gets the returns of our own
    loop over the same episodes (measured: 2.83 and -2.07, random contacts about -40)."""
    evaluation = pytest.importorskip("stable_baselines3.common.evaluation")
    env = gym.make(ENV_ID)
    env.reset(seed=0)  # evaluate_policy resets without a seed: fix the start poses it draws
    planner = SamplingPlanner.from_env(env)
    mean, std = evaluation.evaluate_policy(planner, env, n_eval_episodes=2)
    own = gym.make(ENV_ID)
    own.reset(seed=0)
    returns = _episode_returns(own, SamplingPlanner.from_env(own), 2)
    assert mean == pytest.approx(np.mean(returns), rel=1e-12, abs=1e-12), (mean, returns)
    assert std == pytest.approx(np.std(returns), rel=1e-9, abs=1e-12)
    random_env = gym.make(ENV_ID, max_pushes=50)
    random_env.reset(seed=0)
    random_mean, _ = evaluation.evaluate_policy(
        RandomPolicy.from_env(env, seed=0), random_env, n_eval_episodes=2
    )
    assert mean > random_mean + 5


def test_one_decision_is_one_vectorized_model_call():
    env = gym.make(ENV_ID)
    planner = SamplingPlanner.from_env(env, n_candidates=1000)
    calls = []
    predict = planner.model.predict

    def counting(pose, contact, direction, length):
        calls.append(np.shape(contact))
        return predict(pose, contact, direction, length)

    planner.model = type("M", (), {"predict": staticmethod(counting)})()
    obs, _ = env.reset(seed=0)
    planner.predict(obs)
    assert calls == [(1000, 2)]


def test_planner_is_sensorless():
    # Same belief, different true starts: the planner's actions are identical.
    actions = []
    for true_y in (0.0, 0.15):
        env = gym.make(ENV_ID)
        planner = SamplingPlanner.from_env(env)
        obs, _ = env.reset(seed=0, options={"true_pose": [0.0, true_y, 0.0]})
        seq = []
        for _ in range(10):
            a, _ = planner.predict(obs)
            seq.append(a)
            obs, *_ = env.step(a)
        actions.append(np.array(seq))
    np.testing.assert_array_equal(actions[0], actions[1])


def test_lookahead_makes_progress_and_the_literal_criterion_does_not():
    env = gym.make(ENV_ID, max_pushes=25)
    res = {}
    for criterion in ("lookahead", "path_distance"):
        planner = SamplingPlanner.from_env(env, criterion=criterion)
        r = run_episode(env, planner, seed=0)
        res[criterion] = (r.pushes, env.unwrapped.path.project(r.belief_poses[-1, :2])[0])
    assert res["lookahead"][0] <= 25 and res["lookahead"][1] > 3.8
    assert res["path_distance"][1] < 1.0, res  # stays on the path, barely advancing


def test_unreachable_contacts_are_never_chosen_on_the_z():
    env = gym.make(ENV_ID, shape="z_shape")
    planner = SamplingPlanner.from_env(env)
    assert len(planner.s) < 1000  # part of the concave faces was dropped
    r = run_episode(env, planner, seed=0)
    assert r.unreachable == 0
    assert r.terminated


@pytest.mark.parametrize("shape", ["triangle", "z_shape"])
def test_other_shapes_finish_the_s_curve(shape):
    env = gym.make(ENV_ID, shape=shape, step_size=0.2)
    r = run_episode(env, SamplingPlanner.from_env(env), seed=1)
    assert r.terminated and 18 <= r.pushes <= 30


def test_discrete_env_gets_discrete_actions():
    env = gym.make(ENV_ID, action_type="discrete", n_actions=64)
    planner = SamplingPlanner.from_env(env)
    obs, _ = env.reset(seed=0)
    a, _ = planner.predict(obs)
    assert env.action_space.contains(int(a))


def test_unicycle_transit_never_touches_the_object_outside_pushes():
    env = gym.make(ENV_ID, transit="unicycle")
    planner = SamplingPlanner.from_env(env)
    obs, _ = env.reset(seed=0)
    contacts, paths = 0, 0
    while True:
        a, _ = planner.predict(obs)
        obs, _, term, trunc, info = env.step(a)
        contacts += info["transit_contact"]
        paths += len(info["robot_path"]) > 0
        if term or trunc:
            break
    assert info["pushes"] == paths > 15  # every push drove a path
    assert contacts == 0


def test_random_policy_is_seeded_and_batched():
    env = gym.make(ENV_ID)
    a = RandomPolicy.from_env(env, seed=1).predict(np.zeros((3, 18)))[0]
    b = RandomPolicy.from_env(env, seed=1).predict(np.zeros((3, 18)))[0]
    assert a.shape == (3, 1)
    np.testing.assert_array_equal(a, b)


# The paper's planner on the default task, against its committed records (the same episodes,
# read from each record's command: seeds 0-19, the tuning block): the mean final error within
# PINNED_WITHIN of the record's, and the push count within one. An error bound at the top of the
# 95 % interval (0.90 m against 0.667) let a third more error pass; within a tenth, a lookahead
# of 1.5 steps instead of 1 (0.761 m and 0.742 m sensorless, +14 % and +17 %) fails.
RECORDS = Path(__file__).resolve().parents[1] / "docs" / "results" / "evaluate"
PINNED_WITHIN = 0.10  # relative: the episodes are deterministic, the same seeds as the record's


@pytest.mark.parametrize(
    "model, record",
    [
        ("paper", "analytic_belief"),
        ("limit_surface", "analytic-ls_belief"),
        ("paper", "analytic_true"),
        ("limit_surface", "analytic-ls_true"),
    ],
)
def test_default_task_regression(model, record):
    doc = json.loads((RECORDS / f"{record}.json").read_text())
    seeds = command_seeds(doc["command"])
    check_not_reporting(seeds, f"{record}'s regression pin")
    task, committed = doc["output"]["task"], doc["output"]["summary"]
    assert task["belief_model"] == model
    results = evaluate(
        lambda env: SamplingPlanner.from_env(env, model=model),
        task,
        episodes=len(seeds),
        seed=seeds.start,
        progress=False,
    )
    s = summarize(results)
    assert s["terminated"] == committed["terminated"] == 1.0
    assert abs(s["pushes"] - committed["pushes"]) <= 1, s["pushes"]
    error = s["final_error_m"]
    assert error == pytest.approx(committed["final_error_m"], rel=PINNED_WITHIN), error
