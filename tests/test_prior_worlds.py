"""Worlds outside ``robust``'s physics prior: the named worlds reach the drawn world, whether a
world lies inside the prior is computed from the prior the registry builds ``robust`` with, and
the robustness suite records that verdict for every row and every table shows it."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

import push_env
from baselines import registry
from calibrate.variants import PhysicsPrior
from experiments import robustness as suite
from experiments.report import robustness as report
from push_env.prior_check import prior_verdict
from push_env.randomize import OUT_OF_PRIOR, PRESETS, parse_randomize, randomize_preset
from sensorless_push import cli

#: A prior wide enough to hold every out-of-prior world's CoM and coefficients.
WIDE = PhysicsPrior(com_offset=0.09, contact_friction=(0.05, 0.8), floor_friction=(0.1, 0.7))


def test_the_prior_worlds_are_inside_and_the_new_ones_outside():
    for name in ("floor", "contact", "com"):  # the presets at the prior's own ranges
        assert prior_verdict(PRESETS[name], registry.PRIOR).inside, name
    assert prior_verdict({}, registry.PRIOR).inside  # the nominal world
    for name, randomize in OUT_OF_PRIOR.items():
        verdict = prior_verdict(randomize, registry.PRIOR)
        assert not verdict.inside and verdict.outside, name
        assert next(iter(randomize)) in verdict.outside[0]  # it names the parameter beyond


def test_a_wider_prior_holds_the_new_materials_but_no_actuation_error():
    for name, randomize in OUT_OF_PRIOR.items():
        inside = prior_verdict(randomize, WIDE).inside
        assert inside == (name != "actuation_2x"), name
    # the prior's bounds are inclusive, and a range must lie wholly inside
    edge = dataclasses.replace(registry.PRIOR, contact_friction=(0.25, 0.7))
    assert prior_verdict({"contact_friction": 0.7}, edge).inside
    assert not prior_verdict({"contact_friction": (0.2, 0.3)}, edge).inside
    # what randomize does not draw is the task's nominal value, checked too
    assert not prior_verdict({}, registry.PRIOR, floor_friction=0.6).inside


def test_the_suite_reads_the_prior_the_registry_builds_robust_with(monkeypatch):
    # robust is told the wide prior: the friction and CoM worlds lie inside it, not actuation
    assert suite.world_prior("com_8cm")["inside"] and suite.world_prior("contact_0.7")["inside"]
    assert not suite.world_prior("actuation_2x")["inside"]
    assert suite.prior_of()["com_offset_m"] == registry.ROBUST_PRIOR.com_offset
    monkeypatch.setattr(registry, "ROBUST_PRIOR", registry.PRIOR)  # the narrow one
    assert not suite.world_prior("com_8cm")["inside"]
    assert suite.prior_of()["com_offset_m"] == registry.PRIOR.com_offset


@pytest.mark.parametrize("name", sorted(OUT_OF_PRIOR))
def test_each_named_world_reaches_the_drawn_world(name):
    randomize = randomize_preset(name)
    assert parse_randomize(name) == randomize  # --randomize NAME on every command
    env = gym.make(push_env.ENV_ID, randomize=randomize)
    radii = []
    for seed in (0, 1):
        env.reset(seed=seed)
        world, truth = env.unwrapped.world, env.unwrapped.world_truth
        for key in ("contact_friction", "floor_friction"):
            if key in randomize:
                assert truth[key] == getattr(world.params, key) == randomize[key]
        if "floor_friction" in randomize:
            np.testing.assert_array_equal(world.cell_friction, randomize["floor_friction"])
        if "com_offset" in randomize:
            com = truth["com_offset"]
            assert np.hypot(*com) == pytest.approx(randomize["com_offset"][0], abs=1e-12)
            centre = (world.cell_weights[:, None] * world.cell_anchors).sum(0)
            np.testing.assert_allclose(centre, com, atol=1e-12)  # the floor carries it there
            radii.append(com)
        else:
            assert truth["com_offset"] is None
    if radii:  # a fixed distance, a direction drawn per episode
        assert np.max(np.abs(radii[0] - radii[1])) > 1e-3
    noise = {k: v for k, v in randomize.items() if k in ("push_angle_noise", "contact_noise")}
    if noise:
        assert noise == {k: 2 * v for k, v in PRESETS["actuation"].items()}
        assert {k: env.unwrapped.config.randomize[k] for k in noise} == noise


def test_a_com_the_floor_cannot_carry_is_refused_by_name(capsys):
    with pytest.raises(ValueError, match="too far out"):
        gym.make(push_env.ENV_ID, shape="triangle", randomize=randomize_preset("com_8cm"))
    box = suite.default_presets({})
    triangle = suite.default_presets({"shape": "triangle"})
    assert {"com_5cm", "com_8cm"} <= set(box) and box == suite.all_presets()
    assert "com_5cm" in triangle and "com_8cm" not in triangle
    z = suite.default_presets({"shape": "z_shape"}, suite.out_of_prior_presets())
    assert "com_5cm" not in z and "contact_0.7" in z
    code = cli.main(["robustness", "--shape", "triangle", "--presets", "com_8cm", "--no-progress"])
    err = capsys.readouterr().err
    assert code == 2 and len(err.strip().splitlines()) == 1
    assert "world 'com_8cm' cannot be run on shape 'triangle'" in err


def test_out_of_prior_and_presets_are_one_or_the_other(capsys):
    argv = ["robustness", "--presets", "com", "--out-of-prior", "--no-progress"]
    assert cli.main(argv) == 2
    assert "--presets and --out-of-prior" in capsys.readouterr().err


def test_the_suite_records_the_marker_and_every_table_shows_it(capsys, monkeypatch):
    # marked against the narrow prior, every out-of-prior world lies outside it
    monkeypatch.setattr(registry, "ROBUST_PRIOR", registry.PRIOR)
    argv = ["--policies", "analytic", "--out-of-prior", "--episodes", "2", "--seed", "10000"]
    doc = _json(capsys, *argv)
    assert doc["presets"] == suite.out_of_prior_presets()
    assert doc["prior"] == suite.prior_of()
    assert doc["prior"]["contact_friction"] == list(registry.PRIOR.contact_friction)
    for row in doc["rows"]:
        want = row["preset"] == "nominal"
        assert row["inside_prior"] is want == doc["inside_prior"][row["preset"]]["inside"]
    assert "outside prior" in report.preset_list(doc)
    median = report.median_table(doc).splitlines()
    assert median[2].split(" | ")[1:3] == ["*inside*", "*outside*"]  # the prior row
    cells = report.full_table(doc)
    assert "| `analytic` | contact_0.7 | outside |" in cells
    assert "| `analytic` | nominal | inside |" in cells
    outside = report.prior_table(doc, ("analytic",))
    assert "contact_0.7" in outside and "| nominal |" not in outside
    assert "physics prior" in report.provenance(doc)


def test_a_record_without_the_marker_renders_as_before():
    doc = {
        "presets": ["nominal"],
        "policies": ["analytic"],
        "randomize": {"nominal": {}},
        "rows": [
            {
                "policy": "analytic",
                "preset": "nominal",
                "pushes_mean": 1.0,
                "episodes": [{"final_error_m": 0.4}, {"final_error_m": 0.6}],
                "summary": {
                    "final_error_median_m": 0.5,
                    "final_error_p90_m": 0.6,
                    "final_error_mean_m": 0.5,
                    "final_error_ci95_m": [0.4, 0.6],
                    "success_rate": 0.0,
                    "success_ci95": [0.0, 0.5],
                },
            }
        ],
        "success_m": 0.1,
    }
    assert "prior" not in report.full_table(doc) and "prior" not in report.median_table(doc)
    assert "prior" not in report.preset_list(doc)


def _json(capsys: pytest.CaptureFixture[str], *argv: str) -> dict:
    import json

    assert cli.main(["robustness", *argv, "--json", "--no-plot", "--no-progress"]) == 0
    return json.loads(capsys.readouterr().out)


def test_the_readme_sections_mark_the_worlds_once_the_record_does():
    """The committed record without its marker renders as a record made before markers did;
    stamped as the suite records it, every section of docs/robustness/README.md that names a
    world marks it."""
    from experiments.report.tables import Results

    r = Results()
    doc = r.output(report.RESULT)
    for key in ("prior", "inside_prior"):
        doc.pop(key, None)
    assert "does not record which worlds lie inside the prior" in report.prior_section(r)
    doc["prior"] = suite.prior_of()
    doc["inside_prior"] = {q: suite.world_prior(q) for q in doc["presets"]}
    targets = report.targets_section(r)
    assert "| `robust`'s prior |" in targets.splitlines()[2]
    assert "| com | inside |" in targets and "| actuation | outside |" in targets
    assert "`all` lies outside `robust`'s prior (push_angle_noise" in report.tasks_section(r)
    prior = report.prior_section(r)
    outside = [line.split(" | ")[0].strip("| ") for line in prior.splitlines()[4:]]
    # of the committed worlds: actuation errors and floor patches lie outside any prior
    assert outside == ["actuation", "patches", "all", "actuation_2x"]
    assert "inside prior" in report.summary_section(r)
