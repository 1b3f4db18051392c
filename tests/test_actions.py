"""Tests for push_env.mechanics.actions: the one action codec."""

import numpy as np
import pytest

from push_env.constants import MIN_PUSH_LENGTH
from push_env.mechanics.actions import ActionCodec, candidate_fractions

STEP = 0.18


def test_continuous_round_trip_with_and_without_length():
    rng = np.random.default_rng(0)
    s = rng.uniform(0.0, 1.0, 200)
    ln = rng.uniform(MIN_PUSH_LENGTH, STEP, 200)
    both = ActionCodec(STEP, push_length_action=True)
    a = both.encode(s, ln)
    assert a.shape == (200, 2) and np.all(np.abs(a) <= 1.0)
    for i in range(200):
        si, li = both.decode(a[i])
        assert si == pytest.approx(s[i], abs=1e-15) and li == pytest.approx(ln[i], abs=1e-15)
    contact = ActionCodec(STEP)
    assert contact.shape == (1,) and contact.encode(0.25).shape == (1,)
    for v in s[:20]:
        assert contact.decode(contact.encode(v)) == pytest.approx((v, STEP), abs=1e-15)
    assert contact.decode([1.0]) == (0.0, STEP)  # s = 1 wraps to 0
    assert both.encode(0.5).tolist() == [0.0, 1.0]  # no length: a full step


def test_continuous_decode_clips_and_floors_the_length():
    codec = ActionCodec(STEP, push_length_action=True)
    assert codec.decode(np.array([3.0, -1.0], dtype=np.float32)) == (0.0, MIN_PUSH_LENGTH)
    assert codec.decode([-1.0, 5.0]) == (0.0, STEP)
    s, _ = codec.decode([-0.5, 0.0])
    assert s == 0.25


def test_discrete_round_trip_and_candidates():
    codec = ActionCodec(STEP, push_length_action=True, n_actions=8)
    assert codec.discrete and codec.shape == () and not codec.push_length_action
    np.testing.assert_array_equal(codec.candidates(), (np.arange(8) + 0.5) / 8)
    np.testing.assert_array_equal(candidate_fractions(8), codec.candidates())
    for k in range(8):
        s, ln = codec.decode(k)
        assert (s, ln) == ((k + 0.5) / 8, STEP)
        assert int(codec.encode(s)) == k
        assert codec.decode(np.array([k])) == (s, ln)
    np.testing.assert_array_equal(codec.encode(codec.candidates()), np.arange(8))
    np.testing.assert_array_equal(codec.fractions(np.arange(8)), codec.candidates())
    with pytest.raises(ValueError, match="no finite set"):
        ActionCodec(STEP).candidates()


def test_fractions_match_decode_for_a_batch():
    codec = ActionCodec(STEP, push_length_action=True)
    a = np.random.default_rng(1).uniform(-1.2, 1.2, (50, 2)).astype(np.float32)
    np.testing.assert_array_equal(codec.fractions(a), [codec.decode(x)[0] for x in a])


@pytest.mark.parametrize(
    "codec, action, match",
    [
        (ActionCodec(STEP), [0.1, 0.2], r"shape \(1,\).*0\.2"),
        (ActionCodec(STEP, push_length_action=True), [0.1], r"shape \(2,\).*\[0\.1\]"),
        (ActionCodec(STEP), [float("nan")], "finite.*nan"),
        (ActionCodec(STEP, push_length_action=True), [0.0, np.inf], "finite.*inf"),
        (ActionCodec(STEP, n_actions=4), 4, r"\[0, 4\).*4"),
        (ActionCodec(STEP, n_actions=4), -1, r"\[0, 4\).*-1"),
    ],
)
def test_bad_actions_raise_naming_the_value(codec, action, match):
    with pytest.raises(ValueError, match=match):
        codec.decode(action)


def test_bad_codecs_and_encodes_raise():
    for bad in (0.0, -0.1, float("inf"), "0.18", True):
        with pytest.raises(ValueError, match="step_size"):
            ActionCodec(bad)
    for bad in (0, 2.5, True):
        with pytest.raises(ValueError, match="n_actions"):
            ActionCodec(STEP, n_actions=bad)
    with pytest.raises(ValueError, match=r"s must be in \[0, 1\].*1\.5"):
        ActionCodec(STEP).encode(1.5)
    with pytest.raises(ValueError, match=r"length must be in \[0, 0\.18\].*0\.3"):
        ActionCodec(STEP, push_length_action=True).encode(0.5, 0.3)
