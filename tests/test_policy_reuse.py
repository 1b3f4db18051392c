"""A policy is built once per task and process, whatever world ``randomize`` draws: the presets
of one task share it, and its episodes equal those of a policy built afresh for each world."""

from __future__ import annotations

import json
from dataclasses import replace

from baselines import registry
from experiments import evaluation as E
from experiments.robustness import preset_randomize

TASK = {"shape": "box", "path": "straight"}
PRESETS = ("nominal", "floor", "com")


def _units(policy: str) -> list[E.EpisodeUnit]:
    return [
        E.EpisodeUnit(
            policy, json.dumps({**TASK, "randomize": preset_randomize(p)}, sort_keys=True), (3,)
        )
        for p in PRESETS
    ]


def _rows(results: list) -> list:
    return [(r.final_error_m, r.pushes, r.mean_lateral_error_m) for r in results]


def test_presets_of_one_task_share_one_build(monkeypatch):
    builds = []
    real = registry.make

    def counting(name):
        spec = real(name)

        def build(task):
            builds.append(name)
            return spec.build(task)

        return replace(spec, build=build)

    E.forget_policies()
    monkeypatch.setattr(registry, "make", counting)
    shared = [_rows(E.run_episode_unit(u)) for u in _units("analytic")]
    assert builds == ["analytic"]  # three worlds, one build
    fresh = []
    for u in _units("analytic"):
        E.forget_policies()
        fresh.append(_rows(E.run_episode_unit(u)))
    assert len(builds) == 1 + len(PRESETS)
    assert shared == fresh  # the same episodes as fresh builds, world by world
    assert len({json.dumps(r) for r in shared}) > 1  # the worlds do differ
    E.forget_policies()


def test_another_task_builds_again(monkeypatch):
    builds = []
    real = registry.make

    def counting(name):
        spec = real(name)
        return replace(spec, build=lambda task: builds.append(name) or spec.build(task))

    E.forget_policies()
    monkeypatch.setattr(registry, "make", counting)
    E.run_episode_unit(E.EpisodeUnit("analytic", json.dumps(TASK, sort_keys=True), (0,)))
    other = {**TASK, "step_size": 0.1}
    E.run_episode_unit(E.EpisodeUnit("analytic", json.dumps(other, sort_keys=True), (0,)))
    assert builds == ["analytic", "analytic"]
    E.forget_policies()
