"""Structural checks of the chapter notebooks (the notebook rules of book/instructors.md).

Every notebook in ``notebooks/`` must be committed clean (no outputs, no execution
counts), be valid nbformat, name the slides it covers, end with an "## Exercises"
section of at least three exercises written in the fixed cell pattern

    exercise (markdown) -> {solution-start} -> solution (code) -> {solution-end} -> check (code)

and give every figure-producing cell a myst-nb caption and alt text. The checks
are parametrized per notebook so that a failure names the notebook; the
self-tests at the bottom make sure the checker itself flags bad notebooks.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK_DIR = ROOT / "notebooks"
NOTEBOOKS = sorted(NOTEBOOK_DIR.glob("[0-9][0-9]_*.ipynb"))

MIN_EXERCISES = 3
# A code cell "produces a figure" if it calls pyplot or the rotlib plotting helpers.
# Pure configuration calls (rcParams, style, close) do not count.
FIGURE_CALL = re.compile(
    r"\bplt\.(?!rcParams\b|rc\b|style\b|close\b|ioff\b|ion\b|get_backend\b)\w+"
    r"|\brl\.plotting\.\w+|\brotlib\.plotting\.\w+"
)
ANIMATION_CALL = re.compile(r"\bto_jshtml\s*\(")
# "# Title": _toc.yml numbers the chapters ("7. Quaternions" on the site), so no number here
TITLE = re.compile(r"^# (?!\d+\.\s)\S", re.MULTILINE)
LABEL = re.compile(r"^\(ch-[a-z0-9-]+\)=\s*$", re.MULTILINE)
EXERCISE = re.compile(r"```\{exercise\}[^\n]*\n:label: (?P<label>ex-[\w-]+)")
SOLUTION_START = re.compile(r"```\{solution-start\} (?P<label>ex-[\w-]+)\s*\n:class: dropdown")
SOLUTION_END = re.compile(r"```\{solution-end\}")


def _tags(cell) -> list[str]:
    return list(cell.get("metadata", {}).get("tags", []))


def _source(cell) -> str:
    src = cell.get("source", "")
    return "".join(src) if isinstance(src, list) else src


def _check_outputs(nb) -> list[str]:
    problems = []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        if cell.get("outputs"):
            problems.append(f"cell {i}: has outputs (strip them before committing)")
        if cell.get("execution_count") is not None:
            problems.append(f"cell {i}: has execution_count {cell.execution_count}")
    return problems


def _check_header(nb) -> list[str]:
    problems = []
    markdown = [_source(c) for c in nb.cells if c.cell_type == "markdown"]
    if not markdown:
        return ["no markdown cells"]
    first = markdown[0]
    if not TITLE.search(first):
        problems.append('first markdown cell has no "# Title" heading (no number: the toc numbers chapters)')
    if not LABEL.search(first):
        problems.append('first markdown cell has no "(ch-<slug>)=" target label')
    if not any("Slides covered" in m for m in markdown[:2]):
        problems.append('no "**Slides covered:** ..." line at the top')
    kernel = nb.metadata.get("kernelspec", {}).get("name")
    if kernel != "python3":
        problems.append(f'kernelspec name is {kernel!r}, expected "python3"')
    code = [_source(c) for c in nb.cells if c.cell_type == "code"]
    if not code or "default_rng(" not in code[0]:
        problems.append("first code cell does not seed numpy.random.default_rng")
    if not code or "%matplotlib inline" not in code[0]:
        # make exports MPLBACKEND=Agg, which the kernel inherits: without the magic,
        # plt.show() draws nothing and the figures silently vanish from the book.
        problems.append('first code cell does not start with "%matplotlib inline"')
    if not re.search(r"^## Summary", markdown[-1], re.MULTILINE):
        problems.append('last markdown cell is not a "## Summary"')
    return problems


def _solution_is_defs_only(src: str) -> bool:
    """Solution cells hold only imports and top-level functions with a docstring."""
    try:
        tree = ast.parse(src)
    except SyntaxError:
        return False
    for node in tree.body:
        if isinstance(node, ast.Import | ast.ImportFrom):
            continue
        if isinstance(node, ast.FunctionDef) and ast.get_docstring(node):
            continue
        return False
    return any(isinstance(node, ast.FunctionDef) for node in tree.body)


def _check_exercises(nb) -> list[str]:
    problems = []
    cells = nb.cells
    heading = [
        i
        for i, c in enumerate(cells)
        if c.cell_type == "markdown" and re.search(r"^## Exercises\s*$", _source(c), re.M)
    ]
    if not heading:
        return ['no "## Exercises" section']
    start = heading[0]
    exercise_idx = [i for i, c in enumerate(cells) if "exercise" in _tags(c)]
    if len(exercise_idx) < MIN_EXERCISES:
        problems.append(f"{len(exercise_idx)} cells tagged 'exercise', expected at least {MIN_EXERCISES}")
    labels = []
    for i in exercise_idx:
        cell = cells[i]
        where = f"exercise cell {i}"
        if i < start:
            problems.append(f'{where}: comes before the "## Exercises" heading')
        if cell.cell_type != "markdown":
            problems.append(f"{where}: must be a markdown cell")
            continue
        m = EXERCISE.search(_source(cell))
        if not m:
            problems.append(f"{where}: no ```{{exercise}} directive with :label: ex-...")
            continue
        label = m.group("label")
        labels.append(label)
        outer = re.match(r"\s*(`{3,})\{exercise\}", _source(cell))
        inner = re.findall(r"^(`{3,})[\w{]", _source(cell), re.MULTILINE)[1:]
        if outer and any(len(f) >= len(outer.group(1)) for f in inner):
            problems.append(
                f"{where} ({label}): a code block inside the exercise closes the directive "
                "early; fence the exercise with more backticks (````{exercise})"
            )
        follow = cells[i + 1 : i + 5]
        if len(follow) < 4:
            problems.append(f"{where} ({label}): not followed by the 4-cell solution pattern")
            continue
        sol_start, sol, sol_end, check = follow
        ms = SOLUTION_START.search(_source(sol_start)) if sol_start.cell_type == "markdown" else None
        if not ms or ms.group("label") != label:
            problems.append(
                f"{where} ({label}): next cell must be ```{{solution-start}} {label} with :class: dropdown"
            )
        if sol.cell_type != "code" or "solution" not in _tags(sol):
            problems.append(f"{where} ({label}): solution code cell tagged 'solution' missing")
        elif not _solution_is_defs_only(_source(sol)):
            problems.append(
                f"{where} ({label}): solution cell must hold only imports and "
                "top-level functions with docstrings"
            )
        if sol_end.cell_type != "markdown" or not SOLUTION_END.search(_source(sol_end)):
            problems.append(f"{where} ({label}): ```{{solution-end}} cell missing")
        if check.cell_type != "code" or "check" not in _tags(check):
            problems.append(f"{where} ({label}): check code cell tagged 'check' missing")
        elif "All checks passed." not in _source(check).strip().splitlines()[-1]:
            problems.append(f'{where} ({label}): check cell must end with "All checks passed."')
    if len(set(labels)) != len(labels):
        problems.append(f"duplicate exercise labels: {labels}")
    return problems


def _check_figures(nb) -> list[str]:
    problems = []
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code" or not FIGURE_CALL.search(_source(cell)):
            continue
        if ANIMATION_CALL.search(_source(cell)):
            # JavaScript animations are HTML, not images: they need a caption cell above.
            if i == 0 or nb.cells[i - 1].cell_type != "markdown":
                problems.append(f"cell {i}: animation without a markdown caption cell above")
            continue
        mystnb = cell.get("metadata", {}).get("mystnb", {})
        caption = mystnb.get("figure", {}).get("caption", "")
        name = mystnb.get("figure", {}).get("name", "")
        alt = mystnb.get("image", {}).get("alt", "")
        if not caption.strip():
            problems.append(f"cell {i}: figure cell without mystnb.figure.caption")
        if not name.startswith("fig-"):
            problems.append(f'cell {i}: figure cell without mystnb.figure.name "fig-..."')
        if not alt.strip():
            problems.append(f"cell {i}: figure cell without mystnb.image.alt")
    return problems


def check_notebook(path: Path) -> list[str]:
    """Return a list of human-readable problems with the notebook at ``path``."""
    try:
        nb = nbformat.read(path, as_version=4)
    except Exception as exc:  # noqa: BLE001 - any read failure is a problem to report
        return [f"cannot be read as a notebook: {exc}"]
    try:
        nbformat.validate(nb)
    except nbformat.ValidationError as exc:
        return [f"invalid nbformat: {exc.message}"]
    return _check_outputs(nb) + _check_header(nb) + _check_exercises(nb) + _check_figures(nb)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_is_clean_and_follows_the_spec(path):
    problems = check_notebook(path)
    assert not problems, f"{path.name}:\n  " + "\n  ".join(problems)


# --- self-tests of the checker -------------------------------------------------------


def _good_notebook():
    nbf = nbformat.v4
    nb = nbf.new_notebook()
    nb.metadata["kernelspec"] = {
        "name": "python3",
        "display_name": "Python 3",
        "language": "python",
    }
    cells = [
        nbf.new_markdown_cell("(ch-demo)=\n# Demo\n\n**Slides covered:** 2 of *Four different ways*"),
        nbf.new_code_cell("%matplotlib inline\nimport numpy as np\nrng = np.random.default_rng(1)"),
    ]
    fig = nbf.new_code_cell("import matplotlib.pyplot as plt\nplt.plot([0, 1])\nplt.show()")
    fig.metadata["mystnb"] = {
        "figure": {"caption": "A line.", "name": "fig-demo-line"},
        "image": {"alt": "A straight line."},
    }
    cells.append(fig)
    cells.append(nbf.new_markdown_cell("## Exercises"))
    for k in range(MIN_EXERCISES):
        label = f"ex-demo-{k}"
        ex = nbf.new_markdown_cell(f"```{{exercise}} Task {k}\n:label: {label}\n\nDo it.\n```")
        ex.metadata["tags"] = ["exercise"]
        sol = nbf.new_code_cell(f'def f{k}(x):\n    """Return x."""\n    return x')
        sol.metadata["tags"] = ["solution"]
        chk = nbf.new_code_cell(f'assert f{k}(1) == 1\nprint("All checks passed.")')
        chk.metadata["tags"] = ["check"]
        cells += [
            ex,
            nbf.new_markdown_cell(f"```{{solution-start}} {label}\n:class: dropdown\n```"),
            sol,
            nbf.new_markdown_cell("```{solution-end}\n```"),
            chk,
        ]
    cells.append(nbf.new_markdown_cell("## Summary\n\n- done"))
    nb.cells = cells
    return nb


def test_checker_accepts_a_good_notebook(tmp_path):
    path = tmp_path / "01_demo.ipynb"
    nbformat.write(_good_notebook(), path)
    assert check_notebook(path) == []


def test_checker_flags_outputs_and_execution_counts(tmp_path):
    nb = _good_notebook()
    cell = nb.cells[1]
    cell.execution_count = 3
    cell.outputs = [nbformat.v4.new_output("stream", name="stdout", text="hello\n")]
    path = tmp_path / "01_demo.ipynb"
    nbformat.write(nb, path)
    problems = check_notebook(path)
    assert any("has outputs" in p for p in problems), problems
    assert any("execution_count" in p for p in problems), problems


def test_checker_flags_missing_structure(tmp_path):
    nb = _good_notebook()
    nb.cells[0].source = "# 1. Demo\n\nno slides here"
    del nb.cells[2].metadata["mystnb"]["image"]
    # drop the last exercise's check cell
    last_check = max(i for i, c in enumerate(nb.cells) if "check" in _tags(c))
    del nb.cells[last_check]
    path = tmp_path / "01_demo.ipynb"
    nbformat.write(nb, path)
    problems = "\n".join(check_notebook(path))
    assert "Slides covered" in problems
    assert "Title" in problems
    assert "mystnb.image.alt" in problems
    assert "check code cell" in problems


def test_checker_flags_too_few_exercises_and_non_def_solutions(tmp_path):
    nb = _good_notebook()
    sol = [c for c in nb.cells if "solution" in _tags(c)][-1]
    sol.source = "x = 42"
    first_ex = next(c for c in nb.cells if "exercise" in _tags(c))
    first_ex.metadata["tags"] = []
    path = tmp_path / "01_demo.ipynb"
    nbformat.write(nb, path)
    problems = "\n".join(check_notebook(path))
    assert "expected at least 3" in problems
    assert "only imports and top-level functions" in problems


def test_checker_flags_code_fence_that_closes_the_exercise(tmp_path):
    nb = _good_notebook()
    ex = next(c for c in nb.cells if "exercise" in _tags(c))
    label = EXERCISE.search(ex.source).group("label")
    prompt = "Fix this:\n\n```python\nx = 1\n```\n"
    ex.source = f"```{{exercise}} Bug\n:label: {label}\n\n{prompt}```"
    path = tmp_path / "01_demo.ipynb"
    nbformat.write(nb, path)
    assert any("closes the directive" in p for p in check_notebook(path))
    ex.source = f"````{{exercise}} Bug\n:label: {label}\n\n{prompt}````"
    nbformat.write(nb, path)
    assert check_notebook(path) == []


def test_checker_flags_invalid_json(tmp_path):
    path = tmp_path / "01_broken.ipynb"
    path.write_text("{not json")
    assert check_notebook(path)
