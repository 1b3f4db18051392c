"""The paper's sampling planner: SB3 predict interface, sensorlessness, and regression numbers."""

import gymnasium as gym
import numpy as np
import pytest

import push_env
from baselines import RandomPolicy, SamplingPlanner
from experiments.evaluation import evaluate, run_episode, summarize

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


def test_evaluate_policy_runs_the_planner_unchanged():
    evaluation = pytest.importorskip("stable_baselines3.common.evaluation")
    env = gym.make(ENV_ID)
    env.reset(seed=0)  # evaluate_policy resets without a seed: fix the start poses it draws
    planner = SamplingPlanner.from_env(env)
    mean, _ = evaluation.evaluate_policy(planner, env, n_eval_episodes=2)
    random_env = gym.make(ENV_ID, max_pushes=50)
    random_env.reset(seed=0)
    random_mean, _ = evaluation.evaluate_policy(
        RandomPolicy.from_env(env, seed=0), random_env, n_eval_episodes=2
    )
    # measured: planner about -0.2 (4 m of progress, ~0.16 m lateral error on 23 pushes),
    # random contacts about -40 in 50 pushes (little progress, drifting off the path)
    assert mean > -1.5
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


# Regression numbers, default task, 20 seeds (0..19), measured with
# `sensorless-push evaluate --policy {analytic,analytic-ls} [--observation true] --episodes 20`:
#   analytic    sensorless: final error mean 0.638 m (95% CI 0.40-0.88), 23 pushes every seed
#   analytic-ls sensorless: mean 0.741 m (CI 0.51-0.97), 24 pushes
#   analytic    true pose:  mean 0.017 m (max 0.036), analytic-ls true pose: mean 0.041 (max 0.055)
# Bounds sit at the upper end of each 95% interval (sensorless) or ~1.5x the mean (closed loop).
@pytest.mark.parametrize(
    "model, observation, bound",
    [
        ("paper", "belief", 0.90),
        ("limit_surface", "belief", 1.00),
        ("paper", "true", 0.03),
        ("limit_surface", "true", 0.06),
    ],
)
def test_default_task_regression(model, observation, bound):
    results = evaluate(
        lambda env: SamplingPlanner.from_env(env, model=model),
        {"belief_model": model, "observation": observation},
        episodes=20,
        progress=False,
    )
    s = summarize(results)
    assert s["terminated"] == 1.0
    assert 21 <= s["pushes"] <= 26  # about path length / step size = 22.2
    assert s["final_error_m"] <= bound, s
