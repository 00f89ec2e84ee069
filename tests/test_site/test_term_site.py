"""The term site (``make book-term`` -> ``_build/term/html``) has no solution in it.

It is published while students still work, so no line of any solution body
(``tools/exercises.py`` ``solution_lines``) may appear anywhere in it: not on a
page (its visible text, where Pygments splits code into spans), not in a notebook
it serves, not in a source copy, not in the search index. A line that the course
shows openly elsewhere (lesson code of another chapter) is not a secret. The theme's
vendor files under ``_static/`` are not course content and are not searched (short
lines such as ``return R`` occur in minified JavaScript by chance). The exercises
themselves (prompt and check) must still be there.
"""

from __future__ import annotations

import json
import sys
from functools import cache
from pathlib import Path

import pytest
from sitekit import ROOT, missing

sys.path.insert(0, str(ROOT / "tools"))
import exercises  # noqa: E402  (tools/ is not a package)

nbformat = pytest.importorskip("nbformat")
bs4 = pytest.importorskip("bs4")

TERM = ROOT / "_build" / "term" / "html"
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
BINARY = {".png", ".jpg", ".jpeg", ".gif", ".svg", ".woff", ".woff2", ".inv", ".whl", ".pdf"}


def term_site() -> Path:
    if not (TERM / "index.html").is_file():
        missing(f"no term site at {TERM}: run `make book-term` first (make test does)")
    return TERM


@cache
def secrets() -> dict[str, str]:
    """Solution-body line -> the notebook it comes from (lines shown openly anywhere left out)."""
    public: set[str] = set()
    found: dict[str, str] = {}
    for path in NOTEBOOKS:
        nb = nbformat.read(path, as_version=4)
        for cell in nb.cells:
            if "solution" not in exercises.tags(cell):
                public.update(line.strip() for line in cell.source.splitlines())
        for line in exercises.solution_lines(nb):
            found.setdefault(line, path.name)
    shown = "\n".join(public)  # shown openly, also as part of a longer line ("h = 1e-5  # step")
    return {line: nb for line, nb in found.items() if line not in shown}


def site_texts(site: Path) -> dict[str, str]:
    """Every text file of the site (not the theme's _static vendor files) as the reader gets it."""
    out = {}
    for p in sorted(site.rglob("*")):
        rel = p.relative_to(site).as_posix()
        if not p.is_file() or rel.startswith("_static/") or p.suffix.lower() in BINARY:
            continue
        raw = p.read_text(encoding="utf-8", errors="replace")
        if p.suffix == ".html":
            # visible text (code is split into <span>s) and the raw markup (attributes, scripts)
            out[rel] = bs4.BeautifulSoup(raw, "html.parser").get_text() + "\n" + raw
        elif p.suffix == ".ipynb":
            cells = json.loads(raw).get("cells", [])
            out[rel] = "\n".join("".join(c.get("source", "")) for c in cells) + "\n" + raw
        else:
            out[rel] = raw
    return out


def test_there_are_solutions_to_look_for():
    n = len(secrets())
    assert n >= 5 * len(NOTEBOOKS), f"solution_lines: only {n} secret lines in {len(NOTEBOOKS)} notebooks"


def test_no_solution_line_anywhere_in_the_term_site():
    site = term_site()
    texts = site_texts(site)
    assert any(rel.startswith("notebooks/") for rel in texts), f"{site}: no chapter pages"
    leaks = []
    for line, nb in sorted(secrets().items()):
        where = [rel for rel, text in texts.items() if line in text]
        if where:
            leaks.append(f"{nb}: {line!r} in {', '.join(where[:3])}")
    assert not leaks, f"{len(leaks)} solution line(s) in {site}:\n  " + "\n  ".join(leaks[:20])


def test_term_site_keeps_exercises_and_drops_solution_blocks():
    site = term_site()
    problems = []
    for path in NOTEBOOKS:
        page = site / "notebooks" / f"{path.stem}.html"
        if not page.is_file():
            problems.append(f"{path.name}: no page {page.relative_to(site)}")
            continue
        s = bs4.BeautifulSoup(page.read_text(encoding="utf-8"), "html.parser")
        n_ex = len(exercises.find_exercises(nbformat.read(path, as_version=4), path.name))
        shown = len(s.select("div.exercise"))
        if shown != n_ex:
            problems.append(f"{page.name}: expected {n_ex} exercise prompts, got {shown}")
        sol = s.select("div.solution, .tag_solution")
        if sol:
            problems.append(f"{page.name}: {len(sol)} solution block(s) left: {str(sol[0])[:100]}")
    # the term site keeps no copy of the sources; the only notebooks under _sources/ are the
    # student versions that tools/student_site.py puts behind the toolbar's download button
    for path in (site / "_sources").rglob("*") if (site / "_sources").exists() else []:
        if path.is_file():
            is_student = path.suffix == ".ipynb" and json.loads(path.read_text(encoding="utf-8")).get(
                "metadata", {}).get("rotlib_student_version") is True
            if not is_student:
                problems.append(f"{path.relative_to(site)}: a source copy (not a student notebook)")
    assert not problems, "term site:\n  " + "\n  ".join(problems)


def test_term_filter_removes_solution_cells_but_keeps_code():
    """tools/term_site.py on a real chapter: fences gone, code cells (the cache key) unchanged."""
    import term_site

    nb = nbformat.read(NOTEBOOKS[0], as_version=4)
    out = term_site.term_notebook(nb, NOTEBOOKS[0].name)
    code = [c.source for c in nb.cells if c.cell_type == "code"]
    assert [c.source for c in out.cells if c.cell_type == "code"] == code, "term_notebook changed a code cell"
    assert [c.metadata for c in out.cells if c.cell_type == "code"] == [
        c.metadata for c in nb.cells if c.cell_type == "code"
    ], "term_notebook changed a code cell's metadata (the execution cache would miss)"
    fences = [c for c in out.cells if term_site.is_solution_fence(c)]
    assert not fences, f"term_notebook left {len(fences)} solution-start/-end cell(s)"
    assert any(term_site.is_solution_fence(c) for c in nb.cells), "chapter 1 has no solution dropdown"
