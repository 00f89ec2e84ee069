"""Exercises are proven in both directions.

The full notebooks (with solutions) pass under nbmake. Here, the student
version of every notebook is generated and executed: each exercise's check
must FAIL against its stub, or the check is vacuous and its test fails,
named after the exercise, so an instructor sees which check is weak.
"""

from __future__ import annotations

import sys
from pathlib import Path

import nbformat
import pytest

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import exercises as ex  # noqa: E402

NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
EXERCISES = []
TAGGING_ERRORS = {}
for _p in NOTEBOOKS:
    try:
        EXERCISES += [(_p, e.label) for e in ex.find_exercises(nbformat.read(_p, as_version=4), _p.name)]
    except (ex.ExerciseError, SyntaxError) as err:  # reported by test_exercise_tagging
        TAGGING_ERRORS[_p] = str(err)

_runs: dict[Path, ex.StudentRun] = {}


def student_run(nb_path: Path) -> ex.StudentRun:
    """Execute the student version of a notebook once per test process."""
    if nb_path not in _runs:
        nb = nbformat.read(nb_path, as_version=4)
        _runs[nb_path] = ex.run_student(ex.make_student(nb, nb_path.name), nb_path)
    return _runs[nb_path]


def _group(nb_path: Path):
    # With `pytest -n 2 --dist loadgroup`, one worker runs all of a notebook's tests.
    return pytest.mark.xdist_group(nb_path.stem)


@pytest.mark.parametrize(
    ("nb_path", "label"),
    [pytest.param(p, label, id=f"{p.stem}::{label}", marks=_group(p)) for p, label in EXERCISES],
)
def test_check_fails_on_stub(nb_path, label):
    run = student_run(nb_path)
    result = {r.label: r for r in run.results}[label]
    assert result.failed_on_stub, (
        f"{nb_path.name}: the check of exercise {label!r} PASSES when the solution is a stub "
        f"raising NotImplementedError: the check is vacuous, make it call the function"
    )


@pytest.mark.parametrize(
    "nb_path", [pytest.param(p, id=p.stem, marks=_group(p)) for p in NOTEBOOKS]
)
def test_student_lesson_cells_run(nb_path):
    """Outside the checks, a student notebook runs without errors."""
    run = student_run(nb_path)
    assert not run.other_errors, f"{nb_path.name}: " + "; ".join(run.other_errors)


@pytest.mark.parametrize("nb_path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_student_version_has_no_solution_code(nb_path):
    nb = nbformat.read(nb_path, as_version=4)
    student = ex.make_student(nb, nb_path.name)
    text = nbformat.writes(student)
    leaked = sorted(line for line in ex.solution_lines(nb) if line in text)
    assert not leaked, f"{nb_path.name}: solution code left in the student version: {leaked}"
    for cell in student.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None
    n_stubs = sum(
        c.source.count("raise NotImplementedError") for c in student.cells if "solution" in ex.tags(c)
    )
    assert n_stubs >= len(ex.find_exercises(nb)), f"{nb_path.name}: an exercise has no stub"


@pytest.mark.parametrize("nb_path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_exercise_tagging(nb_path):
    assert nb_path not in TAGGING_ERRORS, TAGGING_ERRORS.get(nb_path)


@pytest.mark.parametrize("nb_path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_at_least_three_exercises(nb_path):
    nb = nbformat.read(nb_path, as_version=4)
    assert len(ex.find_exercises(nb, nb_path.name)) >= 3


# --- the machinery itself -------------------------------------------------


def _exercise_cells(label, solution, check):
    prompt = nbformat.v4.new_markdown_cell(f"```{{exercise}} {label}\n:label: {label}\n\nDo it.\n```")
    prompt.metadata["tags"] = ["exercise"]
    sol = nbformat.v4.new_code_cell(solution)
    sol.metadata["tags"] = ["solution"]
    chk = nbformat.v4.new_code_cell(check)
    chk.metadata["tags"] = ["check"]
    return [prompt, sol, chk]


def test_vacuous_check_is_caught(tmp_path):
    """A deliberately vacuous check (it never calls the function) is reported."""
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell("import numpy as np")]
    nb.cells += _exercise_cells(
        "ex-real",
        'def double(x):\n    """Twice x."""\n    return 2 * x\n',
        "assert double(3) == 6\n",
    )
    nb.cells += _exercise_cells(
        "ex-vacuous",
        'def half(x):\n    """Half of x."""\n    return x / 2\n',
        "assert np.isclose(0.5 * 4, 2.0)  # never calls half()\n",
    )
    path = tmp_path / "fixture.ipynb"
    nbformat.write(nb, path)
    run = ex.run_student(ex.make_student(nb, "fixture"), path)
    assert run.vacuous == ["ex-vacuous"]
    assert {r.label: r.failed_on_stub for r in run.results} == {"ex-real": True, "ex-vacuous": False}
    assert "NotImplementedError" in run.results[0].error


def test_stub_keeps_signature_docstring_and_imports():
    src = (
        "import numpy as np\n\n"
        "def f(a, b=2):\n"
        '    """Doc."""\n'
        "    c = a + b\n"
        "    return np.sqrt(c)\n\n"
        "def g():\n"
        "    return 1\n"
    )
    out = ex.stub_source(src)
    assert "import numpy as np" in out
    assert "def f(a, b=2):" in out and '"""Doc."""' in out
    assert "c = a + b" not in out and "return 1" not in out
    assert out.count("raise NotImplementedError") == 2
    namespace = {}
    exec(out, namespace)
    with pytest.raises(NotImplementedError):
        namespace["f"](1)


def test_stub_rejects_top_level_code():
    with pytest.raises(ex.ExerciseError, match="only imports and top-level functions"):
        ex.stub_source("x = 42\n")


def test_tagging_errors_are_clear():
    nb = nbformat.v4.new_notebook()
    nb.cells = _exercise_cells("ex-a", "def f():\n    return 1\n", "assert f() == 1\n")[:2]
    with pytest.raises(ex.ExerciseError, match="ex-a needs one solution and one check"):
        ex.find_exercises(nb)


@pytest.mark.parametrize("nb_path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_chapter_links_its_student_notebook(nb_path):
    """Each chapter page offers its student version for download (built by `make student`)."""
    nb = nbformat.read(nb_path, as_version=4)
    target = f"<../_build/student/{nb_path.name}>`"
    assert any(
        c.cell_type == "markdown" and "{download}`" in c.source and target in c.source for c in nb.cells
    ), f"{nb_path.name}: no {{download}} link to its student version {target}"
