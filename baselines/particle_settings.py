"""The settings of the particle planner (:class:`baselines.particles.ParticlePlanner`)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

__all__ = ["END_STATISTICS", "ParticleSettings"]

END_STATISTICS = ("mean", "median")  # ParticleSettings.end_statistic
_PRICES = ("orientation_weight", "lateral_weight", "risk_weight", "end_risk_weight")


@dataclass(frozen=True)
class ParticleSettings:
    """Tuning of :class:`ParticlePlanner` (SI units)."""

    n_particles: int = 64
    n_contacts: int = 200
    lookahead_steps: float = 0.5  # target this many steps along the path (the paper: 1)
    orientation_weight: float = 10.0  # price of orientation variance, in squared gyration radii
    lateral_weight: float = 1.0  # price of squared error across the path, relative to along it
    n_end_contacts: int = 24  # contacts tried with every stroke on the final approach
    n_end_lengths: int = 18  # strokes tried on the final approach (push_length_action)
    accept_error: float = 0.01  # [m] end with a push whose particle mean lands this close
    end_margin: float = 0.01  # [m] pushes this close to ending the episode count as ending it
    process_noise: tuple[float, float] = (0.0, 0.0)  # [m, rad] per push, model error
    seed: int = 0
    # how the last push places the particles on the goal: "mean" (least mean squared distance,
    # the mean on the goal) or "median" (least mean distance, each axis' median on the goal)
    end_statistic: str = "mean"
    # prices of risk (baselines.risk.cvar over the particles, at level risk_level): of the
    # squared error to the target, and of the distance to the end on the final push (0: none)
    risk_weight: float = 0.0
    end_risk_weight: float = 0.0
    risk_level: float = 0.9  # [-] the CVaR's share: the worst 1 - risk_level of the particles
    # the worlds whose particles the last push places on the goal: the first end_worlds of the
    # planner's models (a prior's core, the others only priced on the way); 0 = every world
    end_worlds: int = 0

    def __post_init__(self) -> None:
        for name in ("n_particles", "n_contacts", "n_end_contacts", "n_end_lengths"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int | np.integer) or v < 1:
                raise ValueError(f"{name} must be a positive integer, got {v!r}")
        for name in (*_PRICES, "accept_error", "end_margin"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ValueError(f"{name} must be finite and >= 0, got {v!r}")
        if isinstance(self.end_worlds, bool) or not isinstance(self.end_worlds, int | np.integer):
            raise ValueError(f"end_worlds must be an integer >= 0, got {self.end_worlds!r}")
        if self.end_worlds < 0:
            raise ValueError(f"end_worlds must be an integer >= 0, got {self.end_worlds!r}")
        if not (0.0 <= self.risk_level < 1.0):
            raise ValueError(f"risk_level must be in [0, 1), got {self.risk_level!r}")
        if not (math.isfinite(self.lookahead_steps) and self.lookahead_steps > 0):
            raise ValueError(f"lookahead_steps must be positive, got {self.lookahead_steps!r}")
        pn = self.process_noise
        if len(pn) != 2 or not all(math.isfinite(v) and v >= 0 for v in pn):
            raise ValueError(f"process_noise must be two values >= 0, got {pn!r}")
        if self.end_statistic not in END_STATISTICS:
            raise ValueError(
                f"end_statistic must be one of {list(END_STATISTICS)}, got {self.end_statistic!r}"
            )
