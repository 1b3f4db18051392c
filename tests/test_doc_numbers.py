"""Every result number in the README and the docs is rendered from its JSON record: outside the
generated sections (``<!-- report:NAME -->``), a page holds no number that looks like a
measurement (a decimal with a unit, a pair of decimals, a ratio, a percentage), unless
``tests/doc_numbers.json`` names it with the reason it is not a result. An entry that names a
constant (``equals``) is checked against it, so a constant that changes fails here too. A page
listed there as ``pending`` is being rewritten elsewhere; it must still hold such a number."""

from __future__ import annotations

import importlib
import json
import re
from pathlib import Path

import pytest

from experiments.report.documents import MARKERS

ROOT = Path(__file__).resolve().parents[1]
ALLOWED = ROOT / "tests/doc_numbers.json"
#: The pages this test reads: the README, docs/*.md and docs/*/README.md, pages whose
#: numbers are all rendered or are definitions (every page a newcomer reads for results).
PAGES = sorted(
    {
        "README.md",
        *(p.relative_to(ROOT).as_posix() for p in (ROOT / "docs").glob("*.md")),
        *(p.relative_to(ROOT).as_posix() for p in (ROOT / "docs").glob("*/README.md")),
    }
)
_NUM = r"\d+(?:[.,]\d+)*"
_DEC = r"\d+\.\d+"
_UNIT = r"(?:mm|cm|um|ms|min|deg|m/s|m|s|h|%|x|×)"
#: What a measurement looks like: a decimal with a unit (0.031 m, 1.5 ms, 3.2 %, 1.6x), two
#: decimals compared or spanned (0.021 -> 0.013, 0.021 / 0.031, 0.011-0.035), a ratio or a
#: share written with a whole number (17x, 63 %).
RESULT = re.compile(
    rf"(?<![\w.@=/])(?<!\w-)(?:-?{_DEC}\s?{_UNIT}(?![\w/])"
    rf"|{_DEC}\s?(?:->|→|/|-|–|to)\s?{_DEC}"
    rf"|{_NUM}\s?(?:x|×)(?=[\s,.;:)*]|$)(?!\s?\d)"
    rf"|{_NUM}\s?%)"
)
INLINE_CODE = re.compile(r"`[^`\n]*`")
LINK_TARGET = re.compile(r"\]\([^)]*\)")


def _allowed() -> list[dict[str, str]]:
    return json.loads(ALLOWED.read_text())["allowed"]


def _pending() -> dict[str, str]:
    """Pages still being rewritten elsewhere: page -> why (each must still need it)."""
    return json.loads(ALLOWED.read_text()).get("pending", {})


def _blank(match: re.Match[str]) -> str:
    return "\n" * match[0].count("\n")


def result_numbers(text: str, allowed: list[str]) -> list[tuple[int, str, str]]:
    """(line, number, line text) of every result-looking number of ``text`` outside its
    generated sections, inline code and link targets, and not inside an ``allowed`` phrase."""
    text = MARKERS.sub(_blank, text)
    hits = []
    for i, line in enumerate(text.splitlines(), 1):
        line = LINK_TARGET.sub("]()", INLINE_CODE.sub("``", line))
        spans = [
            (m.start(), m.end()) for phrase in allowed for m in re.finditer(re.escape(phrase), line)
        ]
        for m in RESULT.finditer(line):
            if not any(a <= m.start() and m.end() <= b for a, b in spans):
                hits.append((i, m[0], line.strip()))
    return hits


def test_the_detector_finds_hand_typed_results() -> None:
    text = (
        "robust ends 0.013 m from the goal, 0.021 -> 0.013 on the seeds, 17x slower, "
        "63 % of a step, median / p90 0.021 / 0.031; decides in 15.4 ms; return -13.1 s.\n"
        "<!-- report:x -->\n0.5 m rendered\n<!-- /report:x -->\n"
        "`--step 0.18` and [a link](fidelity.json) and 4 pushes of 20 episodes"
    )
    found = [number for _, number, _ in result_numbers(text, [])]
    assert found == [
        "0.013 m",
        "0.021 -> 0.013",
        "17x",
        "63 %",
        "0.021 / 0.031",
        "15.4 ms",
        "-13.1 s",
    ]
    assert [n for _, n, _ in result_numbers(text, ["17x slower"])] == [
        "0.013 m",
        "0.021 -> 0.013",
        "63 %",
        "0.021 / 0.031",
        "15.4 ms",
        "-13.1 s",
    ]


def test_each_allowed_number_says_why_and_matches_its_constant() -> None:
    entries = _allowed()
    assert len(entries) <= 25, "the list of allowed numbers must stay short"
    for entry in entries:
        assert entry["text"] and len(entry["why"]) > 20, entry
        if "equals" in entry:
            module, _, name = entry["equals"].partition(":")
            value = importlib.import_module(module)
            for part in name.split("."):
                value = value[part] if isinstance(value, dict) else getattr(value, part)
            assert value == pytest.approx(entry["value"]), entry


def test_each_allowed_number_is_still_used() -> None:
    texts = [(ROOT / p).read_text() for p in PAGES]
    unused = [e["text"] for e in _allowed() if not any(e["text"] in t for t in texts)]
    assert not unused, f"tests/doc_numbers.json allows numbers no page holds: {unused}"


def test_each_pending_page_still_needs_it() -> None:
    allowed = [e["text"] for e in _allowed()]
    for page, why in _pending().items():
        assert len(why) > 20, page
        hits = result_numbers((ROOT / page).read_text(), allowed)
        assert hits, f"{page} has no hand-typed result left: remove it from 'pending'"


@pytest.mark.parametrize("page", [p for p in PAGES if p not in _pending()])
def test_no_page_types_a_result_by_hand(page: str) -> None:
    allowed = [e["text"] for e in _allowed()]
    hits = result_numbers((ROOT / page).read_text(), allowed)
    lines = "\n".join(f"  {page}:{i}: {number!r} in: {line[:100]}" for i, number, line in hits)
    assert not hits, (
        f"{len(hits)} hand-typed result numbers outside the generated sections (render them "
        f"from their JSON with a report section, or say it without the number):\n{lines}"
    )
