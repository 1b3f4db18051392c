"""The hybrid's planner batched across envs decides as one planner per env does, bit for bit:
:class:`baselines.planner_batch.PlannerBatch` against :class:`ParticlePlanner`, and the model
world's :class:`agents.vec_residual.ResidualVectorAction` against the one-env
:class:`agents.wrappers.ResidualAction` on the same worlds and residuals."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.vector import AutoresetMode

import calibrate  # noqa: F401  (registers the model world's push models)
import push_env
from agents.base_planner import BasePlanner
from agents.vec_residual import ResidualVectorAction
from agents.wrappers import ResidualAction, information_env_kwargs
from baselines.planner_batch import PlannerBatch
from push_env.mechanics.frames import wrap_angle_mod
from push_env.randomize import PRESETS


@pytest.fixture(scope="module")
def planner():
    base = BasePlanner.current("robust")
    env = gym.make(push_env.ENV_ID, **base.env_kwargs())
    return base.build(env.unwrapped.task)


def test_batched_decisions_are_each_planners_bit_for_bit(planner):
    """K envs from different beliefs, half of them pushed off their plan every step: the batch
    plans and moves every env's particles exactly as that env's own planner does."""
    k = 4
    batch = PlannerBatch(planner, k)
    own = [PlannerBatch._copy(planner) for _ in range(k)]
    task_start = np.array([*planner.path.start, 0.0])
    rng = np.random.default_rng(3)
    beliefs = task_start + rng.normal(0, 0.02, (k, 3))
    rows = np.arange(k)
    batch.reset(rows, beliefs)
    for p, b in zip(own, beliefs, strict=True):
        p.reset(b)
    n = len(planner.s)
    for _ in range(4):
        aims = [p.aim() for p in own]
        target, tangent = np.stack([a[1] for a in aims]), np.stack([a[2] for a in aims])
        parts = np.stack([p.particles for p in own])
        out, cost = batch._first(parts, beliefs, target, tangent)
        for i in rows:  # every candidate's outcome and cost, as the planner computes them
            one = own[i]._candidates(beliefs[i], np.arange(n), np.full(n, planner.step_size),
                                     target[i], tangent[i])  # fmt: skip
            assert out[i].tobytes() == one.outcome.tobytes()
            assert cost[i].tobytes() == one.cost.tobytes()
        idx, lengths = batch.plan(rows, beliefs)
        for i in rows:
            assert (idx[i], lengths[i]) == own[i].plan(beliefs[i])
        s = (planner.s[idx] + rng.normal(0, 0.03, k)) % 1.0
        moved = rows[::2]
        batch.follow(moved, beliefs[moved], s[moved], lengths[moved] * 0.7)
        for i in moved:  # the one-env follow: ResidualAction's outcome of a push
            pt, nrm, _ = planner.polygon.point_at(np.array([s[i]]))
            out = own[i]._outcomes(beliefs[i], np.zeros(1, int), np.array([lengths[i] * 0.7]),
                                   (pt, nrm))[:, 0]  # fmt: skip
            out[:, 2] = wrap_angle_mod(out[:, 2])
            own[i]._next = out
        batch.advance(rows)
        for i in rows:
            own[i]._advance()
            assert batch.planners[i].particles.tobytes() == own[i].particles.tobytes()
        beliefs = beliefs + rng.normal(0, 0.05, (k, 3))  # wherever the envs' beliefs went


def _venv(n: int, mode: AutoresetMode, base: BasePlanner):
    kw = information_env_kwargs("residual", base, randomize=PRESETS["all"])
    inner = gym.make_vec(
        push_env.ENV_ID,
        num_envs=n,
        vectorization_mode="vector_entry_point",
        physics="model",
        autoreset_mode=mode,
        max_episode_steps=10,
        **kw,
    )
    return ResidualVectorAction(inner, base=base), kw


@pytest.mark.parametrize("mode", [AutoresetMode.SAME_STEP, AutoresetMode.NEXT_STEP])
def test_the_batched_hybrid_is_the_one_env_wrappers(mode):
    """Env i of the batch and a one-env ResidualAction on the model world seeded s + i see the
    same features and execute the same pushes, step by step across autoresets."""
    base = BasePlanner.current("robust")
    n, seed = 3, 11
    venv, kw = _venv(n, mode, base)
    assert venv.single_action_space.shape == (2,)
    ones = [
        ResidualAction(
            gym.make(push_env.ENV_ID, physics="model", max_episode_steps=10, **kw), base=base
        )  # fmt: skip
        for _ in range(n)
    ]
    obs, _ = venv.reset(seed=seed)
    want = [one.reset(seed=seed + i)[0] for i, one in enumerate(ones)]
    for i in range(n):
        assert obs[i].tobytes() == want[i].tobytes()
        assert venv.single_observation_space.contains(obs[i])
    rng = np.random.default_rng(0)
    restart = np.zeros(n, bool)
    for step in range(14):
        residual = rng.uniform(-1, 1, (n, 2)).astype(np.float32)
        residual[step % n] = 0.0  # one env a step takes the proposal itself
        obs, reward, term, trunc, info = venv.step(residual)
        done = term | trunc
        for i, one in enumerate(ones):
            if restart[i]:  # NEXT_STEP: this step reset env i
                got = one.reset()[0]
            else:
                o, r, te, tr, inf = one.step(residual[i])
                assert info["executed_action"][i].tobytes() == inf["executed_action"].tobytes()
                assert (r, te, tr) == (reward[i], term[i], trunc[i])
                if mode == AutoresetMode.SAME_STEP and done[i]:
                    assert info["final_obs"][i].tobytes() == o.tobytes()
                    got = one.reset()[0]
                else:
                    got = o
            assert obs[i].tobytes() == got.tobytes(), (step, i)
            assert venv.single_observation_space.contains(obs[i])
        restart = done if mode == AutoresetMode.NEXT_STEP else np.zeros(n, bool)
    assert venv.planners.planners[0].decisions > 10


def test_a_batch_needs_envs(planner):
    with pytest.raises(ValueError, match="positive number of envs, got 0"):
        PlannerBatch(planner, 0)
