"""The documents a newcomer reads: a short README with the two commands, an index of every
page, links that resolve, and no issue numbers or machine paths."""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _ci_test_command() -> str:
    """The line of .ci/run under its "keep the two identical" comment: what CI runs."""
    lines = (ROOT / ".ci/run").read_text().splitlines()
    (k,) = [i for i, line in enumerate(lines) if "keep the two identical" in line]
    return lines[k + 1].strip()


LINK = re.compile(r"\]\(([^)#\s]+)(?:#[^)]*)?\)")
ISSUE = re.compile(r"\bissues? \d+", re.IGNORECASE)
MACHINE = re.compile(r"(?<![\w.])/(?:work|tmp|root)/")


def _pages() -> list[Path]:
    """Every committed Markdown page a reader meets: README, docs/, studies/, the changelog."""
    out = subprocess.run(
        ["git", "ls-files", "README.md", "CHANGELOG.md", "docs/*.md", "studies/*.md"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    return [ROOT / p for p in out]


def test_the_readme_is_short_and_has_the_two_commands() -> None:
    text = (ROOT / "README.md").read_text()
    assert len(text.splitlines()) <= 200
    command = _ci_test_command()
    assert "-c constraints.txt" in command and "pytest" in command
    assert command in text and "sensorless-push demo" in text
    assert "(docs/index.md)" in text


def test_the_index_links_every_page_of_the_docs() -> None:
    index = ROOT / "docs/index.md"
    linked = {(index.parent / m[1]).resolve() for m in LINK.finditer(index.read_text())}
    pages = [p for p in _pages() if p.is_relative_to(ROOT / "docs") and p != index]
    missing = sorted(str(p.relative_to(ROOT)) for p in pages if p.resolve() not in linked)
    assert not missing, f"docs/index.md does not link {missing}"


def test_every_relative_link_resolves() -> None:
    broken = []
    for page in _pages():
        for m in LINK.finditer(page.read_text()):
            if not m[1].startswith(("http://", "https://", "mailto:")):
                if not (page.parent / m[1]).exists():
                    broken.append(f"{page.relative_to(ROOT)}: {m[1]}")
    assert not broken, broken


def test_no_page_names_an_issue_number_or_a_machine_path() -> None:
    for page in _pages():
        text = page.read_text()
        rel = page.relative_to(ROOT)
        assert not ISSUE.search(text), f"{rel}: {ISSUE.search(text)[0]!r}: say what it is"
        assert not MACHINE.search(text), f"{rel}: a machine path {MACHINE.search(text)[0]!r}"
