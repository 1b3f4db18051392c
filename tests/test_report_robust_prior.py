"""docs/robust-prior.md's evidence tables on synthetic records: before/after rows, each cell met
or missed against its targets, each world marked in or out of robust's prior, the seed block
named from the record."""

from __future__ import annotations

import json
from pathlib import Path

from experiments.report import manifest, robust_prior
from experiments.report.tables import Results
from experiments.targets import PRIOR_TARGETS

AFTER, BEFORE = manifest.PRIOR_EVIDENCE_POLICIES


def _write(root: Path, name: str, output: dict) -> None:
    path = root / manifest.get(name).path
    path.parent.mkdir(parents=True, exist_ok=True)
    record = {"command": manifest.get(name).command, "version": "0", "commit": "0" * 40}
    path.write_text(json.dumps({**record, "date": "", "output": output}))


def _episodes(errors: list[float], seed: int) -> list[dict]:
    return [{"seed": seed + i, "final_error_m": e} for i, e in enumerate(errors)]


def _worlds(root: Path, seed: int, error: dict, inside: dict, ms: dict) -> None:
    presets = list(error)
    rows = [
        {"policy": p, "preset": q, "episodes": _episodes(error[q][p], seed)}
        for p in (AFTER, BEFORE)
        for q in presets
    ]
    n = len(error[presets[0]][AFTER])
    doc = {
        "policies": [AFTER, BEFORE],
        "presets": presets,
        "inside_prior": {q: {"inside": inside[q], "outside": []} for q in presets},
        "episodes": n,
        "seeds": [seed, seed + n - 1],
        "rows": rows,
        "run": {"decision_ms": {p: {q: ms[p] for q in presets} for p in (AFTER, BEFORE)}},
    }
    _write(root, manifest.PRIOR_EVIDENCE_WORLDS, doc)


def _row(text: str, world: str, policy: str) -> list[str]:
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) > 3 and cells[0] == f"`{world}`" and cells[3] == f"`{policy}`":
            return cells
    raise AssertionError(f"no row {world} / {policy} in\n{text}")


def test_worlds_mark_each_cell_met_or_missed_and_in_or_out_of_the_prior(tmp_path):
    bound = PRIOR_TARGETS["out_of_prior"][0]
    error = {
        "nominal": {AFTER: [0.01] * 5, BEFORE: [0.01] * 5},
        "com_8cm": {AFTER: [bound / 2] * 5, BEFORE: [bound * 2] * 5},  # before misses
        "actuation_2x": {AFTER: [0.01] * 4 + [1.0], BEFORE: [0.01] * 5},  # p90 misses after
    }
    inside = {"nominal": True, "com_8cm": True, "actuation_2x": False}
    ms = {AFTER: {"median": 20.0, "p99": 150.0}, BEFORE: {"median": 10.0, "p99": 30.0}}
    _worlds(tmp_path, 10_000, error, inside, ms)
    text = robust_prior.worlds_section(Results(tmp_path))
    assert "seeds 10000-10004 (the validation block)" in text
    assert _row(text, "com_8cm", AFTER)[8] == "met"
    assert _row(text, "com_8cm", BEFORE)[8] == robust_prior.MISSED
    assert _row(text, "actuation_2x", AFTER)[8] == robust_prior.MISSED  # its tail
    assert _row(text, "actuation_2x", AFTER)[2] == "outside"
    assert _row(text, "com_8cm", AFTER)[2] == "inside"
    assert _row(text, "com_8cm", AFTER)[1] == "out-of-prior world"
    assert _row(text, "nominal", AFTER)[1] == "in-prior preset"
    assert _row(text, "nominal", AFTER)[11] == robust_prior.MISSED  # p99 150 ms > 100 ms
    assert _row(text, "nominal", BEFORE)[11] == "met"
    assert f"Final error targets met: `{BEFORE}` 2 of 3, `{AFTER}` 2 of 3" in text
    assert f"met: `{BEFORE}` 3 of 3, `{AFTER}` 0 of 3 (timings" in text
    # robust-narrow (before) comes first in each world
    assert text.index(f"| `com_8cm` | out-of-prior world | inside | `{BEFORE}`") < text.index(
        f"| `com_8cm` | out-of-prior world | inside | `{AFTER}`"
    )


def test_a_reporting_block_record_is_named_so(tmp_path):
    error = {"nominal": {AFTER: [0.01] * 3, BEFORE: [0.01] * 3}}
    ms = {p: {"median": 1.0, "p99": 2.0} for p in (AFTER, BEFORE)}
    _worlds(tmp_path, 1000, error, {"nominal": True}, ms)
    text = robust_prior.worlds_section(Results(tmp_path))
    assert "seeds 1000-1002 (the reporting block)" in text


def test_tails_hold_each_task_to_median_p90_and_worst(tmp_path):
    med, p90, worst = PRIOR_TARGETS["tails"]
    for task in manifest.PRIOR_TASKS:
        ok = [med / 2] * 9 + [worst * 0.9]  # p90 (interpolated) and worst inside
        bad = [med / 2] * 9 + [worst * 1.1] if task == "arc" else ok  # only the worst out
        for policy, errors in ((AFTER, ok), (BEFORE, bad)):
            doc = {"episodes": _episodes(errors, 10_100)}
            _write(tmp_path, manifest.prior_evidence_tail(policy, task), doc)
    text = robust_prior.tails_section(Results(tmp_path))
    n = len(manifest.PRIOR_TASKS)
    assert "seeds 10100-10109 (the validation block)" in text
    assert f"`{BEFORE}` {n - 1} of {n}, `{AFTER}` {n} of {n}" in text
    rows = [line for line in text.splitlines() if line.startswith("| arc path")]
    assert rows[0].endswith(robust_prior.MISSED + " |") and f"`{BEFORE}`" in rows[0]
    assert rows[1].endswith("| met |") and f"`{AFTER}`" in rows[1]


def test_the_kinds_follow_the_suite():
    assert robust_prior.kind("nominal") == "nominal"
    assert robust_prior.kind("all") == "all"
    assert robust_prior.kind("floor") == "preset"
    assert robust_prior.kind("contact_0.7") == "out_of_prior"
