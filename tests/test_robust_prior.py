"""robust beyond what it is told: the risk term (baselines.risk) and the wide prior."""

from __future__ import annotations

from dataclasses import replace

import gymnasium as gym
import numpy as np
import pytest

import push_env
from baselines import registry
from baselines.particles import ParticlePlanner, ParticleSettings
from baselines.plan_selection import PlanSelector
from baselines.risk import cvar
from calibrate.task_models import TaskModels
from calibrate.variants import Variant, variant_model
from push_env.rollout import run_episode


def test_cvar_is_the_mean_of_the_worst_share():
    v = np.array([[0.0, 5.0], [1.0, 5.0], [2.0, 5.0], [3.0, 5.0], [10.0, 5.0]])
    np.testing.assert_allclose(cvar(v, 0.0), v.mean(axis=0))
    np.testing.assert_allclose(cvar(v, 0.6), [6.5, 5.0])  # the worst 2 of 5
    np.testing.assert_allclose(cvar(v, 0.9), [10.0, 5.0])  # the worst 1
    with pytest.raises(ValueError, match="level"):
        cvar(v, 1.0)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"risk_weight": -1.0}, "risk_weight"),
        ({"end_risk_weight": float("inf")}, "end_risk_weight"),
        ({"risk_level": 1.0}, "risk_level"),
        ({"end_worlds": -1}, "end_worlds"),
    ],
)
def test_bad_risk_settings_raise_naming_the_value(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ParticleSettings(**kwargs)


@pytest.fixture(scope="module")
def box():
    env = gym.make(push_env.ENV_ID, **registry.make("robust").env_kwargs())
    task = env.unwrapped.task
    models = TaskModels.of_task(task)
    worlds = [models.calibrated, variant_model(models, Variant((0.0, 0.0), 0.7, 0.35))]
    return env, task, worlds


def _first_candidates(planner, task, belief):
    """The full-step candidates of ``planner``'s next decision from ``belief``."""
    n = len(planner.s)
    mean = planner.particles[:, :2].mean(axis=0)
    ahead = min(float(task.path.project(mean)[0]) + planner.lookahead, task.path.length)
    target, tangent = task.path.point_at(ahead), task.path.tangent_at(ahead)
    cand = planner._candidates(belief, np.arange(n), np.full(n, task.step_size), target, tangent)
    ex, ey = cand.outcome[..., 0] - target[0], cand.outcome[..., 1] - target[1]
    along = ex * tangent[0] + ey * tangent[1]
    across = ey * tangent[0] - ex * tangent[1]
    return cand.cost, along**2 + planner.settings.lateral_weight * across**2


RISK_STEP = 4  # the decision compared (measured: the first where a CVaR price reorders)


def test_the_risk_term_prices_the_worst_particles(box):
    """With a risk price a push costs its mean squared error plus the price times the CVaR of
    the particles' squared errors. Over the nominal world and a grippy one (contact 0.7), at
    the fifth decision of the default task (seed 0) the risk-priced pick has a smaller CVaR
    than the mean's (measured 0.0093 m^2 against 0.0117 m^2): the price reorders the pushes."""
    env, task, worlds = box
    planner = ParticlePlanner.from_task(task, worlds, ParticleSettings(risk_level=0.75))
    obs, _ = env.reset(seed=0)
    for k in range(RISK_STEP):
        action, _ = planner.predict(obs, episode_start=np.array([k == 0]))
        obs = env.step(action)[0]
    planner._advance()
    belief = np.asarray(env.unwrapped.belief_pose, dtype=float)
    plain, d2 = _first_candidates(planner, task, belief)
    object.__setattr__(planner, "settings", replace(planner.settings, risk_weight=4.0))
    priced, _ = _first_candidates(planner, task, belief)
    tail = cvar(d2, 0.75)
    np.testing.assert_allclose(priced - plain, 4.0 * tail, rtol=1e-9, atol=1e-15)
    a, b = int(np.argmin(plain)), int(np.argmin(priced))
    assert a != b and tail[b] < 0.9 * tail[a], (a, b, tail[a], tail[b])


def test_the_selector_foresees_the_plan_the_env_pushes(box):
    """The selector's imagined episode (the env's belief moved by its belief model) is the
    episode the env runs: the particles it foresees at the end are those the planner holds
    after the same plan in the env, and it keeps the plan whose foreseen end scores least."""
    env, task, worlds = box
    plans = [
        ParticlePlanner.from_task(task, worlds, ParticleSettings(n_contacts=60, **s))
        for s in ({"orientation_weight": 10.0}, {"orientation_weight": 80.0})
    ]
    selector = PlanSelector(plans, task, core_worlds=1, tail_weight=0.5)
    key = next(iter(selector.scores))
    scores = selector.scores[key]
    assert selector.chosen is plans[int(np.argmin(scores))]
    for planner, score in zip(plans, scores, strict=True):
        foreseen = selector.foresee(planner, np.array([*task.path.start, 0.0]))
        assert selector.score(planner, foreseen) == score
        res = run_episode(env, planner, seed=0)
        assert res.terminated
        np.testing.assert_allclose(planner.foreseen, foreseen, atol=1e-9)
    res = run_episode(env, selector, seed=0)  # the selector pushes its chosen plan
    np.testing.assert_allclose(selector.foreseen, selector.chosen.foreseen)


GRIPPY_SEED = 18  # a tuning seed (push_env.seeds); the episode in a contact-0.7 world


def test_robust_beyond_the_prior_lands_where_the_narrow_plan_does_not():
    """The grippy world (contact 0.7, outside the presets' prior of 0.25-0.45), default task:
    robust-narrow's plan ends more than 15 cm from the goal (measured: 0.212 m), robust's,
    chosen in the wide prior's worlds, within 10 cm (0.052 m); and robust picks a plan over the
    wide worlds, not the narrow one."""
    from push_env.randomize import randomize_preset

    final = {}
    for name in ("robust-narrow", "robust"):
        spec = registry.make(name)
        env = gym.make(
            push_env.ENV_ID, **spec.env_kwargs(randomize=randomize_preset("contact_0.7"))
        )
        policy = spec.build(env.unwrapped.task)
        res = run_episode(env, policy, seed=GRIPPY_SEED)
        assert res.terminated
        final[name] = res.final_error_m
        if name == "robust":
            wide = registry.ROBUST_PLANS[policy.choice][0]
            assert registry.WIDE_PRIOR in wide, policy.choice
    assert final["robust-narrow"] > 0.15 and final["robust"] < 0.10, final


def test_the_shipped_selection_prices_a_plans_tail(box):
    """With robust's selection weights, a plan whose median ends on the goal but whose worst
    tenth of particles ends half a metre away scores worse than one that ends 5 cm off
    everywhere; without the tail term (weight 0) the order flips, so removing it fails here."""
    _, task, worlds = box
    plan = ParticlePlanner.from_task(task, worlds, ParticleSettings(n_contacts=60))
    goal = np.array([*task.path.end, 0.0])
    n = 100
    tailed = np.tile(goal, (n, 1))
    tailed[: n // 5 - 5, 0] += 0.5  # 15 of 100 particles far off: the median stays on the goal
    even = np.tile(goal, (n, 1))
    even[:, 0] += 0.05
    shipped = PlanSelector([plan], task, **registry.ROBUST_SELECTION)
    assert shipped.tail_weight > 0
    assert shipped.score(plan, even) < shipped.score(plan, tailed)
    blind = PlanSelector([plan], task, **{**registry.ROBUST_SELECTION, "tail_weight": 0.0})
    assert blind.score(plan, tailed) < blind.score(plan, even)
