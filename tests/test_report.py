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

from experiments.report import documents, figures, manifest
from experiments.report.run import run_one
from sensorless_push.cli import build_parser, main

ROOT = manifest.ROOT


def _copy(tmp_path: Path) -> Path:
    """The documents, records and figures of the repository, copied under ``tmp_path``."""
    for folder in ("docs", "studies"):
        shutil.copytree(ROOT / folder, tmp_path / folder)
    shutil.copy(ROOT / "README.md", tmp_path / "README.md")
    return tmp_path


def test_report_is_a_listed_sub_command() -> None:
    assert "report" in build_parser().format_help()


def test_check_passes_on_the_committed_tree(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["report", "--check"]) == 0, capsys.readouterr().err
    out = capsys.readouterr().out  # it says what it checked
    n_figures = len(documents.FIGURES) + len(figures.FIGURES)
    assert re.fullmatch(
        rf"checked {len(documents.DOCUMENTS)} documents \(\d+ generated sections\), "
        rf"{len(documents.RENDERED)} rendered whole, {n_figures} figures, from \d+ JSON "
        r"records: up to date\n",
        out,
    ), out


def test_a_figure_drawn_from_other_data_is_stale(tmp_path: Path) -> None:
    root = _copy(tmp_path)
    demo = next(f for f in figures.FIGURES if f.path == "docs/figures/demo.png")
    assert figures.check(root) == []
    file = root / demo.sources[0]
    committed = file.read_text()
    record = json.loads(committed)
    file.write_text(json.dumps({**record, "commit": "0" * 40, "dirty": False}))  # provenance only
    assert figures.check(root) == []  # stamping a record does not make its figures stale
    record["output"]["episodes"][0]["final_error_m"] += 0.1
    file.write_text(json.dumps(record))
    (problem,) = figures.check(root)
    assert problem.startswith("docs/figures/demo.png is missing or stale")
    with pytest.raises(ValueError, match="the demo ends .* m from the goal but"):
        figures.write(root)  # the record no longer is the demo's episode: not drawn
    file.write_text(committed)
    (root / "docs/robustness/robustness.png").unlink()
    assert "docs/robustness/robustness.png is missing or stale" in " ".join(figures.check(root))
    assert "docs/robustness/robustness.png" in documents.write(root)  # drawn anew


def test_every_result_is_committed_with_its_command() -> None:
    for result in manifest.MANIFEST:
        record = json.loads((ROOT / result.path).read_text())
        if result.writes:  # a record the command writes itself (the reproduction)
            assert record["meta"]["command"] == result.command
            continue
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
    assert stale == ["docs/overview.md", "docs/robust.md"]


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
    names = [p.split(":")[0].split(" ")[0] for p in problems]
    assert names == ["docs/overview.md", "docs/learned.md", "docs/provenance.md"]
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


def _git(root: Path, *args: str) -> str:
    return subprocess.run(
        ["git", "-c", "user.name=t", "-c", "user.email=t@t", *args],
        cwd=root,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.strip()


def test_run_one_stores_the_command_and_its_provenance(tmp_path: Path) -> None:
    from experiments.provenance import PACKAGES, DirtyTree, require_clean

    result = manifest.Result(
        "evaluate/check", ("evaluate", "--policy", "analytic", "--episodes", "1", "--json")
    )
    _git(tmp_path, "init", "-q")
    _git(tmp_path, "commit", "-q", "--allow-empty", "-m", "start")
    head = _git(tmp_path, "rev-parse", "HEAD")
    record = run_one(result, tmp_path)
    stored = json.loads((tmp_path / "docs/results/evaluate/check.json").read_text())
    assert stored == record
    assert record["command"] == "sensorless-push evaluate --policy analytic --episodes 1 --json"
    assert record["output"]["policy"] == "analytic" and len(record["output"]["episodes"]) == 1
    assert record["version"] and record["date"]
    assert record["commit"] == head and record["dirty"] is False and "diff_sha256" not in record
    assert set(record["packages"]) == set(PACKAGES) and record["packages"]["numpy"]
    # the record just written is an uncommitted change: refused, or recorded with its hash
    with pytest.raises(DirtyTree, match="--allow-dirty"):
        run_one(result, tmp_path)
    dirty = run_one(result, tmp_path, require_clean(tmp_path, allow_dirty=True))
    assert dirty["dirty"] is True and len(dirty["diff_sha256"]) == 64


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
