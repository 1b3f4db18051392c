"""A ``compare`` row for the transfer pages' tests (imported by them; not a test module)."""

from __future__ import annotations

import numpy as np


def compare_row(task: str, agent: str, world: str, finals: list[float], seed: int) -> dict:
    """A row of ``task`` x ``agent`` in ``world`` whose episodes, from ``seed``, ended
    ``finals`` [m] from the goal; its IQM is any number (the tables show it as is)."""
    return {
        "task": task,
        "agent": agent,
        "physics": world,
        "episodes": len(finals),
        "seeds": [seed, seed + len(finals) - 1],
        "per_episode": {"final_error_m": finals},
        "iqm": {"final_error_m": {"point": float(np.mean(finals))}},
    }
