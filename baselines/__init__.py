"""Scripted policies with Stable-Baselines3's ``predict`` signature (no torch needed)."""

from baselines.sampling import RandomPolicy, SamplingPlanner, decode_pose

__all__ = ["RandomPolicy", "SamplingPlanner", "decode_pose"]
