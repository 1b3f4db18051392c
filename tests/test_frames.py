"""Tests for push_env.mechanics.frames: the angle wrap, transforms and pose composition."""

import math

import numpy as np
import pytest

from push_env.mechanics.frames import (
    compose,
    rotate_vectors,
    rotation,
    to_local,
    to_world,
    wrap_angle,
    wrap_angle_mod,
)


# --- transforms -------------------------------------------------------------------------------
def test_rotation_and_wrap():
    np.testing.assert_allclose(rotation(np.pi / 2) @ [1.0, 0.0], [0.0, 1.0], atol=1e-15)
    assert rotation(np.zeros((4, 3))).shape == (4, 3, 2, 2)


def test_scalar_rotation_is_the_batched_one_bit_for_bit():
    """The scalar fast path builds the same matrix as the stacked batch (determinism)."""
    theta = np.random.default_rng(0).uniform(-10.0, 10.0, 200)
    batched = rotation(theta)
    for k, t in enumerate(theta):
        one = rotation(float(t))
        assert one.shape == (2, 2) and one.dtype == np.float64
        assert one.tobytes() == batched[k].tobytes()
    np.testing.assert_allclose(wrap_angle([np.pi, -np.pi, 3 * np.pi, 0.5, -7.0]),
                               [-np.pi, -np.pi, -np.pi, 0.5, -7.0 + 2 * np.pi])  # fmt: skip
    w = wrap_angle(np.linspace(-20, 20, 1001))
    assert np.all((w >= -np.pi) & (w < np.pi))
    assert isinstance(wrap_angle(4.0), float)


def test_to_world_values_and_shapes():
    pose = [1.0, 2.0, np.pi / 2]
    np.testing.assert_allclose(to_world(pose, [1.0, 0.0]), [1.0, 3.0], atol=1e-15)
    np.testing.assert_allclose(to_local(pose, [1.0, 3.0]), [1.0, 0.0], atol=1e-15)
    np.testing.assert_allclose(rotate_vectors(np.pi / 2, [[1.0, 0.0]]), [[0.0, 1.0]], atol=1e-15)
    rng = np.random.default_rng(0)
    poses, pts_n, pts_k = rng.normal(size=(5, 3)), rng.normal(size=(5, 2)), rng.normal(size=(3, 2))
    assert to_world(poses[0], pts_k).shape == (3, 2)
    assert to_world(poses, pts_n).shape == (5, 2)
    assert to_world(poses, pts_k).shape == (5, 3, 2)
    assert to_world(poses, pts_k[0]).shape == (5, 2)
    assert rotate_vectors(poses[:, 2], pts_k).shape == (5, 3, 2)
    nk = to_world(poses, pts_k)
    for i in range(5):
        np.testing.assert_allclose(nk[i], to_world(poses[i], pts_k))
        np.testing.assert_allclose(to_world(poses, pts_n)[i], to_world(poses[i], pts_n[i]))
        np.testing.assert_allclose(
            rotate_vectors(poses[:, 2], pts_n)[i], to_world([0, 0, poses[i, 2]], pts_n[i])
        )


def test_to_local_inverts_to_world():
    rng = np.random.default_rng(1)
    poses, pts_n, pts_k = rng.normal(size=(5, 3)), rng.normal(size=(5, 2)), rng.normal(size=(3, 2))
    np.testing.assert_allclose(to_local(poses[0], to_world(poses[0], pts_k)), pts_k)
    np.testing.assert_allclose(to_local(poses, to_world(poses, pts_n)), pts_n)
    np.testing.assert_allclose(to_local(poses, to_world(poses, pts_k)), np.tile(pts_k, (5, 1, 1)))
    np.testing.assert_allclose(to_world(poses, to_local(poses, pts_n)), pts_n)


def test_frames_bad_shapes():
    with pytest.raises(ValueError, match=r"\(2,\)"):
        to_world([1.0, 2.0], [0.0, 0.0])
    with pytest.raises(ValueError, match=r"\(4, 3\)"):
        to_world([0.0, 0.0, 0.0], np.zeros((4, 3)))


# --- the wrap and compose -------------------------------------------------------------
def test_wrap_angle_is_identity_in_range_and_scalar_path_matches_array_path():
    rng = np.random.default_rng(2)
    inside = rng.uniform(-np.pi, np.pi, 1000)
    np.testing.assert_array_equal(wrap_angle(inside), inside)  # bit for bit
    wide = rng.uniform(-30, 30, 1000)
    arr = wrap_angle(wide)
    assert [wrap_angle(float(v)) for v in wide] == arr.tolist()
    assert np.all((arr >= -np.pi) & (arr < np.pi))
    np.testing.assert_allclose(np.cos(arr), np.cos(wide), atol=1e-12)
    np.testing.assert_allclose(np.sin(arr), np.sin(wide), atol=1e-12)
    assert wrap_angle(np.pi) == -np.pi and wrap_angle(-np.pi) == -np.pi


def test_wrap_angle_mod_agrees_to_an_ulp_and_rounds_in_range():
    rng = np.random.default_rng(3)
    wide = rng.uniform(-30, 30, 1000)
    a, b = wrap_angle(wide), wrap_angle_mod(wide)
    near_edge = np.abs(np.abs(a) - np.pi) < 1e-9  # either side of the cut
    np.testing.assert_allclose(a[~near_edge], b[~near_edge], rtol=0, atol=4e-15)
    assert [wrap_angle_mod(float(v)) for v in wide] == b.tolist()
    assert np.all((b >= -np.pi) & (b < np.pi))
    assert wrap_angle_mod(0.1) != 0.1  # (0.1 + pi) - pi: why it is not the convention


def test_compose_matches_to_world_and_wraps():
    rng = np.random.default_rng(4)
    poses, rel = rng.normal(size=(6, 3)) * 3, rng.normal(size=(6, 3))
    out = compose(poses, rel)
    assert out.shape == (6, 3)
    for i in range(6):
        np.testing.assert_allclose(out[i, :2], to_world(poses[i], rel[i, :2]), atol=1e-14)
        assert math.isclose(out[i, 2], wrap_angle(poses[i, 2] + rel[i, 2]), abs_tol=0)
    np.testing.assert_array_equal(compose(poses[0], rel), compose(np.tile(poses[0], (6, 1)), rel))
    assert compose(poses[0], rel[0]).shape == (3,)
    np.testing.assert_allclose(compose([1.0, 2.0, np.pi / 2], [1.0, 0.0, np.pi]),
                               [1.0, 3.0, -np.pi / 2], atol=1e-15)  # fmt: skip
    with pytest.raises(ValueError, match="shape"):
        compose([0.0, 0.0], [0.0, 0.0, 0.0])


# a real interpreter in which Gymnasium and pymunk cannot be imported: it imports every module of
# push_env.mechanics (and the config), then prints what it imported and what loaded above floor 1
_BLOCKED_IMPORT = """
import importlib, importlib.abc, json, pkgutil, sys

class Block(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path=None, target=None):
        if name.split(".")[0] in ("gymnasium", "pymunk"):
            raise ImportError(f"{name} is blocked")
        return None

sys.meta_path.insert(0, Block())
import push_env.mechanics as mechanics
names = [m.name for m in pkgutil.walk_packages(mechanics.__path__, "push_env.mechanics.")]
for name in names + ["push_env.config", "push_env.constants", "push_env.world_params"]:
    importlib.import_module(name)
above = ("pymunk", "gymnasium", "baselines", "calibrate", "agents", "experiments",
         "sensorless_push", "push_env.env", "push_env.world", "push_env.tasks")
print(json.dumps({"imported": names, "above": [m for m in above if m in sys.modules]}))
"""


def test_mechanics_import_with_gymnasium_and_pymunk_blocked():
    """Every module of push_env.mechanics imports in a real interpreter whose import system
    refuses Gymnasium and pymunk (push_env/__init__ registers the env only when Gymnasium
    imports), and nothing above floor 1 loads."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parents[1]
    out = subprocess.run(
        [sys.executable, "-c", _BLOCKED_IMPORT], capture_output=True, text=True, cwd=root
    )
    assert out.returncode == 0, out.stderr
    seen = json.loads(out.stdout)
    on_disk = {
        ".".join(("push_env", *f.relative_to(root / "push_env").with_suffix("").parts))
        for f in (root / "push_env" / "mechanics").rglob("*.py")
        if f.name != "__init__.py"
    }
    assert on_disk <= set(seen["imported"]), on_disk - set(seen["imported"])
    assert seen["above"] == []
