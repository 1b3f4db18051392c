"""The one action codec: an env action <-> (perimeter fraction s, push length).

Continuous actions are 1 or 2 numbers in [-1, 1]: ``a[0] = 2 s - 1`` names the contact by its
perimeter fraction (1 wraps to 0) and, with ``push_length_action``, ``a[1] = 2 L / step - 1``
the push length L (at least ``MIN_PUSH_LENGTH``; without it every push is ``step_size`` long).
Discrete actions (``n_actions`` given) are integers k in [0, n): contact ``(k + 0.5) / n``,
length ``step_size``. No gymnasium here: the env builds its space from :attr:`ActionCodec.shape`
(``()`` = ``Discrete(n_actions)``, else ``Box(-1, 1, shape, float32)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from push_env.constants import MIN_PUSH_LENGTH

__all__ = ["ActionCodec", "candidate_fractions"]


def candidate_fractions(n: int) -> np.ndarray:
    """The contacts of ``Discrete(n)``: perimeter fractions ``(arange(n) + 0.5) / n``."""
    if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    return (np.arange(n) + 0.5) / n


@dataclass(frozen=True)
class ActionCodec:
    """Decode env actions into (s, push length) and encode them back (planners, policies).

    ``step_size`` [m] is the full push; ``n_actions`` (None: continuous) the number of discrete
    contacts. A discrete action names a contact only, so ``push_length_action`` is False for it.
    """

    step_size: float
    push_length_action: bool = False
    n_actions: int | None = None

    def __post_init__(self) -> None:
        v = self.step_size
        if isinstance(v, bool) or not isinstance(v, int | float | np.floating) or not v > 0:
            raise ValueError(f"step_size must be a positive number, got {v!r}")
        if not math.isfinite(v):
            raise ValueError(f"step_size must be finite, got {v!r}")
        object.__setattr__(self, "step_size", float(v))
        n = self.n_actions
        if n is not None:
            if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
                raise ValueError(f"n_actions must be a positive integer or None, got {n!r}")
            object.__setattr__(self, "n_actions", int(n))
            object.__setattr__(self, "push_length_action", False)
        else:
            object.__setattr__(self, "push_length_action", bool(self.push_length_action))

    @property
    def discrete(self) -> bool:
        return self.n_actions is not None

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of one action: () for discrete, (1,) or (2,) (with a push length) else."""
        if self.n_actions is not None:
            return ()
        return (2,) if self.push_length_action else (1,)

    def candidates(self) -> np.ndarray:
        """Perimeter fractions of the discrete actions, index k -> (k + 0.5) / n."""
        if self.n_actions is None:
            raise ValueError("a continuous codec has no finite set of candidate contacts")
        return candidate_fractions(self.n_actions)

    def decode(self, action: Any) -> tuple[float, float]:
        """(perimeter fraction s in [0, 1), push length [m]) of one action.

        ValueError naming the action if it has the wrong shape, is not finite, or is a
        discrete index outside [0, n). Continuous components are clipped to [-1, 1].
        """
        if self.n_actions is not None:
            k = int(np.asarray(action).reshape(-1)[0]) if np.ndim(action) else int(action)
            if not 0 <= k < self.n_actions:
                raise ValueError(f"action must be in [0, {self.n_actions}), got {action!r}")
            return (k + 0.5) / self.n_actions, self.step_size
        a = np.asarray(action, dtype=float).reshape(-1)
        if a.shape != self.shape:
            raise ValueError(f"action must have shape {self.shape}, got {action!r}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action must be finite, got {action!r}")
        a = np.clip(a, -1.0, 1.0)
        s = float((a[0] + 1.0) / 2.0) % 1.0
        length = self.step_size
        if self.push_length_action:
            length = max(self.step_size * float(a[1] + 1.0) / 2.0, MIN_PUSH_LENGTH)
        return s, length

    def fractions(self, actions: ArrayLike) -> np.ndarray:
        """Perimeter fractions of a batch of actions ((N,) indices or (N, k) arrays), unchecked
        beyond clipping: what a policy wrapper needs to translate between action spaces.
        Computed in float64 like :meth:`decode` (the contact the env will use)."""
        a = np.asarray(actions, dtype=float)
        if self.n_actions is not None:
            return (a + 0.5) / self.n_actions
        return ((np.clip(a[..., 0], -1.0, 1.0) + 1.0) / 2.0) % 1.0

    def encode(self, s: ArrayLike, length: ArrayLike | None = None) -> np.ndarray:
        """The action(s) that decode to contact ``s`` (and ``length``, if the codec has one).

        Continuous: float64 array (..., k) with ``2 s - 1`` and ``2 length / step - 1``
        (``length`` None: a full step; ignored without ``push_length_action``). Discrete: the
        index (int64 array of s's shape) of the contact cell holding s, ``floor(s n)``. The
        caller casts to the space's dtype (float32) once. ValueError if s is outside [0, 1]
        or the length outside [0, step_size] (beyond rounding).
        """
        sa = np.asarray(s, dtype=float)
        if not np.all((sa >= 0.0) & (sa <= 1.0)):  # also NaN
            raise ValueError(f"perimeter fraction s must be in [0, 1], got {s!r}")
        if self.n_actions is not None:
            n = self.n_actions
            return np.clip(np.floor(sa * n), 0, n - 1).astype(np.int64)
        cols = [2.0 * sa - 1.0]
        if self.push_length_action:
            ln = np.asarray(self.step_size if length is None else length, dtype=float)
            tol = 1e-9 * self.step_size
            if not np.all((ln >= -tol) & (ln <= self.step_size + tol)):
                raise ValueError(f"length must be in [0, {self.step_size}], got {length!r}")
            cols.append(np.broadcast_to(2.0 * ln / self.step_size - 1.0, sa.shape))
        return np.stack(cols, axis=-1)
