"""Exercises from one source: find them, write student notebooks, prove the checks.

A chapter notebook marks each exercise with tagged cells (CONVENTIONS §5):

- a markdown cell tagged ``exercise`` holding a ``{exercise}`` directive
  with a ``:label:``;
- a code cell tagged ``solution``: imports and top-level functions only;
- a code cell tagged ``check``: assertions that call those functions.

The student version of a notebook is the same notebook with every function
body in a ``solution`` cell replaced by ``raise NotImplementedError`` (the
signature and docstring stay), and no outputs. Running a student notebook
must make every ``check`` cell fail: a check that passes against a stub is
vacuous, and :func:`run_student` reports it.

Command line::

    python tools/exercises.py student [--out _build/student] notebooks/*.ipynb
    python tools/exercises.py verify notebooks/*.ipynb
"""

from __future__ import annotations

import argparse
import ast
import copy
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path

import nbformat

STUB_MESSAGE = "Exercise: write the body of {name}()"
_LABEL = re.compile(r"^:label:\s*(\S+)", re.MULTILINE)
_TITLE = re.compile(r"`{3,}\{exercise\}\s*(.*)")


@dataclass
class Exercise:
    """One exercise of a notebook: its label and the indices of its cells."""

    label: str
    title: str
    prompt: int
    solution: int | None = None
    check: int | None = None


@dataclass
class CheckResult:
    """Outcome of one exercise's check against its stub."""

    label: str
    failed_on_stub: bool
    error: str = ""


@dataclass
class StudentRun:
    """Outcome of running a whole student notebook."""

    path: str
    results: list[CheckResult] = field(default_factory=list)
    other_errors: list[str] = field(default_factory=list)

    @property
    def vacuous(self) -> list[str]:
        return [r.label for r in self.results if not r.failed_on_stub]


class ExerciseError(ValueError):
    """A notebook's exercise cells do not follow the tagging rules."""


def tags(cell) -> list[str]:
    return list(cell.get("metadata", {}).get("tags", []))


def find_exercises(nb, name: str = "notebook") -> list[Exercise]:
    """Return the exercises of ``nb`` in order; raise if the tagging is broken."""
    found: list[Exercise] = []
    for i, cell in enumerate(nb.cells):
        t = tags(cell)
        if "exercise" in t:
            if cell.cell_type != "markdown":
                raise ExerciseError(f"{name}: cell {i} is tagged 'exercise' but is not markdown")
            m = _LABEL.search(cell.source)
            if not m:
                raise ExerciseError(f"{name}: exercise cell {i} has no ':label:' line")
            title = _TITLE.search(cell.source)
            found.append(Exercise(m.group(1), title.group(1).strip() if title else "", i))
            continue
        for role in ("solution", "check"):
            if role in t:
                if cell.cell_type != "code":
                    raise ExerciseError(f"{name}: cell {i} is tagged {role!r} but is not code")
                if not found:
                    raise ExerciseError(f"{name}: {role} cell {i} comes before any exercise")
                ex = found[-1]
                if getattr(ex, role) is not None:
                    raise ExerciseError(f"{name}: exercise {ex.label} has two {role} cells")
                if role == "check" and ex.solution is None:
                    raise ExerciseError(
                        f"{name}: exercise {ex.label}: check cell {i} precedes its solution"
                    )
                setattr(ex, role, i)
    labels = [ex.label for ex in found]
    for ex in found:
        if ex.solution is None or ex.check is None:
            raise ExerciseError(f"{name}: exercise {ex.label} needs one solution and one check cell")
        if labels.count(ex.label) > 1:
            raise ExerciseError(f"{name}: exercise label {ex.label} is used twice")
    return found


def stub_source(source: str, where: str = "solution cell") -> str:
    """Replace the body of every top-level function in ``source`` by a stub.

    Keeps imports, decorators, signatures and docstrings. Anything else at
    the top level (assignments, expressions, classes) would leak solution
    code into the student version, so it is rejected.
    """
    tree = ast.parse(source)
    lines = source.splitlines()
    cuts = []  # (first line to drop, last line to drop, indent, name), 1-based
    for node in tree.body:
        if isinstance(node, (ast.Import, ast.ImportFrom)):
            continue
        if not isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            raise ExerciseError(
                f"{where}: line {node.lineno}: only imports and top-level functions may "
                f"appear in a solution cell (got {type(node).__name__})"
            )
        body = node.body
        has_doc = (
            isinstance(body[0], ast.Expr)
            and isinstance(body[0].value, ast.Constant)
            and isinstance(body[0].value.value, str)
        )
        first = body[1] if has_doc and len(body) > 1 else (None if has_doc else body[0])
        indent = " " * (body[0].col_offset)
        if first is None:  # docstring only: append the stub after it
            cuts.append((body[0].end_lineno + 1, body[0].end_lineno, indent, node.name))
        else:
            cuts.append((first.lineno, node.end_lineno, indent, node.name))
    for start, end, indent, name in reversed(cuts):
        stub = f'{indent}raise NotImplementedError("{STUB_MESSAGE.format(name=name)}")'
        lines[start - 1 : end] = [stub]
    return "\n".join(lines) + ("\n" if source.endswith("\n") else "")


def strip_outputs(nb) -> None:
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs = []
            cell.execution_count = None
        cell.get("metadata", {}).pop("execution", None)


def make_student(nb, name: str = "notebook"):
    """Return the student version of ``nb`` (a new notebook; ``nb`` is unchanged)."""
    exercises = find_exercises(nb, name)
    student = copy.deepcopy(nb)
    for ex in exercises:
        cell = student.cells[ex.solution]
        cell.source = stub_source(cell.source, f"{name}: exercise {ex.label}")
    strip_outputs(student)
    student.metadata["rotlib_student_version"] = True
    return student


def solution_lines(nb) -> set[str]:
    """Lines of solution code (function bodies) that must not reach students.

    Lines that also occur elsewhere in the notebook (outside solution
    cells) are not secrets, so they are left out.
    """
    elsewhere = set()
    secret = set()
    for cell in nb.cells:
        if "solution" not in tags(cell):  # lesson code, prompts (find-the-bug code), checks
            elsewhere.update(line.strip() for line in cell.source.splitlines())
            continue
        tree = ast.parse(cell.source)
        src = cell.source.splitlines()
        for node in tree.body:
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                body = node.body
                if isinstance(body[0], ast.Expr) and isinstance(
                    getattr(body[0], "value", None), ast.Constant
                ):
                    body = body[1:]
                for stmt in body:
                    for line in src[stmt.lineno - 1 : stmt.end_lineno]:
                        s = line.strip()
                        if s and not s.startswith("#") and len(s) > 3:
                            secret.add(s)
    return secret - elsewhere - {"return", "pass", "else:", "try:", ")", "]", "}"}


def run_student(student, path: Path, timeout: int = 120) -> StudentRun:
    """Execute a student notebook; report which checks failed on their stubs."""
    from nbclient import NotebookClient

    nb = copy.deepcopy(student)
    client = NotebookClient(
        nb,
        timeout=timeout,
        kernel_name="python3",
        allow_errors=True,
        resources={"metadata": {"path": str(path.parent)}},
    )
    client.execute()
    exercises = find_exercises(nb, str(path))
    checks = {ex.check: ex.label for ex in exercises}
    run = StudentRun(str(path))
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        errors = [o for o in cell.outputs if o.get("output_type") == "error"]
        if i in checks:
            err = f"{errors[0]['ename']}: {errors[0]['evalue']}"[:200] if errors else ""
            run.results.append(CheckResult(checks[i], bool(errors), err))
        elif errors:
            run.other_errors.append(
                f"cell {i} ({', '.join(tags(cell)) or 'lesson'}) raised "
                f"{errors[0]['ename']}: {errors[0]['evalue']}"[:300]
            )
    return run


def write_student(paths, out: Path) -> list[Path]:
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for p in map(Path, paths):
        nb = nbformat.read(p, as_version=4)
        student = make_student(nb, str(p))
        target = out / p.name
        nbformat.write(student, target)
        written.append(target)
    return written


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="cmd", required=True)
    s = sub.add_parser("student", help="write the student version of each notebook")
    s.add_argument("notebooks", nargs="+")
    s.add_argument("--out", default="_build/student", type=Path)
    v = sub.add_parser("verify", help="run student notebooks: every check must fail on its stub")
    v.add_argument("notebooks", nargs="+")
    args = parser.parse_args(argv)
    if args.cmd == "student":
        for target in write_student(args.notebooks, args.out):
            print(f"wrote {target}")
        return 0
    status = 0
    for p in map(Path, args.notebooks):
        run = run_student(make_student(nbformat.read(p, as_version=4), str(p)), p)
        for r in run.results:
            verdict = "fails on stub (good)" if r.failed_on_stub else "PASSES ON STUB (vacuous)"
            print(f"{p.name}  {r.label:40s} {verdict}  {r.error}")
        for e in run.other_errors:
            print(f"{p.name}  ERROR {e}")
        status |= bool(run.vacuous or run.other_errors)
    return status


if __name__ == "__main__":
    sys.exit(main())
