"""Test-session settings shared by every test file."""

from __future__ import annotations

import os
import tempfile

# The calibrated models look in the user's cache before the shipped data: a developer who ran
# `sensorless-push calibrate --save` would otherwise see the pinned planner numbers move. The
# suite gets a cache of its own (shared by the xdist workers and kept between runs: its entries
# are keyed by the world they were identified in, so a stale one is never loaded).
os.environ["SENSORLESS_PUSH_CACHE"] = os.path.join(
    tempfile.gettempdir(), f"sensorless-push-test-cache-{os.getuid()}"
)
