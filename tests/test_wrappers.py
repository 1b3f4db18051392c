"""The planner's information as an observation (agents.wrappers): spaces, features from
observations and actions only (sensorless), the residual's arithmetic, errors."""

from __future__ import annotations

import re
import warnings

import gymnasium as gym
import numpy as np
import pytest

import agents  # noqa: F401  (registers SensorlessPushPlanner-v0)
import push_env
from agents.wrappers import (
    PLANNER_ENV_ID,
    SPREAD_FEATURES,
    PlannerInformation,
    ResidualBounds,
    combine,
    make_planner_env,
    planner_env_kwargs,
)


def _actions(n: int, seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [rng.uniform(-1, 1, 2).astype(np.float32) for _ in range(n)]


def test_spread_observation_has_robust_belief_actions_and_three_features():
    env = gym.make(PLANNER_ENV_ID, information="spread")
    base = env.unwrapped
    assert base.task.push_length_action and env.action_space.shape == (2,)
    assert base.task.belief_model is planner_env_kwargs()["belief_model"]  # robust's model
    assert env.observation_space.shape == (base.observation_space.shape[0] + SPREAD_FEATURES,)
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    spread = obs[-SPREAD_FEATURES:]
    # at the start: the start noise's std, estimated from 64 particles
    assert np.all((spread > 0.6) & (spread < 1.4)), spread


def test_features_are_a_function_of_observations_and_actions_only():
    # two worlds the robot cannot tell apart (the CoM moved in one): the true poses differ,
    # the observation (the belief) and so the features do not
    envs = [
        gym.make(PLANNER_ENV_ID, information="spread"),
        gym.make(PLANNER_ENV_ID, information="spread", randomize={"com_offset": 0.05}),
    ]
    outs = [env.reset(seed=3)[0] for env in envs]
    assert np.array_equal(*outs)
    trues = [[], []]
    for action in _actions(6):
        steps = [env.step(action) for env in envs]
        assert np.array_equal(steps[0][0], steps[1][0])
        for k, s in enumerate(steps):
            trues[k].append(s[4]["true_pose"])
    assert not np.allclose(trues[0], trues[1])
    # and an offline PlannerInformation fed the same observations and actions agrees, bit for bit
    plain = gym.make(push_env.ENV_ID, **planner_env_kwargs())
    info = PlannerInformation(plain.unwrapped.task)
    obs, _ = plain.reset(seed=3)
    assert np.array_equal(info.start(obs), outs[0])
    again = envs[0]
    feats, _ = again.reset(seed=3)
    for action in _actions(6):
        obs = plain.step(action)[0]
        assert np.array_equal(info.step(action, obs), again.step(action)[0])


def test_spread_follows_the_pushes_and_collapses_with_a_sensed_pose():
    env = gym.make(PLANNER_ENV_ID, information="spread")
    env.reset(seed=0)
    first = None
    for action in _actions(5):
        obs = env.step(action)[0]
        first = obs[-SPREAD_FEATURES:] if first is None else first
    assert not np.array_equal(first, obs[-SPREAD_FEATURES:])  # the particles moved apart
    true = gym.make(PLANNER_ENV_ID, information="spread", observation="true")
    true.reset(seed=0)
    for action in _actions(3):
        obs = true.step(action)[0]
        assert np.all(obs[-SPREAD_FEATURES:] == 0.0)  # sensed before each push: no spread


def test_residual_env_spaces_and_checker():
    env = gym.make(PLANNER_ENV_ID, information="residual")
    assert env.action_space == gym.spaces.Box(-1, 1, (2,), np.float32)
    n = env.unwrapped.observation_space.shape[0]
    assert env.observation_space.shape == (n + SPREAD_FEATURES + 2,)
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # but the note that a wrapper is checked:
        warnings.filterwarnings("ignore", message=".*different from the unwrapped version")
        from gymnasium.utils.env_checker import check_env

        check_env(make_planner_env(information="residual"), skip_render_check=True)
        check_env(make_planner_env(information="spread"), skip_render_check=True)


def test_combine_zero_residual_keeps_the_bits_contact_wraps_stroke_clips():
    bounds = ResidualBounds(contact=0.05, stroke=0.25)
    p = np.array([0.123456789, -0.987654321], np.float32)
    assert combine(p, np.zeros(2), bounds).tobytes() == p.tobytes()
    out = combine(np.array([0.99, 0.9], np.float32), np.ones(2), bounds)
    np.testing.assert_allclose(out, [0.99 + 0.1 - 2.0, 1.0], atol=1e-6)  # wrapped; clipped
    out = combine(np.array([-0.99, -0.9], np.float32), -np.ones(2), bounds)
    np.testing.assert_allclose(out, [-0.99 - 0.1 + 2.0, -1.0], atol=1e-6)
    np.testing.assert_allclose(combine(p, [5.0, 0.0], bounds)[0], p[0] + 0.1, atol=1e-6)


def test_bad_options_name_the_value():
    with pytest.raises(ValueError, match="'pose'"):
        make_planner_env(information="pose")
    with pytest.raises(ValueError, match="belief_model"):  # "belief" keeps the planner's model
        make_planner_env(information="belief", belief_model="paper")
    with pytest.raises(ValueError, match="push_length_action"):
        make_planner_env(push_length_action=False)
    with pytest.raises(ValueError, match="contact must be in"):
        ResidualBounds(contact=1.5)
    with pytest.raises(ValueError, match="residual must be two"):
        combine(np.zeros(2, np.float32), [0.0, np.nan], ResidualBounds())
    discrete = gym.make(push_env.ENV_ID, action_type="discrete")
    with pytest.raises(ValueError, match="push_length_action=False"):
        PlannerInformation(discrete.unwrapped.task)


# ---------------------------------------------------------------- the training reward
def _nominal() -> dict:
    from agents.base_planner import BasePlanner

    return BasePlanner.current("robust-nominal").to_dict()  # cheaper than robust's 16 worlds


def _rollout(env: gym.Env, pushes: int, seed: int = 4) -> list[tuple]:
    env.reset(seed=seed)
    out = []
    for _ in range(pushes):
        obs, reward, term, trunc, info = env.step(np.zeros(2, np.float32))
        out.append((obs, reward, term, trunc, info))
        if term or trunc:
            break
    return out


def test_the_final_term_charges_the_true_final_error_and_leaves_the_observation_alone():
    kw = {"information": "residual", "planner": _nominal()}
    plain = _rollout(gym.make(PLANNER_ENV_ID, **kw), 300)
    shaped = _rollout(gym.make(PLANNER_ENV_ID, **kw, reward={"final": 10.0, "env": 0.5}), 300)
    assert len(plain) == len(shaped) and plain[-1][2]  # the same episode, to its end
    for (o1, r1, *_), (o2, _r2, _, _, info) in zip(plain, shaped, strict=True):
        assert o1.tobytes() == o2.tobytes()  # sensorless: the reward's truth is not observed
        assert info["reward_terms"]["env_weighted"] == 0.5 * r1
    final = plain[-1][4]["final_error"]
    assert final > 0 and shaped[-1][4]["reward_terms"]["final"] == -10.0 * final
    assert all(s[4]["reward_terms"]["final"] == 0.0 for s in shaped[:-1])  # only at the end
    assert sum(s[1] for s in shaped) == pytest.approx(0.5 * sum(p[1] for p in plain) - 10.0 * final)


def test_the_time_limit_truncates_and_charges_the_final_error_there():
    env = gym.make(
        PLANNER_ENV_ID, information="residual", planner=_nominal(),
        reward={"final": 2.0, "time_limit": 5},
    )  # fmt: skip
    steps = _rollout(env, 300)
    assert len(steps) == 5 and steps[-1][3] and not steps[-1][2]  # truncated, not terminated
    info = steps[-1][4]
    end = env.unwrapped.task.path.end
    assert info["final_error"] == float(np.hypot(*(info["true_pose"][:2] - end)))
    assert info["reward_terms"]["final"] == -2.0 * info["final_error"] < -1.0  # 5 pushes in
    assert len(_rollout(env, 300)) == 5  # the count restarts at reset


def test_bad_reward_weights_are_value_errors_naming_them():
    from agents.rewards import RewardWeights

    for bad, named in (
        ({"final": -1.0}, "RewardWeights.final must be finite and >= 0, got -1.0"),
        ({"env": float("nan")}, "RewardWeights.env"),
        ({"time_limit": 0}, "RewardWeights.time_limit must be a positive integer, got 0"),
        ({"finale": 1.0}, "unknown reward weight(s) ['finale']"),
    ):
        with pytest.raises(ValueError, match=re.escape(named)):
            RewardWeights.of(bad)


def test_train_py_records_the_reward_and_evaluates_without_it(capsys):
    from agents.training import eval_tasks, main, parse_args, run_config

    argv = ["--algo", "ppo", "--residual", "robust", "--reward-final", "10",
            "--max-episode-steps", "100"]  # fmt: skip
    config = run_config(parse_args(argv), {"n_timesteps": 64, "env_kwargs": {}})
    kw = config["env_kwargs"]
    assert kw["reward"] == {"env": 1.0, "final": 10.0, "time_limit": 100}
    assert "max_episode_steps" not in kw  # the reward's wrapper keeps the limit
    (task,) = eval_tasks(config)
    assert "reward" not in task.env_kwargs and "max_episode_steps" not in task.env_kwargs
    assert task.env_kwargs["planner"] == kw["planner"]
    assert main(["--algo", "ppo", "--reward-final", "10", "--timesteps", "8"]) == 2
    err = capsys.readouterr().err
    assert "--reward-final/--reward-env shape the planner's information runs only" in err


def test_reward_final_is_a_hyperparameter_a_search_can_draw():
    from agents.models import algo_kwargs
    from agents.training import parse_args, reward_from_hyperparams, run_config
    from experiments.search_ranges import check_keys

    hp = {"n_timesteps": 64, "env_kwargs": {}, "reward_final": 20, "gamma": 0.9}
    args = parse_args(["--algo", "sac", "--observation", "calibrated"])
    assert args.reward_final is None
    reward_from_hyperparams(args, hp)
    assert run_config(args, hp)["env_kwargs"]["reward"]["final"] == 20.0
    assert "reward_final" not in algo_kwargs(hp) and algo_kwargs(hp)["gamma"] == 0.9
    check_keys({"reward_final": {"choice": [0, 30]}}, "sac")  # a known key
    same = parse_args(["--algo", "sac", "--observation", "calibrated", "--reward-final", "20"])
    reward_from_hyperparams(same, hp)  # the option may repeat it
    other = parse_args(["--algo", "sac", "--observation", "calibrated", "--reward-final", "5"])
    with pytest.raises(ValueError, match="--reward-final 5.0 disagrees"):
        reward_from_hyperparams(other, hp)
    plain = parse_args(["--algo", "sac"])
    with pytest.raises(ValueError, match="shape the planner's information runs only"):
        reward_from_hyperparams(plain, hp)
    without = parse_args(["--algo", "sac", "--observation", "calibrated"])
    reward_from_hyperparams(without, {"env_kwargs": {}})
    assert "reward" not in run_config(without, {"env_kwargs": {}})["env_kwargs"]


def test_hyperparameter_overrides_read_exponents_as_numbers():
    from agents.training import parse_set

    out = parse_set(["learning_rate:5e-5", "clip_range:lin_0.2", "n_steps:64", "gamma:0.98"])
    assert out == {"learning_rate": 5e-5, "clip_range": "lin_0.2", "n_steps": 64, "gamma": 0.98}


def test_calibrated_belief_keeps_a_discrete_contact_and_believes_with_robusts_model():
    env = gym.make(PLANNER_ENV_ID, information="belief", action_type="discrete", n_actions=64)
    task = env.unwrapped.task
    assert isinstance(env.action_space, gym.spaces.Discrete) and env.action_space.n == 64
    assert not task.push_length_action
    assert task.belief_model is planner_env_kwargs()["belief_model"]  # robust's model
    # the observation is the env's own (nothing appended), and it is robust's belief: a
    # discrete contact k pushes where the continuous action (k + 0.5) / 64 does in robust's env
    assert env.observation_space == env.unwrapped.observation_space
    robust = gym.make(push_env.ENV_ID, **planner_env_kwargs())
    paper = gym.make(push_env.ENV_ID, action_type="discrete", n_actions=64)
    a, b, c = env.reset(seed=2)[0], robust.reset(seed=2)[0], paper.reset(seed=2)[0]
    assert np.array_equal(a, b)
    for k in (5, 17, 40):
        a = env.step(k)[0]
        b = robust.step(np.array([2 * (k + 0.5) / 64 - 1, 1.0], np.float32))[0]
        c = paper.step(k)[0]
        assert np.allclose(a, b, rtol=0, atol=1e-6)
    assert not np.allclose(a, c, rtol=0, atol=1e-3)  # the paper's model believes otherwise
    # without a discrete action type it takes robust's action space (contact and push length)
    assert gym.make(PLANNER_ENV_ID, information="belief").action_space.shape == (2,)


def test_train_py_trains_dqn_on_the_calibrated_belief_and_its_model_runs_there(tmp_path):
    from agents.policy import LearnedPolicy, load_policy
    from agents.training import main
    from baselines import registry

    out = tmp_path / "run"
    assert main(["--algo", "dqn", "--observation", "calibrated", "--timesteps", "64",
                 "--out", str(out), "--eval-freq", "64", "--eval-episodes", "1", "--no-progress",
                 "--vec-env", "dummy", "--set", "learning_starts:16"]) == 0  # fmt: skip
    spec = registry.make(str(out))
    kw = spec.env_kwargs()
    assert kw["action_type"] == "discrete" and not kw["push_length_action"]
    assert kw["belief_model"] is planner_env_kwargs()["belief_model"]
    env = gym.make(push_env.ENV_ID, **kw)
    policy = spec.build(env.unwrapped.task)
    assert isinstance(policy, LearnedPolicy)
    assert isinstance(load_policy(out, env), LearnedPolicy)
    obs, _ = env.reset(seed=0)
    action, _ = policy.predict(obs, deterministic=True)
    assert env.action_space.contains(action)
    # its periodic evaluation ran beside robust (in robust's own action space)
    rows = (out / "evaluations.csv").read_text().splitlines()
    assert rows[1].split(",")[3] == "robust" and rows[-1].split(",")[3] == "learned"
