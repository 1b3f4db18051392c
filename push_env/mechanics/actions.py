"""The one action codec: an env action <-> (perimeter fraction s, push length).

Continuous actions are 1 or 2 numbers in [-1, 1]: ``a[0] = 2 s - 1`` names the contact by its
perimeter fraction (1 wraps to 0) and, with ``push_length_action``, ``a[1] = 2 L / step - 1``
the push length L (at least ``MIN_PUSH_LENGTH``; without it every push is ``step_size`` long).
Discrete actions (``n_actions`` contacts given) are integers k in [0, n L), L = ``n_lengths``
strokes per contact (1 by default): contact ``(k // L + 0.5) / n``, length
``(k % L + 1) / L * step_size`` (with L = 1: contact ``(k + 0.5) / n``, a full step). No gymnasium
here: the env builds its space from :attr:`ActionCodec.shape` (``()`` = ``Discrete(size)``, else
``Box(-1, 1, shape, float32)``).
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
    contacts and ``n_lengths`` the discrete strokes per contact. A discrete action carries a
    push length exactly when ``n_lengths > 1``: ``push_length_action`` is set from it.
    """

    step_size: float
    push_length_action: bool = False
    n_actions: int | None = None
    n_lengths: int = 1

    def __post_init__(self) -> None:
        v = self.step_size
        if isinstance(v, bool) or not isinstance(v, int | float | np.floating) or not v > 0:
            raise ValueError(f"step_size must be a positive number, got {v!r}")
        if not math.isfinite(v):
            raise ValueError(f"step_size must be finite, got {v!r}")
        object.__setattr__(self, "step_size", float(v))
        n, lengths = self.n_actions, self.n_lengths
        if isinstance(lengths, bool) or not isinstance(lengths, int | np.integer) or lengths < 1:
            raise ValueError(f"n_lengths must be a positive integer, got {lengths!r}")
        object.__setattr__(self, "n_lengths", int(lengths))
        if n is not None:
            if isinstance(n, bool) or not isinstance(n, int | np.integer) or n < 1:
                raise ValueError(f"n_actions must be a positive integer or None, got {n!r}")
            object.__setattr__(self, "n_actions", int(n))
            object.__setattr__(self, "push_length_action", self.n_lengths > 1)
        else:
            if self.n_lengths != 1:
                raise ValueError(
                    "n_lengths applies to discrete actions (a continuous action sets the length "
                    f"with push_length_action), got n_lengths={lengths!r}"
                )
            object.__setattr__(self, "push_length_action", bool(self.push_length_action))

    @property
    def discrete(self) -> bool:
        return self.n_actions is not None

    @property
    def size(self) -> int | None:
        """Number of discrete actions (contacts x strokes), None for a continuous codec."""
        return None if self.n_actions is None else self.n_actions * self.n_lengths

    def lengths(self) -> np.ndarray:
        """[m] The strokes of a discrete action, ``(arange(L) + 1) / L * step_size``."""
        if self.n_actions is None:
            raise ValueError("a continuous codec has no finite set of strokes")
        return (np.arange(self.n_lengths) + 1.0) / self.n_lengths * self.step_size

    def stroke(self, length: float | None) -> int:
        """Index of the stroke nearest ``length`` [m] (None: the full step); 0 for a codec
        without discrete strokes."""
        if self.n_lengths == 1 or length is None:
            return self.n_lengths - 1
        return int(self._strokes(np.asarray(length, dtype=float)))

    def _strokes(self, length: np.ndarray) -> np.ndarray:
        k = self.n_lengths
        return np.clip(np.rint(length / self.step_size * k) - 1, 0, k - 1).astype(np.int64)

    def nearest_length(self, length: float) -> float:
        """[m] The stroke an action can make closest to ``length``: one of :meth:`lengths` for a
        discrete codec, ``length`` itself (clipped to the step) for a continuous one with a
        push length, else the full step."""
        if self.n_actions is not None:
            return float(self.lengths()[self.stroke(length)])
        return (
            float(min(max(length, 0.0), self.step_size))
            if self.push_length_action
            else (self.step_size)
        )

    @property
    def shape(self) -> tuple[int, ...]:
        """Shape of one action: () for discrete, (1,) or (2,) (with a push length) else."""
        if self.n_actions is not None:
            return ()
        return (2,) if self.push_length_action else (1,)

    def candidates(self) -> np.ndarray:
        """Perimeter fractions of the discrete contacts, contact j -> (j + 0.5) / n (action
        ``j * n_lengths + i`` pushes at contact j with stroke i)."""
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
            size = self.n_actions * self.n_lengths
            if not 0 <= k < size:
                raise ValueError(f"action must be in [0, {size}), got {action!r}")
            contact, stroke = divmod(k, self.n_lengths)
            return (contact + 0.5) / self.n_actions, (
                stroke + 1.0
            ) / self.n_lengths * self.step_size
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
            return (np.floor_divide(a, self.n_lengths) + 0.5) / self.n_actions
        return ((np.clip(a[..., 0], -1.0, 1.0) + 1.0) / 2.0) % 1.0

    def encode(self, s: ArrayLike, length: ArrayLike | None = None) -> np.ndarray:
        """The action(s) that decode to contact ``s`` (and ``length``, if the codec has one).

        Continuous: float64 array (..., k) with ``2 s - 1`` and ``2 length / step - 1``
        (``length`` None: a full step; ignored without ``push_length_action``). Discrete: the
        index (int64 array of s's shape) of the contact cell holding s, ``floor(s n)``, times
        ``n_lengths`` plus the stroke nearest ``length`` (None: the full step). The caller casts
        to the space's dtype (float32) once. ValueError if s is outside [0, 1] or the length
        outside [0, step_size] (beyond rounding).
        """
        sa = np.asarray(s, dtype=float)
        if not np.all((sa >= 0.0) & (sa <= 1.0)):  # also NaN
            raise ValueError(f"perimeter fraction s must be in [0, 1], got {s!r}")
        ln = None
        if self.push_length_action:
            ln = np.asarray(self.step_size if length is None else length, dtype=float)
            tol = 1e-9 * self.step_size
            if not np.all((ln >= -tol) & (ln <= self.step_size + tol)):
                raise ValueError(f"length must be in [0, {self.step_size}], got {length!r}")
        if self.n_actions is not None:
            n, k = self.n_actions, self.n_lengths
            cell = np.clip(np.floor(sa * n), 0, n - 1).astype(np.int64)
            if ln is None:
                return cell
            return cell * k + np.broadcast_to(self._strokes(ln), cell.shape)
        cols = [2.0 * sa - 1.0]
        if ln is not None:
            cols.append(np.broadcast_to(2.0 * ln / self.step_size - 1.0, sa.shape))
        return np.stack(cols, axis=-1)
