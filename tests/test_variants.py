"""The physics prior's worlds (calibrate.variants) and the particle planner over them."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest

import push_env
from baselines import registry
from baselines.particles import ParticlePlanner
from calibrate.pushes import random_lines
from calibrate.task_models import TaskModels
from calibrate.variants import PhysicsPrior, Variant, variant_model, world_pushes
from push_env.mechanics.models.table import TabulatedModel


@pytest.fixture(scope="module")
def box():
    env = gym.make(push_env.ENV_ID, **registry.make("robust").env_kwargs())
    task = env.unwrapped.task
    return task, TaskModels.of_task(task)


def test_prior_validates_and_draws_its_ranges():
    for bad in (
        {"com_offset": -0.01},
        {"contact_friction": (0.4, 0.3)},
        {"floor_friction": (0.0, 0.3)},
        {"n_variants": 0},
        {"n_variants": 2.5},
    ):
        with pytest.raises(ValueError, match=next(iter(bad))):
            PhysicsPrior(**bad)
    prior = PhysicsPrior(com_offset=0.03, contact_friction=(0.2, 0.5), n_variants=40)
    vs = prior.variants()
    assert len(vs) == 40 and vs == prior.variants()  # deterministic
    r = np.hypot(*np.array([v.com_offset for v in vs]).T)
    assert r.max() <= 0.03 and r.min() < 0.01 < 0.025 < r.max()  # the disc, centre to rim
    mu = np.array([v.contact_friction for v in vs])
    assert 0.2 <= mu.min() < 0.25 and 0.45 < mu.max() <= 0.5
    # equal areas: half the offsets within 1/sqrt(2) of the radius
    assert abs(np.mean(r < 0.03 / np.sqrt(2)) - 0.5) <= 0.05
    known = PhysicsPrior(com_offset=0.0, contact_friction=(0.35, 0.35), floor_friction=(0.3, 0.3))
    assert {(v.com_offset, v.contact_friction, v.floor_friction) for v in known.variants()} == {
        ((0.0, 0.0), 0.35, 0.3)
    }


def test_the_latin_hypercube_puts_one_world_in_each_slice_of_a_range():
    with pytest.raises(ValueError, match="design"):
        PhysicsPrior(design="sobol")
    n = 16
    lhs = PhysicsPrior(design="lhs", n_variants=n).variants()
    for name, (lo, hi) in (("contact_friction", (0.25, 0.45)), ("floor_friction", (0.25, 0.45))):
        u = (np.array([getattr(v, name) for v in lhs]) - lo) / (hi - lo)
        assert sorted(np.floor(u * n).astype(int)) == list(range(n))  # one world per slice
        assert abs(u.mean() - 0.5) < 1e-12  # centred: the worlds' mean is the prior's
    # the default design is the R2 sequence robust was tuned with: the same worlds as before
    r2 = PhysicsPrior().variants()
    assert [v.com_offset for v in r2] == [v.com_offset for v in lhs]
    assert max(v.contact_friction for v in r2) < 0.42 < max(v.contact_friction for v in lhs)


def test_antithetic_worlds_mirror_the_r2_half_about_the_centre():
    for n in (16, 7):
        vs = PhysicsPrior(design="antithetic", n_variants=n).variants()
        half = PhysicsPrior(n_variants=n // 2).variants()
        assert len(vs) == n and vs[: n // 2] == half
        a = np.array([[*v.com_offset, v.contact_friction, v.floor_friction] for v in vs])
        np.testing.assert_allclose(a.mean(axis=0), [0.0, 0.0, 0.35, 0.35], atol=1e-15)
        for v, m in zip(half, vs[n // 2 : 2 * (n // 2)], strict=True):
            assert m.com_offset == (-v.com_offset[0], -v.com_offset[1])
            assert m.contact_friction == pytest.approx(0.7 - v.contact_friction, abs=1e-15)


def test_a_nominal_share_puts_that_many_worlds_at_the_centre():
    with pytest.raises(ValueError, match="nominal_share.*1.0"):
        PhysicsPrior(nominal_share=1.0)
    with pytest.raises(ValueError, match="nominal_share.*-0.1"):
        PhysicsPrior(nominal_share=-0.1)
    vs = PhysicsPrior(nominal_share=0.25).variants()
    centre = Variant((0.0, 0.0), 0.35, 0.35)
    assert len(vs) == 16 and vs[:4] == [centre] * 4
    assert vs[4:] == PhysicsPrior(n_variants=12).variants()  # the design spreads the rest
    assert PhysicsPrior(nominal_share=0.0).variants() == PhysicsPrior().variants()


DOCUMENTED_GAIN = 8  # docs/robustness/README.md: 0.75 mm / 0.12 deg against 6 mm / 1 deg


def _world_pushes(task, variant: Variant, n: int) -> tuple[np.ndarray, ...]:
    c, d, length = random_lines(task.polygon, task.pusher_radius, n, seed=3, step_size=0.18)
    return c, d, length, world_pushes(task.polygon, task.world_params, variant, c, d, length)


@pytest.mark.parametrize(
    "variant",
    [Variant((0.024, -0.014), 0.35, 0.35), Variant((-0.01, 0.02), 0.27, 0.42)],
    ids=["com", "com+friction"],
)
def test_a_variant_predicts_its_own_world(box, variant):
    """Held out: pushes in a pymunk world with the variant's physics (never used to build the
    model) are predicted eight times better by the variant's model than by the nominal one, as
    docs/robustness/README.md says (measured on these 30 pushes: 7.5 mm / 1.19 deg against
    0.62 mm / 0.099 deg for the CoM world, 12x; 7.2 mm / 0.97 deg against 0.76 mm / 0.112 deg
    with the frictions too, 9.5x and 8.7x), the variant's model within a millimetre."""
    task, models = box
    c, d, length, truth = _world_pushes(task, variant, 30)
    errors = {}
    candidates = (("nominal", models.calibrated), ("variant", variant_model(models, variant)))
    for name, model in candidates:
        e = model.predict(np.zeros(3), c, d, length) - truth
        errors[name] = (np.hypot(e[:, 0], e[:, 1]).mean(), np.abs(e[:, 2]).mean())
    assert errors["nominal"][0] > 3e-3  # the physics matters: millimetres per push
    assert errors["variant"][0] < errors["nominal"][0] / DOCUMENTED_GAIN
    assert errors["variant"][1] < errors["nominal"][1] / DOCUMENTED_GAIN
    assert errors["variant"][0] < 1e-3


def test_stacked_tables_read_each_layer_exactly(box):
    task, models = box
    a = models.calibrated
    b = variant_model(models, Variant((0.02, 0.0), 0.3, 0.4))
    stacked = TabulatedModel.stack([a, b])
    assert stacked.n_layers == 2
    rng = np.random.default_rng(0)
    c, d, length = random_lines(task.polygon, task.pusher_radius, 50, seed=1, step_size=0.18)
    layer = rng.integers(0, 2, size=50)
    got = stacked.displacement(c[:, 0], c[:, 1], d[:, 0], d[:, 1], length, layer=layer)
    for k, m in enumerate((a, b)):
        want = m.displacement(c[:, 0], c[:, 1], d[:, 0], d[:, 1], length)
        np.testing.assert_array_equal(got[layer == k], want[layer == k])
    with pytest.raises(ValueError, match="layer"):
        stacked.displacement(c[:, 0], c[:, 1], d[:, 0], d[:, 1], length, layer=2)


def test_planner_over_copies_of_one_model_plans_as_with_the_model(box):
    """Worlds that are all the nominal one change nothing (the grouping is only bookkeeping)."""
    task, models = box
    st = registry.ROBUST_SETTINGS
    one = ParticlePlanner.from_task(task, models.calibrated, st)
    many = ParticlePlanner.from_task(task, [models.calibrated] * 4, st)
    env = gym.make(push_env.ENV_ID, **registry.make("robust").env_kwargs())
    obs, _ = env.reset(seed=0)
    for k in range(3):
        a1, _ = one.predict(obs, episode_start=np.array([k == 0]))
        a2, _ = many.predict(obs, episode_start=np.array([k == 0]))
        np.testing.assert_array_equal(a1, a2)
        obs = env.step(a1)[0]
    with pytest.raises(ValueError, match="particles"):
        ParticlePlanner.from_task(task, [models.calibrated] * 65, st)


WIDE_GAIN = 2  # the wide ends: the variant's model at least this much closer than the nominal


@pytest.mark.parametrize(
    "variant",
    [
        Variant((0.0, 0.0), 0.1, 0.35),
        Variant((0.0, 0.0), 0.7, 0.35),
        Variant((0.0, 0.0), 0.35, 0.1),
        Variant((0.0, 0.0), 0.35, 0.6),
        Variant((0.08, 0.0), 0.35, 0.35),
        Variant((-0.056, 0.056), 0.7, 0.6),
    ],
    ids=["contact0.1", "contact0.7", "floor0.1", "floor0.6", "com8cm", "all-far"],
)
def test_a_variant_at_the_wide_ends_predicts_its_own_world(box, variant):
    """Held out, at the ends of the wide prior (contact 0.1-0.8, floor 0.1-0.6, CoM 8 cm): the
    variant's model, the rotation after the push on the square-root floor law, predicts pymunk
    pushes in its world at least twice as well as the nominal model, in distance and in angle
    (measured on these 30 pushes, nominal against variant: contact 0.1 16.7 mm / 2.62 deg
    against 1.9 mm / 0.62 deg; floor 0.1 11.9 mm / 0.51 deg against 3.4 mm / 0.12 deg; CoM
    8 cm 20.7 mm / 3.70 deg against 1.9 mm / 0.34 deg)."""
    task, models = box
    c, d, length, truth = _world_pushes(task, variant, 30)
    errors = {}
    for name, model in (("nominal", models.calibrated), ("variant", _wide(models, variant))):
        e = model.predict(np.zeros(3), c, d, length) - truth
        errors[name] = (np.hypot(e[:, 0], e[:, 1]).mean(), np.abs(e[:, 2]).mean())
    assert errors["variant"][0] < errors["nominal"][0] / WIDE_GAIN, errors
    assert errors["variant"][1] < errors["nominal"][1] / WIDE_GAIN, errors


def _wide(models, variant):
    k = PhysicsPrior(slide_rotation_exponent=0.5).slide_rotation_exponent
    return variant_model(models, variant, rotation_exponent=k)


def test_the_rotation_after_the_push_follows_the_square_root_floor_law(box):
    """On a slippery floor (0.1) the rotation after the push scaled by mu / mu_f (the
    translation's law, ``slide_rotation_exponent`` 1) overshoots: 0.85 deg a push against
    0.12 deg with its square root (measured on these 30 pushes)."""
    task, models = box
    v = Variant((0.0, 0.0), 0.35, 0.1)
    c, d, length, truth = _world_pushes(task, v, 30)
    angle = {}
    for k in (1.0, 0.5):
        e = variant_model(models, v, rotation_exponent=k).predict(np.zeros(3), c, d, length)
        angle[k] = np.abs(e[:, 2] - truth[:, 2]).mean()
    assert angle[1.0] > 4 * angle[0.5], angle
    with pytest.raises(ValueError, match="slide_rotation_exponent"):
        PhysicsPrior(slide_rotation_exponent=-1.0)
    assert PhysicsPrior().slide_rotation_exponent == 1.0  # the default: the law before
