"""Robust sensorless planners (baselines/particles.py, world_model.py): particles, calibrated
model, world model."""

import json
from dataclasses import replace
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import push_env
from baselines import registry
from baselines.particles import ParticlePlanner, ParticleSettings
from baselines.world_model import WorldCloneModel
from calibrate.task_models import TaskModels
from experiments.evaluation import evaluate_spec, run_episode
from push_env.mechanics.geometry import make_shape
from push_env.seeds import check_not_reporting, command_seeds
from push_env.tasks import Task
from push_env.world import PushWorld
from push_env.world_params import WorldParams
from sensorless_push.cli import main


@pytest.fixture(scope="module")
def box_model():
    return TaskModels.of_task(Task.make(push_length_action=True)).calibrated


def _env(model=None, **kwargs):
    """The task's env, believing with ``model`` (the planner's) when given."""
    if model is not None:
        kwargs["belief_model"] = model
    return gym.make(push_env.ENV_ID, push_length_action=True, **kwargs)


def _robust(env, model, **settings):
    return ParticlePlanner.from_task(env.unwrapped.task, model, ParticleSettings(**settings))


def test_the_registry_names_the_planners_with_the_calibrated_belief(box_model):
    for name in ("robust", "calibrated", "particles", "particles-point", "robust-point"):
        spec = registry.make(name)
        assert spec.env_kwargs(push_length_action=True)["belief_model"] is box_model
    assert set(registry.names()) >= {"robust", "calibrated", "particles", "world-model"}


# robust's committed 20-episode record on the default task (seeds from its command, the CLI's
# default first seed 0: the tuning block, not the reporting one)
RECORD = (
    Path(__file__).resolve().parents[1] / "docs" / "results" / "evaluate" / "robust_belief.json"
)
PINNED_WITHIN = 0.25  # the median may move this much (relative) before the test calls it a change
#: robust's summary on the record's 20 episodes, measured when robust became the choice among
#: plans (evaluate_spec, seeds 0-19: median 0.81 cm, mean lateral error 3.93 cm; the record
#: still holds robust-narrow's 1.29 cm and 2.81 cm until it is regenerated)
PINNED = {"final_error_median_m": 0.00809, "mean_lateral_error_m": 0.0393, "success_rate": 1.0}


def test_robust_median_final_error_on_20_episodes_is_the_committed_one():
    """A regression pin: robust's median final error on the record's 20 episodes lies within 25 %
    of the pinned measurement (0.81 cm), every episode ends, and a decision stays cheap."""
    record = json.loads(RECORD.read_text())
    seeds = command_seeds(record["command"])
    assert len(seeds) == 20 and record["output"]["policy"] == "robust"
    check_not_reporting(seeds, "robust's regression pin")
    committed = {**PINNED, "terminated": 1.0}
    doc = evaluate_spec(
        "robust",
        registry.make("robust"),
        record["output"]["task"],
        episodes=len(seeds),
        seed=seeds.start,
        progress=False,
    )
    got = doc["summary"]
    median = got["final_error_median_m"]
    assert median == pytest.approx(committed["final_error_median_m"], rel=PINNED_WITHIN), median
    lateral = got["mean_lateral_error_m"]
    assert lateral == pytest.approx(committed["mean_lateral_error_m"], rel=PINNED_WITHIN), lateral
    assert got["terminated"] == committed["terminated"] == 1.0
    assert got["success_rate"] == committed["success_rate"]
    assert got["decision_ms"] < 200  # generous: the target is 50 ms on a quiet core


def test_robust_on_discrete_contacts_and_strokes_ends_with_a_short_stroke(box_model):
    """Discrete(64 x 4): the planner's final approach tries the space's own strokes, so the
    pushes it foresees are the pushes the env makes, and it lands as in the continuous space."""
    env = gym.make(
        push_env.ENV_ID,
        action_type="discrete",
        n_actions=64,
        n_push_lengths=4,
        belief_model=box_model,
    )
    planner = _robust(env, box_model)
    codec = env.unwrapped.task.codec
    obs, _ = env.reset(seed=0)
    strokes, done, k = [], False, 0
    while not done:
        a, _ = planner.predict(obs, episode_start=np.array([k == 0]))
        assert env.action_space.contains(int(a))
        strokes.append(codec.decode(int(a))[1])
        obs, _, terminated, truncated, info = env.step(a)
        done, k = terminated or truncated, k + 1
    assert terminated and min(strokes) < codec.step_size  # a short stroke at the end
    assert set(strokes) <= set(codec.lengths().tolist())
    assert info["final_error"] < 0.05, info["final_error"]


def test_particle_mean_tracks_the_truth_better_than_the_point_belief(box_model):
    """Same seeds, same pushes (the planner's), the same model for both beliefs."""
    env = _env(box_model)
    planner = _robust(env, box_model)
    err_mean, err_point = [], []
    for seed in range(5):
        obs, _ = env.reset(seed=seed)
        start = np.ones(1, dtype=bool)
        while True:
            action, _ = planner.predict(obs, episode_start=start)
            start = np.zeros(1, dtype=bool)
            obs, _, term, trunc, info = env.step(action)
            truth = info["true_pose"][:2]
            err_mean.append(np.hypot(*(planner.mean[:2] - truth)))
            err_point.append(np.hypot(*(info["belief_pose"][:2] - truth)))
            if term or trunc:
                break
    assert np.mean(err_mean) < 0.95 * np.mean(err_point), (np.mean(err_mean), np.mean(err_point))


def test_planner_never_reads_the_world(box_model, monkeypatch):
    """Sensorless: during predict the env's world and true pose are out of reach."""
    env = _env(box_model)
    planner = _robust(env, box_model, n_particles=8, n_contacts=40)
    base = env.unwrapped
    obs, _ = env.reset(seed=0)

    class Forbidden:
        def __getattr__(self, name):
            raise AssertionError(f"the planner read world.{name}")

    start = np.ones(1, dtype=bool)
    for _ in range(3):
        world = base.world
        base.world = Forbidden()
        try:
            action, _ = planner.predict(obs, episode_start=start)
        finally:
            base.world = world
        start = np.zeros(1, dtype=bool)
        obs, *_ = env.step(action)


def test_robust_plans_with_unicycle_transit(box_model):
    """The particle planners run with transit='unicycle' (measured seed 0: 44 pushes,
    final error 0.030 m; teleport transit gets 0.017 m on the 20 pinned seeds)."""
    env = _env(box_model, transit="unicycle")
    res = run_episode(env, _robust(env, box_model), seed=0)
    assert res.terminated and res.final_error_m < 0.06, res.final_error_m


def test_planner_is_deterministic_and_resets_on_episode_start(box_model):
    env = _env(box_model)
    planner = _robust(env, box_model, n_particles=16, n_contacts=60)
    first = run_episode(env, planner, seed=1)
    again = run_episode(env, planner, seed=1)
    np.testing.assert_array_equal(first.true_poses, again.true_poses)


def test_batch_of_several_envs_is_refused(box_model):
    env = _env(box_model)
    planner = _robust(env, box_model, n_particles=4, n_contacts=20)
    obs, _ = env.reset(seed=0)
    action, _ = planner.predict(obs[None], episode_start=np.ones(1, dtype=bool))
    assert action.shape == (1, 2)
    with pytest.raises(ValueError, match="one env"):
        planner.predict(np.stack([obs, obs]), episode_start=np.ones(2, dtype=bool))


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"n_particles": 0}, "n_particles"),
        ({"lookahead_steps": -1.0}, "lookahead_steps"),
        ({"orientation_weight": float("nan")}, "orientation_weight"),
        ({"process_noise": (0.001,)}, "process_noise"),
        ({"end_statistic": "mode"}, "end_statistic.*mode"),
    ],
)
def test_bad_settings_raise_naming_the_value(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ParticleSettings(**kwargs)


def test_world_clone_predicts_what_the_world_does():
    box = make_shape("box")
    params = WorldParams()
    clone = WorldCloneModel(box, params)
    pose = np.array([0.4, -0.2, 0.3])
    contact, normal = np.array([0.1, -0.35]), np.array([0.0, 1.0])
    predicted = clone.predict(pose, contact, normal, 0.12)
    world = PushWorld(box, params)
    world.set_pose(pose)
    c, s = np.cos(pose[2]), np.sin(pose[2])
    rot = np.array([[c, -s], [s, c]])
    start = pose[:2] + rot @ contact - rot @ normal * (params.pusher_radius + params.approach_gap)
    world.push(start, rot @ normal, 0.12)
    np.testing.assert_allclose(predicted, world.pose, atol=1e-6)


def test_closed_loop_collapses_the_particles(box_model):
    env = _env(box_model, observation="true")
    planner = _robust(env, box_model, n_particles=8, n_contacts=40)
    obs, _ = env.reset(seed=0)
    planner.predict(obs, episode_start=np.ones(1, dtype=bool))
    assert np.ptp(planner.particles, axis=0).max() == 0.0


def test_a_belief_model_without_predict_is_rejected():
    with pytest.raises(ValueError, match="predict"):
        _env(object())


def test_particle_planner_foresees_the_end_with_the_env_belief(box_model):
    """The planner's termination test uses the env's belief model, read from the task."""
    env = _env(box_model)
    assert _robust(env, box_model).belief_model is box_model
    plain = _env()
    assert type(_robust(plain, box_model).belief_model).__name__ == "PaperModel"


def test_calibrate_command_reports_before_and_after(capsys):
    assert (
        main(
            [
                "calibrate",
                "--shape",
                "triangle",
                "--pushes",
                "40",
                "--held-out",
                "20",
                "--no-residual",
            ]
        )
        == 0
    )
    out = capsys.readouterr().out
    assert "disc, uncalibrated" in out and "disc, fitted" in out


def test_the_last_push_puts_the_median_or_the_mean_of_the_worlds_on_the_goal():
    """robust-narrow's worlds (robust's tuned plan) end a plan spread unevenly along the path:
    with end_statistic="median" its last push brings each axis' median of its particles to the
    goal, with "mean" the mean (the default task, seed 0; each within the acceptance bar of its
    statistic, which rises by 1 cm per push declined), and the median's is the plan that ends
    nearer the truth here."""
    spec = registry.make("robust-narrow")
    env = gym.make(push_env.ENV_ID, **spec.env_kwargs())
    task = env.unwrapped.task
    assert spec.build(task).settings.end_statistic == "median"
    end = np.asarray(task.path.end)
    final = {}
    for statistic, centre, other in (("median", np.median, np.mean), ("mean", np.mean, np.median)):
        planner = spec.build(task)
        object.__setattr__(planner, "settings", replace(planner.settings, end_statistic=statistic))
        res = run_episode(env, planner, seed=0)
        assert res.terminated
        off = planner.foreseen[:, :2] - end
        bar = planner.settings.accept_error * (1 + planner._declined)
        assert np.hypot(*centre(off, axis=0)) <= bar + 1e-12, statistic
        assert np.hypot(*other(off, axis=0)) > np.hypot(*centre(off, axis=0)), statistic
        final[statistic] = res.final_error_m
    assert final["median"] < final["mean"]
