"""The batched model world (physics="model"): API, seeding, fidelity, autoreset, SB3, no leaks."""

import warnings

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import push_env
from calibrate.world_models import one_push_errors  # and registers the model world's models
from push_env.randomize import randomize_preset
from push_env.tasks import Task

ENV_ID = push_env.ENV_ID
ALL = randomize_preset("all")


def make_vec(n, **kw):
    return gym.make_vec(
        ENV_ID, num_envs=n, physics="model", vectorization_mode="vector_entry_point", **kw
    )


def rollout(envs, seed, actions):
    """Observations, rewards, flags and true poses of every env over ``actions`` (T, N, ...)."""
    obs, info = envs.reset(seed=seed)
    out = [(obs, info["true_pose"])]
    for a in actions:
        obs, r, term, trunc, info = envs.step(a)
        out.append((obs, r, term, trunc, info["true_pose"]))
    return out


def test_gymnasium_checker_passes_without_warnings():
    from gymnasium.utils.env_checker import check_env

    env = gym.make(ENV_ID, physics="model", render_mode="rgb_array")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        check_env(env.unwrapped, skip_render_check=False)


def test_make_vec_steps_n_envs_inside_the_spaces_with_the_single_envs_info_keys():
    envs = make_vec(16, randomize=ALL)
    obs, _ = envs.reset(seed=0)
    assert envs.observation_space.contains(obs)
    single = gym.make(ENV_ID, physics="model")
    _, info0 = single.reset(seed=0)
    _, _, _, _, info1 = single.step(single.action_space.sample())
    rng = np.random.default_rng(0)
    for _ in range(20):
        obs, r, term, trunc, info = envs.step(rng.uniform(-1, 1, (16, 1)).astype(np.float32))
        assert envs.observation_space.contains(obs)
        assert r.shape == term.shape == trunc.shape == (16,)
    keys = {k for k in info if not k.startswith("_")}
    assert keys == set(info1) | {"final_error"}
    assert set(info0) <= keys


def test_gym_make_is_env_0_of_the_vector_env_bit_for_bit():
    rng = np.random.default_rng(1)
    actions = rng.uniform(-1, 1, (30, 3, 1)).astype(np.float32)
    vec = rollout(make_vec(3, randomize=ALL), 5, actions)
    env = gym.make(ENV_ID, physics="model", randomize=ALL)
    obs, info = env.reset(seed=5)
    assert obs.tobytes() == vec[0][0][0].tobytes()
    for t, a in enumerate(actions):
        obs, r, term, trunc, info = env.step(a[0])
        assert obs.tobytes() == vec[t + 1][0][0].tobytes()
        assert info["true_pose"].tobytes() == vec[t + 1][4][0].tobytes()
        if term or trunc:
            break


def test_env_i_has_the_same_trajectory_whatever_the_number_of_envs():
    rng = np.random.default_rng(2)
    actions = rng.uniform(-1, 1, (80, 8, 1)).astype(np.float32)
    four = rollout(make_vec(4, randomize=ALL, max_episode_steps=25), 11, actions[:, :4])
    eight = rollout(make_vec(8, randomize=ALL, max_episode_steps=25), 11, actions)
    for a, b in zip(four, eight, strict=True):  # through autoresets (every 25 pushes)
        for x, y in zip(a, b, strict=True):
            assert x[:4].tobytes() == y[:4].tobytes()
    other = rollout(make_vec(4, randomize=ALL), 12, actions[:10, :4])
    assert not np.array_equal(other[-1][4], four[10][4])  # another seed, another world


def test_one_push_error_against_pymunk_stays_within_its_bound():
    """Held-out pushes (seed 7; the noise was sized on seed 1): the model's p90 error on 400
    pushes is in docs/results/transfer_model/one_push.json (docs/model-world.md); on 60 of
    them it stays below 2.5 mm and 0.3 deg."""
    err, _ = one_push_errors(Task.make(), 60, seed=7)
    assert np.percentile(np.hypot(err[:, 0], err[:, 1]), 90) < 2.5e-3
    assert np.degrees(np.percentile(np.abs(err[:, 2]), 90)) < 0.3


@pytest.mark.parametrize("mode", [AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP])
def test_autoreset_follows_gymnasium(mode):
    envs = make_vec(2, max_episode_steps=3, autoreset_mode=mode)
    assert envs.metadata["autoreset_mode"] == mode
    envs.reset(seed=0)
    a = np.zeros((2, 1), np.float32)
    for _ in range(2):
        _, _, term, trunc, info = envs.step(a)
        assert not (term | trunc).any() and not info["_final_error"].any()
    obs, r, term, trunc, info = envs.step(a)
    assert trunc.all() and info["_final_error"].all()
    end = envs.unwrapped.task.path.end
    final = (
        info["final_info"]["true_pose"] if mode == AutoresetMode.SAME_STEP else info["true_pose"]
    )
    np.testing.assert_array_equal(info["final_error"], np.hypot(*(final[:, :2] - end).T))
    if mode == AutoresetMode.SAME_STEP:
        assert (obs[:, -1] == 0).all()  # already the next episode's first observation
        assert (info["final_obs"][0][-1] > 0) and info["final_info"]["_final_error"].all()
        assert (info["pushes"] == 0).all()
        return
    assert (obs[:, -1] > 0).all()  # the last observation; the reset comes with the next step
    obs, r, term, trunc, info = envs.step(a)
    assert (obs[:, -1] == 0).all() and (r == 0).all() and not (term | trunc).any()
    assert (info["pushes"] == 0).all() and not info["_reward_terms"].any()


def test_the_observation_does_not_see_the_drawn_world():
    """Two batches with the same actions and belief, one of them with another drawn world
    (CoM, frictions, floor, true start): the same observations, other true poses."""
    a, b = make_vec(4, randomize=ALL), make_vec(4, randomize=ALL)
    a.reset(seed=3)
    b.reset(seed=3)
    wb = b.unwrapped.batch
    wb.com = -wb.com
    wb.contact_mu = wb.contact_mu[::-1].copy()
    wb.patches = wb.patches[::-1].copy()
    wb.true[:, :2] += 0.05
    rng = np.random.default_rng(4)
    for _ in range(15):
        act = rng.uniform(-1, 1, (4, 1)).astype(np.float32)
        oa, _, _, _, ia = a.step(act)
        ob, _, _, _, ib = b.step(act)
        assert oa.tobytes() == ob.tobytes()
    assert not np.allclose(ia["true_pose"], ib["true_pose"])


def test_sb3_adapter_trains_ppo_a_few_hundred_steps():
    pytest.importorskip("stable_baselines3")
    from stable_baselines3 import PPO

    from agents.vecenv import make_model_vec_env

    venv = make_model_vec_env(8, seed=0, max_episode_steps=5)
    obs = venv.reset()
    assert obs.shape == (8, 18) and len(venv.unwrapped.reset_infos) == 8
    model = PPO("MlpPolicy", venv, n_steps=32, batch_size=64, n_epochs=2, seed=0, device="cpu")
    model.learn(512)
    assert model.num_timesteps >= 512
    _, _, dones, infos = venv.step(np.zeros((8, 1), np.float32))
    for _ in range(6):
        _, _, dones, infos = venv.step(np.zeros((8, 1), np.float32))
        if dones.any():
            break
    i = int(np.flatnonzero(dones)[0])
    assert infos[i]["terminal_observation"].shape == (18,)
    assert infos[i]["TimeLimit.truncated"] and "episode" in infos[i]


def test_bad_batches_are_one_line_errors_naming_the_value():
    envs = make_vec(3)
    envs.reset(seed=0)
    with pytest.raises(ValueError, match=r"finite, got \[nan"):
        envs.step(np.full((3, 1), np.nan, np.float32))
    with pytest.raises(ValueError, match=r"shape \(3, 1\), got \(2, 1\)"):
        envs.step(np.zeros((2, 1), np.float32))
    discrete = make_vec(3, action_type="discrete")
    discrete.reset(seed=0)
    with pytest.raises(ValueError, match=r"\[0, 64\), got \[70\]"):
        discrete.step(np.array([1, 70, 2]))
    with pytest.raises(ValueError, match="num_envs"):
        make_vec(0)


@pytest.mark.parametrize("observation", ["belief", "calibrated", "belief+spread"])
def test_train_py_trains_in_the_model_world_and_evaluates_in_pymunk(tmp_path, observation):
    """``train.py --physics model``: the batched model world trains, the config records it, and
    the periodic evaluation runs in the pymunk world (the truth), not in the model world. On
    the planner's calibrated belief the model world believes with that model and takes its
    action space, as the planner's env does."""
    import yaml

    from agents.training import eval_tasks, main, make_vec
    from agents.vecenv import GymnasiumVecEnv

    out = tmp_path / "run"
    argv = ["--algo", "ppo", "--physics", "model", "--n-envs", "8", "--timesteps", "64"]
    argv += ["--observation", observation]
    argv += ["-params", "n_steps:8", "batch_size:32", "--eval-freq", "64", "--eval-episodes", "1"]
    assert main([*argv, "--no-analytic", "--no-progress", "--out", str(out)]) == 0
    config = yaml.safe_load((out / "config.yml").read_text())
    assert config["env_kwargs"]["physics"] == "model"
    venv = make_vec(config, 8, "dummy", 0)
    assert isinstance(venv.unwrapped, GymnasiumVecEnv) and venv.num_envs == 8
    model = venv.unwrapped.venv.batch.task.belief_model
    name = model if isinstance(model, str) else getattr(model, "name", type(model).__name__)
    plain = venv.unwrapped.venv.unwrapped.single_observation_space.shape[0]
    extra = venv.observation_space.shape[0] - plain
    if observation != "belief":  # the planner's belief model and stroke action
        assert name == config["task"]["belief_model"] != "paper"
        assert venv.action_space.shape == (2,) and extra == 3 * (observation == "belief+spread")
    else:
        assert name == "paper" and venv.action_space.shape == (1,) and extra == 0
    venv.close()
    (task,) = eval_tasks(config)
    assert "physics" not in task.env_kwargs  # evaluated in pymunk
    assert len((out / "evaluations.csv").read_text().splitlines()) >= 2


def test_train_py_trains_the_hybrid_in_the_model_world(tmp_path):
    """``train.py --physics model --residual``: the residual trains a few hundred pushes on the
    batched planner's proposals, its first evaluation (the zero residual) is its planner's in
    pymunk, and its training envs are the batched hybrid's."""
    import yaml

    from agents.training import main, make_vec
    from agents.vec_residual import ResidualVectorAction

    out = tmp_path / "run"
    argv = ["--algo", "ppo", "--physics", "model", "--n-envs", "4", "--timesteps", "256"]
    argv += ["--residual", "robust", "--hyperparams", "agents/hyperparams/ppo_model_residual.yml"]
    argv += ["-params", "n_steps:32", "batch_size:64", "--eval-freq", "256", "--eval-episodes", "1"]
    assert main([*argv, "--no-progress", "--out", str(out)]) == 0
    config = yaml.safe_load((out / "config.yml").read_text())
    assert config["env_kwargs"]["information"] == "residual"
    assert config["env_kwargs"]["final_weight"] == 30.0
    venv = make_vec(config, 4, "dummy", 0)
    assert isinstance(venv.unwrapped.venv, ResidualVectorAction)
    venv.close()
    rows = (out / "evaluations.csv").read_text().splitlines()[1:]
    planner, zero = (r.split(",") for r in rows[:2])
    assert planner[3] == "robust" and zero[3] == "learned" and planner[4] == zero[4]
    assert len(rows) >= 3


@pytest.mark.parametrize(
    "extra",
    [
        ["--shape", "box", "triangle"],
        ["--start-xy", "0.1"],
        ["--reward-final", "30", "--residual", "robust"],
    ],
)
def test_train_py_refuses_what_the_model_world_cannot_train(extra, capsys):
    from agents.training import main

    assert main(["--algo", "ppo", "--physics", "model", *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "--physics model" in err and extra[0].split("/")[0] in err


def test_path_index_projects_as_path_project_bit_for_bit():
    from push_env.path_index import PathIndex

    path = Task.make(path="s_curve").path
    rng = np.random.default_rng(5)
    lo, hi = path.waypoints.min(axis=0) - 0.5, path.waypoints.max(axis=0) + 0.5
    near = path.waypoints + rng.normal(scale=0.01, size=path.waypoints.shape)
    points = np.concatenate([rng.uniform(lo, hi, size=(600, 2)), near, path.waypoints])
    got = PathIndex(path).project(points)
    want = path.project(points)[:2]
    for g, w in zip(got, want, strict=True):
        assert g.tobytes() == w.tobytes()


def test_disc_model_lines_do_not_depend_on_the_batch_around_them():
    """The outline keeps its edge constants by batch size: every size gives the same bits."""
    model = make_vec(1).batch.model.fallback
    rng = np.random.default_rng(2)
    n = 37
    cx, cy = rng.uniform(-0.6, 0.6, size=(2, n))
    ang = rng.uniform(-np.pi, np.pi, size=n)
    dx, dy = np.cos(ang), np.sin(ang)
    length = rng.uniform(0.0, 0.25, size=n)
    whole = model.displacement(cx, cy, dx, dy, length)
    assert np.abs(whole).max() > 0  # some lines push the object
    parts = [slice(0, 1), slice(1, 6), slice(6, n)]
    pieces = [model.displacement(cx[s], cy[s], dx[s], dy[s], length[s]) for s in parts]
    assert np.concatenate(pieces).tobytes() == whole.tobytes()


def test_a_calibrated_belief_run_resumes_only_on_the_same_belief(tmp_path):
    """A run on the planner's belief continues whatever the planner's other settings, but not
    on another belief model."""
    import argparse

    from agents.runs import belief_name, check_resumed_planner

    config = {"env_kwargs": {"information": "belief"}, "task": {"shape": "box"}}
    args = argparse.Namespace(residual=None)
    config["task"]["belief_model"] = belief_name("box")
    check_resumed_planner(tmp_path, args, config)
    config["task"]["belief_model"] = "paper"
    with pytest.raises(ValueError, match="belief of 'paper'"):
        check_resumed_planner(tmp_path, args, config)
