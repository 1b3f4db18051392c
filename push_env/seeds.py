"""The episode seeds as data: which block each seed belongs to, and the check that keeps the
reporting seeds out of tuning, search and training.

An episode's seed (``env.reset(seed=...)``) draws its start noise and its world; the blocks
below are disjoint ranges, each for one use:

============  ==================  ====================================================
block         seeds               use
============  ==================  ====================================================
tuning        0 - 999             developing and tuning policies (the CLI's default
                                  ``--seed 0``; the tuning studies use 0-19, 0-49)
reporting     1000 - 1999         the final numbers, read once after tuning ends
                                  (1000-1019 in the reports); refused by tuning,
                                  search and training (:func:`check_not_reporting`)
validation    10000 - 10999       the training callback's evaluations and model
                                  selection (10000-10019)
resumed       2**20 - 2**31 - 1   the env seeds of a resumed training session
                                  (:func:`resumed_seeds`)
============  ==================  ====================================================

A fresh training run seeds its envs with its training seed (0, 1, 2, ...: the tuning block);
a resumed session draws fresh seeds in the resumed block instead of re-using them. The
calibration's held-out pushes (``calibrate.identify.HELD_OUT_SEED_OFFSET``) seed a push
sampler, not an episode, so they are no block's.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

__all__ = [
    "BLOCKS",
    "REPORTING",
    "RESUMED",
    "TUNING",
    "VALIDATION",
    "block_of",
    "check_not_reporting",
    "command_seeds",
    "describe",
    "resumed_seeds",
]

TUNING = range(0, 1000)
REPORTING = range(1000, 2000)
VALIDATION = range(10_000, 11_000)
RESUMED = range(2**20, 2**31)  # 2**31: numpy and Gymnasium take any seed below 2**32
BLOCKS: dict[str, range] = {
    "tuning": TUNING,
    "reporting": REPORTING,
    "validation": VALIDATION,
    "resumed": RESUMED,
}
MAX_ENVS = 1024  # the most envs a resumed session seeds (a VecEnv adds its rank to the seed)


def block_of(seed: int) -> str | None:
    """The name of the block ``seed`` lies in, or None outside every block."""
    for name, block in BLOCKS.items():
        if seed in block:
            return name
    return None


def describe(seeds: Iterable[int]) -> str:
    """``seeds`` as sorted runs, e.g. ``1000-1019, 1500``."""
    runs: list[list[int]] = []
    for s in sorted(set(int(s) for s in seeds)):
        if runs and s == runs[-1][1] + 1:
            runs[-1][1] = s
        else:
            runs.append([s, s])
    return ", ".join(str(a) if a == b else f"{a}-{b}" for a, b in runs)


def check_not_reporting(seeds: Iterable[int], where: str) -> None:
    """Raise a one-line ValueError naming the reporting seeds among ``seeds`` and the entry
    point ``where`` (e.g. ``"train.py --seed"``): tuning, search and training never see them."""
    bad = [int(s) for s in seeds if int(s) in REPORTING]
    if bad:
        raise ValueError(
            f"{where}: seeds {describe(bad)} are reporting seeds ({REPORTING.start}-"
            f"{REPORTING.stop - 1}), kept for the final numbers; use seeds outside that block"
        )


def command_seeds(command: str) -> range:
    """The episode seeds a recorded command ran (``sensorless-push evaluate ... --episodes N
    [--seed S]``): N seeds from S, the CLI's default first seed 0 when it has no ``--seed``."""
    words = command.split()
    given = {w: words[k + 1] for k, w in enumerate(words[:-1]) if w in ("--episodes", "--seed")}
    if "--episodes" not in given:
        raise ValueError(f"the command names no --episodes: {command!r}")
    first = int(given.get("--seed", 0))
    return range(first, first + int(given["--episodes"]))


def resumed_seeds(seed: int, session: int, n_envs: int = 1) -> list[int]:
    """The env seeds of a training run's session ``session`` (0 the fresh start), ``n_envs``
    consecutive ones (a VecEnv seeds env ``i`` with its first seed + ``i``).

    Session 0 keeps the run's own seeds ``seed, seed + 1, ...`` (checked not reporting). A
    resumed session ``k >= 1`` draws from child ``k - 1`` of ``numpy.random.SeedSequence(seed)
    .spawn(k)``, mapped into the resumed block: independent of every other session's stream
    and never a reporting, tuning or validation seed."""
    for name, v in (("seed", seed), ("session", session)):
        if isinstance(v, bool) or not isinstance(v, int | np.integer) or v < 0:
            raise ValueError(f"{name} must be an integer >= 0, got {v!r}")
    if isinstance(n_envs, bool) or not isinstance(n_envs, int | np.integer):
        raise ValueError(f"n_envs must be an integer in 1..{MAX_ENVS}, got {n_envs!r}")
    if not 1 <= n_envs <= MAX_ENVS:
        raise ValueError(f"n_envs must be an integer in 1..{MAX_ENVS}, got {n_envs!r}")
    if session == 0:
        seeds = [int(seed) + i for i in range(n_envs)]
        check_not_reporting(seeds, "a training run's seed")
        return seeds
    child = np.random.SeedSequence(int(seed)).spawn(int(session))[-1]
    span = len(RESUMED) - MAX_ENVS  # so that every rank's seed stays in the block
    first = RESUMED.start + int(child.generate_state(1, np.uint64)[0] % span)
    return [first + i for i in range(n_envs)]
