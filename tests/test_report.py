"""``sensorless-push report``: the committed documents are what the committed JSON renders to,
and ``--check`` notices a hand edit, a changed value and a missing result."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from experiments.report import documents, manifest
from experiments.report.run import run_one
from sensorless_push.cli import build_parser, main

ROOT = manifest.ROOT


def _copy(tmp_path: Path) -> Path:
    """The documents and results of the repository, copied under ``tmp_path``."""
    sources = (*documents.RENDERED.values(), *documents.SOURCES)
    for path in (*documents.DOCUMENTS, *documents.RENDERED, *sources):
        (tmp_path / path).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / path, tmp_path / path)
    shutil.copytree(ROOT / manifest.RESULTS_DIR, tmp_path / manifest.RESULTS_DIR)
    return tmp_path


def test_report_is_a_listed_sub_command() -> None:
    assert "report" in build_parser().format_help()


def test_check_passes_on_the_committed_tree(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["report", "--check"]) == 0, capsys.readouterr().err


def test_every_result_is_committed_with_its_command() -> None:
    for result in manifest.MANIFEST:
        record = json.loads((ROOT / result.path).read_text())
        assert record["command"] == result.command
        assert record["name"] == result.name
        assert {"version", "commit", "date", "output"} <= set(record)


def test_rendering_is_deterministic(tmp_path: Path) -> None:
    root = _copy(tmp_path)
    before = {p: (root / p).read_text() for p in documents.DOCUMENTS}
    assert documents.write(root) == []  # already what the JSON renders to
    assert documents.write(root) == []
    assert {p: (root / p).read_text() for p in documents.DOCUMENTS} == before


def test_a_hand_edited_section_is_stale(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    root = _copy(tmp_path)
    doc = root / "docs/robust.md"
    text = doc.read_text()
    start = text.index("<!-- report:robust-default -->")
    row = text.index("| **`robust`** |", start)
    cell = "| **`robust`** |"
    doc.write_text(text[:row] + cell + " 9" + text[row + len(cell) :])  # a hand edit
    assert main(["report", "--check", "--root", str(root)]) == 1
    err = capsys.readouterr().err
    assert "docs/robust.md is stale (sections robust-default)" in err
    assert "README.md" not in err and "docs/learned.md" not in err
    assert main(["report", "--root", str(root)]) == 0  # renders it back
    assert doc.read_text() == text


def test_a_changed_value_makes_its_documents_stale(tmp_path: Path) -> None:
    root = _copy(tmp_path)
    file = root / manifest.get("evaluate/robust_belief").path
    record = json.loads(file.read_text())
    record["output"]["summary"]["final_error_median_m"] += 0.1
    file.write_text(json.dumps(record))
    stale = [line.split(" ")[0] for line in documents.check(root)]
    assert stale == ["README.md", "docs/robust.md"]


def test_reproduction_results_are_checked(tmp_path: Path) -> None:
    root = _copy(tmp_path)
    md = root / "docs/reproduction/results.md"
    text = md.read_text()
    number = re.search(r"\b0\.\d{3}\b", text)  # the first three-decimal number in a table
    assert number is not None
    edited = f"{float(number.group()) + 0.001:.3f}"
    md.write_text(text[: number.start()] + edited + text[number.end() :])
    assert documents.check(root) == [
        "docs/reproduction/results.md is stale: it differs from what docs/results renders to; "
        "run sensorless-push report"
    ]


def test_a_missing_result_is_named_with_its_command(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    root = _copy(tmp_path)
    (root / manifest.get("compare").path).unlink()
    problems = documents.check(root)
    assert [p.split(":")[0] for p in problems] == ["README.md", "docs/learned.md"]
    assert (
        "docs/results/compare.json is missing: run sensorless-push report --run compare"
        in (problems[0])
    )
    assert main(["report", "--root", str(root)]) == 2
    err = capsys.readouterr().err
    assert "compare.json is missing" in err and "Traceback" not in err


def test_removed_markers_are_reported(tmp_path: Path) -> None:
    root = _copy(tmp_path)
    doc = root / "docs/learned.md"
    doc.write_text(doc.read_text().replace("<!-- /report:learned-reading -->", ""))
    (problem,) = documents.check(root)
    assert problem.startswith("docs/learned.md: cannot render") and "learned-reading" in problem


def test_select_takes_names_and_globs_and_runs_slow_ones_last() -> None:
    chosen = manifest.select(["evaluate/world-model_belief", "evaluate/robust_belief*"])
    assert chosen[-1].name == "evaluate/world-model_belief"
    assert "evaluate/robust_belief_seed1000" in [r.name for r in chosen]
    with pytest.raises(ValueError, match="no result matches"):
        manifest.select(["nothing*"])


def test_run_one_stores_the_command_and_its_provenance(tmp_path: Path) -> None:
    result = manifest.Result(
        "evaluate/check", ("evaluate", "--policy", "analytic", "--episodes", "1", "--json")
    )
    (tmp_path / ".git").mkdir()  # not a checkout: the commit is unknown, not an error
    record = run_one(result, tmp_path)
    stored = json.loads((tmp_path / "docs/results/evaluate/check.json").read_text())
    assert stored == record
    assert record["command"] == "sensorless-push evaluate --policy analytic --episodes 1 --json"
    assert record["output"]["policy"] == "analytic" and len(record["output"]["episodes"]) == 1
    assert record["version"] and record["date"] and record["commit"]


def test_report_list_names_every_result() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "sensorless_push", "report", "--list"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert len(out.splitlines()) == len(manifest.MANIFEST)
    assert "compare: sensorless-push compare --episodes 20 --json --no-plot" in out


def test_an_observation_comparison_bolds_the_lower_mean_of_the_evaluations_both_made() -> None:
    from experiments.report.observations import Arm, curve_table

    arms = (Arm("calibrated", "a.json", "cmd a"), Arm("belief+spread", "b.json", "cmd b"))
    a = [{"seed": s, "evaluation_errors_m": [1.0, 0.5, 0.2]} for s in (0, 1)]
    b = [{"seed": s, "evaluation_errors_m": e} for s, e in ((0, [0.8, 0.7]), (1, [0.6, 0.9]))]
    text = curve_table(arms, [a, b])
    assert "| observation | training seed | 25,000 | 50,000 |" in text  # the first 2 of both
    assert "| `calibrated` | mean | 1.000 | **0.500** |" in text
    assert "| `belief+spread` | mean | **0.700** | 0.800 |" in text
    assert "| `belief+spread` | 1 | 0.600 | 0.900 |" in text
