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


def test_discrete_strokes_round_trip():
    codec = ActionCodec(STEP, n_actions=8, n_lengths=4)
    assert codec.discrete and codec.push_length_action and codec.size == 32 and codec.shape == ()
    np.testing.assert_allclose(codec.lengths(), [0.045, 0.09, 0.135, 0.18], rtol=0, atol=1e-15)
    assert codec.lengths()[-1] == STEP  # the last stroke is exactly the full step
    for k in range(32):
        s, ln = codec.decode(k)
        assert s == (k // 4 + 0.5) / 8 and ln == codec.lengths()[k % 4]
        assert int(codec.encode(s, ln)) == k
    assert int(codec.encode(0.3)) == 2 * 4 + 3  # no length: the full step
    # a length between strokes takes the nearest, and nearest_length says which
    assert codec.decode(int(codec.encode(0.3, 0.1)))[1] == codec.nearest_length(0.1) == 0.09
    assert codec.nearest_length(0.001) == 0.045 and codec.nearest_length(1.0) == STEP
    np.testing.assert_array_equal(codec.fractions(np.arange(32)), np.repeat(codec.candidates(), 4))
    # one stroke is the contact-only codec, bit for bit
    one, plain = ActionCodec(STEP, n_actions=8, n_lengths=1), ActionCodec(STEP, n_actions=8)
    assert one == plain and [one.decode(k) for k in range(8)] == [plain.decode(k) for k in range(8)]
    assert not one.push_length_action and one.size == 8
    with pytest.raises(ValueError, match=r"\[0, 32\).*32"):
        codec.decode(32)


def test_bad_stroke_counts_raise():
    for bad in (0, 2.5, True, -1):
        with pytest.raises(ValueError, match="n_lengths"):
            ActionCodec(STEP, n_actions=8, n_lengths=bad)
    with pytest.raises(ValueError, match="n_lengths applies to discrete"):
        ActionCodec(STEP, push_length_action=True, n_lengths=4)
    with pytest.raises(ValueError, match="no finite set of strokes"):
        ActionCodec(STEP).lengths()
