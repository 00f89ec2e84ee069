"""The instructors page's syllabus table matches the chapters (book/instructors.md).

One row per chapter notebook, in the order of ``notebooks/``, linking that chapter,
with the chapter's number of exercises (``tools/exercises.py`` ``find_exercises``).
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

nbformat = pytest.importorskip("nbformat")

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))
from exercises import find_exercises  # noqa: E402  (tools/ is not a package)

PAGE = ROOT / "book" / "instructors.md"
ROW = re.compile(r"^\|\s*\{doc\}`[^`<]*<\.\./notebooks/(?P<stem>[\w-]+)>`\s*\|.*\|\s*(?P<n>\d+)\b[^|]*\|\s*$")


def syllabus_rows() -> list[tuple[str, int]]:
    text = PAGE.read_text(encoding="utf-8")
    section = text.split("## Syllabus", 1)
    assert len(section) == 2, f"{PAGE.name}: no '## Syllabus' section"
    body = section[1].split("\n## ", 1)[0]
    return [(m["stem"], int(m["n"])) for line in body.splitlines() if (m := ROW.match(line))]


def test_syllabus_has_one_row_per_chapter_with_its_exercises():
    rows = syllabus_rows()
    chapters = sorted((ROOT / "notebooks").glob("*.ipynb"))
    want = [(p.stem, len(find_exercises(nbformat.read(p, as_version=4), p.name))) for p in chapters]
    assert [s for s, _ in rows] == [s for s, _ in want], (
        f"{PAGE.name} syllabus: chapters {[s for s, _ in rows]}, expected {[s for s, _ in want]}"
    )
    pairs = zip(rows, want, strict=True)
    wrong = [f"{s}: table says {n}, notebook has {w}" for (s, n), (_, w) in pairs if n != w]
    assert not wrong, f"{PAGE.name} syllabus: exercise counts differ:\n  " + "\n  ".join(wrong)
