"""Grade a student's notebooks: run each exercise's solution cell against the canonical check.

Usage::

    python tools/grade.py SUBMISSION_DIR [--report grade.json] [--markdown grade.md]
                          [--junit grade.xml] [--timeout 60] [--jobs 2] [--fail-incomplete]

(``make grade SUBMISSION=DIR [REPORT=FILE]`` runs it with the Markdown summary and
the JUnit XML written next to ``REPORT``.)

``SUBMISSION_DIR`` holds any subset of the student notebooks, named as the site
serves them (``01_so3.ipynb``, ...). For every exercise of every chapter of the
course (the source notebooks in ``notebooks/``):

1. one worker process per chapter runs the chapter's canonical *lesson* cells
   in order, in an IPython shell (Matplotlib's Agg backend, no figures drawn);
2. at each exercise it forks one child per candidate solution. The child runs
   the candidate (the code of the student's solution cell, found by the label
   in its metadata ``rotlib.exercise``, or else by the ``### Exercise N.M``
   heading above it), then the exercise's **canonical check** from the source
   notebook; its output is capped, its time limited (``--timeout``, then it is
   killed), and it reports one result record;
3. the worker then runs the *reference* solution and check itself and goes on,
   so the lesson cells after an exercise never depend on the student's work.

The student's own check cells, and anything else they added, are never run.
Statuses: ``passed``; ``failed`` (the check raised: its first line is the
message, e.g. the stub's ``NotImplementedError``); ``error`` (the solution
cell itself does not run: a syntax error, an exception at definition time, a
crashed process); ``timeout``; ``missing`` (no notebook, or no solution cell
for that exercise). Points: 1 per exercise unless the exercise cell's metadata
says ``"points": 2``. The exit status is 0 whenever grading completed,
whatever the score; with ``--fail-incomplete`` it is 1 below full marks.

The same machinery proves the checks in ``make test`` (tests/test_grade.py):
every check fails on its stub, every reference passes, every wrong mutant
(``tests/mutants/<notebook-stem>.py``, see :func:`parse_mutants`) fails and
every alternative passes.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import select
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

sys.path.insert(0, str(Path(__file__).resolve().parent))
import exercises as exlib  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
SOURCE_DIR = ROOT / "notebooks"
OUTPUT_CAP = 200_000  # bytes of stdout/stderr kept from one candidate
STATUSES = ("passed", "failed", "error", "timeout", "missing")


# --- results ---------------------------------------------------------------------------


@dataclass
class Result:
    """The outcome of one candidate solution of one exercise (one record of the JSON report)."""

    label: str
    number: str
    chapter: str
    title: str = ""
    points: float = 0.0
    max_points: float = 1.0
    passed: bool = False
    status: str = "missing"
    message: str = ""
    seconds: float = 0.0
    output: str = field(default="", repr=False)

    def record(self) -> dict:
        d = asdict(self)
        d.pop("output")
        return d


def first_line(text: str) -> str:
    for line in str(text).splitlines():
        if line.strip():
            return line.strip()
    return ""


def exception_message(exc: BaseException) -> str:
    """``Type: first line`` of an exception, as the notebook's traceback ends."""
    line = first_line(str(exc))
    return f"{type(exc).__name__}: {line}" if line else type(exc).__name__


# --- the worker: one chapter, candidates forked at each exercise -------------------------


def _make_shell():
    os.environ["MPLBACKEND"] = "Agg"
    from IPython.core.interactiveshell import InteractiveShell
    from traitlets.config import Config

    cfg = Config()
    cfg.HistoryManager.enabled = False
    shell = InteractiveShell.instance(config=cfg)
    try:  # plain tracebacks in the report (IPython 9 calls the scheme "nocolor", 8 "NoColor")
        shell.colors = "nocolor"
    except Exception:  # noqa: BLE001
        shell.colors = "NoColor"
    shell.run_cell("import matplotlib; matplotlib.use('Agg')", store_history=False, silent=True)
    return shell


def _lesson_source(source: str) -> str:
    # `%matplotlib inline` would draw every figure as PNG: grading needs no figures
    return re.sub(r"^(\s*)%matplotlib\b.*$", r"\1pass", source, flags=re.M)


class _CappedStream:
    """A text stream that keeps the first ``cap`` characters and drops the rest."""

    def __init__(self, cap: int):
        self.cap, self.parts, self.size, self.dropped = cap, [], 0, 0

    def write(self, s):
        s = str(s)
        room = self.cap - self.size
        if room > 0:
            self.parts.append(s[:room])
            self.size += min(len(s), room)
        self.dropped += max(0, len(s) - max(room, 0))
        return len(s)

    def flush(self):
        pass

    def isatty(self):
        return False

    def text(self):
        dropped = f"\n[... {self.dropped} characters of output dropped]" if self.dropped else ""
        return "".join(self.parts) + dropped


def _close_figures(shell):
    plt = sys.modules.get("matplotlib.pyplot")
    if plt is not None:
        plt.close("all")


def _run_candidate(shell, candidate: str, check: str) -> dict:
    """In the forked child: the candidate, then the canonical check. Returns a result record."""
    res = shell.run_cell(candidate, store_history=False)
    if res.error_before_exec is not None:
        e = res.error_before_exec
        where = f" (line {e.lineno})" if isinstance(e, SyntaxError) and e.lineno else ""
        return {"status": "error", "message": f"your solution cell does not compile: "
                f"{type(e).__name__}: {getattr(e, 'msg', None) or first_line(str(e))}{where}"}
    if res.error_in_exec is not None:
        return {"status": "error",
                "message": f"your solution cell raised {exception_message(res.error_in_exec)}"}
    res = shell.run_cell(check, store_history=False)
    if res.error_before_exec is not None:
        return {"status": "error", "message": f"the check does not compile: {res.error_before_exec}"}
    if res.error_in_exec is not None:
        return {"status": "failed", "message": exception_message(res.error_in_exec)}
    return {"status": "passed", "message": ""}


def _child(shell, candidate: str, check: str, wfd: int, cap: int) -> None:
    """Body of the forked child: never returns."""
    code = 0
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.dup2(devnull, 2)
        stream = _CappedStream(cap)
        sys.stdout = sys.stderr = stream
        try:
            import resource

            with open("/proc/self/statm") as f:
                vm = int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
            limit = vm + (3 << 30)
            resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
        except (OSError, ValueError, ImportError):
            pass
        record = _run_candidate(shell, candidate, check)
        record["output"] = stream.text()[-20_000:]
        data = json.dumps(record).encode()
        view = memoryview(data)
        while view:
            n = os.write(wfd, view)
            view = view[n:]
    except BaseException:  # noqa: BLE001 - whatever happens, the child must not return
        code = 3
    finally:
        os._exit(code)


def run_forked(shell, candidate: str, check: str, timeout: float, cap: int = OUTPUT_CAP) -> dict:
    """Fork, run candidate + check in the child, enforce the timeout, read its record."""
    sys.stdout.flush()
    sys.stderr.flush()
    rfd, wfd = os.pipe()
    start = time.monotonic()
    pid = os.fork()
    if pid == 0:
        os.close(rfd)
        _child(shell, candidate, check, wfd, cap)
    os.close(wfd)
    chunks, deadline, timed_out = [], start + timeout, False
    while True:
        left = deadline - time.monotonic()
        if left <= 0:
            timed_out = True
            break
        ready, _, _ = select.select([rfd], [], [], left)
        if ready:
            data = os.read(rfd, 1 << 16)
            if not data:
                break
            chunks.append(data)
    os.close(rfd)
    if timed_out:
        try:
            os.kill(pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
    _, status = os.waitpid(pid, 0)
    seconds = time.monotonic() - start
    if timed_out:
        return {"status": "timeout", "message": f"still running after {timeout:g} s: stopped "
                "(an infinite loop?)", "seconds": seconds}
    try:
        record = json.loads(b"".join(chunks).decode())
    except (ValueError, UnicodeDecodeError):
        if os.WIFSIGNALED(status):
            how = f"killed by signal {os.WTERMSIG(status)} ({signal.Signals(os.WTERMSIG(status)).name})"
        else:
            how = f"exit status {os.WEXITSTATUS(status)}"
        record = {"status": "error", "message": f"the Python process running your solution crashed ({how})"}
    record["seconds"] = seconds
    return record


def work_chapter(source: Path, candidates: dict[str, list[list[str]]], timeout: float) -> dict:
    """Run one chapter's lesson cells; fork each candidate at its exercise.

    ``candidates`` maps a label to ``[key, source]`` pairs. Returns
    ``{"results": {label: {key: record}}, "lesson_errors": [...]}``.
    """
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ.setdefault(var, "1")
    nb = exlib.read_notebook(source)
    found = exlib.find_exercises(nb, str(source))
    by_solution = {ex.solution: ex for ex in found}
    checks = {ex.check for ex in found}
    os.chdir(source.parent)
    shell = _make_shell()
    out = {"results": {}, "lesson_errors": []}
    import warnings

    warnings.filterwarnings("ignore", message=".*non-interactive.*")
    for i, cell in enumerate(nb.cells):
        if cell.cell_type != "code" or i in checks:
            continue
        ex = by_solution.get(i)
        if ex is None:
            res = shell.run_cell(_lesson_source(cell.source), store_history=False)
            _close_figures(shell)
            if not res.success:
                err = res.error_before_exec or res.error_in_exec
                out["lesson_errors"].append(f"{source.name}: lesson cell {i}: {exception_message(err)}")
            continue
        check = nb.cells[ex.check].source
        out["results"][ex.label] = {
            key: run_forked(shell, cand, check, timeout) for key, cand in candidates.get(ex.label, [])
        }
        res = shell.run_cell(cell.source, store_history=False)  # the reference, for what follows
        res2 = shell.run_cell(check, store_history=False)
        _close_figures(shell)
        if not (res.success and res2.success):
            err = res.error_before_exec or res.error_in_exec or res2.error_before_exec or res2.error_in_exec
            out["lesson_errors"].append(
                f"{source.name}: the reference solution of {ex.label} fails its check: "
                f"{exception_message(err)}"
            )
    return out


def _worker_main(job_path: str, out_path: str) -> int:
    job = json.loads(Path(job_path).read_text())
    # the worker's own output (lesson prints) is not the report
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    sys.stdout = open(os.devnull, "w")  # noqa: SIM115
    try:
        result = work_chapter(Path(job["source"]), job["candidates"], job["timeout"])
    except exlib.ExerciseError as err:
        result = {"results": {}, "lesson_errors": [str(err)]}
    Path(out_path).write_text(json.dumps(result))
    return 0


def run_chapters(jobs: dict[Path, dict[str, list[list[str]]]], timeout: float = 60.0,
                 parallel: int = 2) -> dict[Path, dict]:
    """Run :func:`work_chapter` for several chapters, ``parallel`` worker processes at a time."""
    results: dict[Path, dict] = {}
    pending = list(jobs.items())
    running: list[tuple[Path, subprocess.Popen, str, str, float]] = []
    with tempfile.TemporaryDirectory(prefix="grade-") as tmp:
        while pending or running:
            while pending and len(running) < max(1, parallel):
                source, cands = pending.pop(0)
                job = Path(tmp) / f"{source.stem}.job.json"
                out = Path(tmp) / f"{source.stem}.out.json"
                job.write_text(json.dumps({"source": str(source), "candidates": cands, "timeout": timeout}))
                proc = subprocess.Popen(
                    [sys.executable, str(Path(__file__).resolve()), "--worker", str(job), str(out)],
                    stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                    env={**os.environ, "MPLBACKEND": "Agg", "PYDEVD_DISABLE_FILE_VALIDATION": "1"},
                )
                running.append((source, proc, str(job), str(out), time.monotonic()))
            time.sleep(0.05)
            for item in list(running):
                source, proc, _, out, _ = item
                if proc.poll() is None:
                    continue
                running.remove(item)
                err = proc.stderr.read().decode(errors="replace") if proc.stderr else ""
                if proc.returncode == 0 and Path(out).exists():
                    results[source] = json.loads(Path(out).read_text())
                else:
                    results[source] = {"results": {}, "lesson_errors": [
                        f"{source.name}: the grading worker failed (exit {proc.returncode}): "
                        f"{first_line(err.strip().splitlines()[-1] if err.strip() else '')}"]}
    return results


# --- submissions ---------------------------------------------------------------------------


def _student_solution(nb, ex: exlib.Exercise) -> str | None:
    """The student's solution cell of an exercise.

    Found by the label in its metadata (student notebooks), else as the first code cell
    below the exercise's "Exercise N.M" heading (student notebooks whose metadata was
    lost), else as the first ``solution``-tagged cell below the exercise's ``:label:``
    (a chapter's source notebook, so an instructor can grade the reference solutions).
    """
    for cell in nb.cells:
        meta = cell.get("metadata", {}).get("rotlib", {})
        if cell.get("cell_type") == "code" and isinstance(meta, dict) and meta.get("exercise") == ex.label:
            return cell.source
    heading = re.compile(rf"^#+\s*Exercise\s+{re.escape(ex.number)}\b", re.M)
    label = re.compile(rf"^:label:\s*{re.escape(ex.label)}\s*$", re.M)
    for k, cell in enumerate(nb.cells):
        if cell.get("cell_type") != "markdown":
            continue
        if heading.search(cell.source):
            for nxt in nb.cells[k + 1 :]:
                if nxt.get("cell_type") == "code":
                    return nxt.source
            return None
        if label.search(cell.source):
            for nxt in nb.cells[k + 1 :]:
                if nxt.get("cell_type") == "code" and "solution" in exlib.tags(nxt):
                    return nxt.source
            return None
    return None


def source_exercises(source_dir: Path = SOURCE_DIR) -> dict[Path, list[exlib.Exercise]]:
    """Every source chapter in table-of-contents order, with its numbered exercises."""
    course = exlib.load_course(ROOT)
    paths = [ROOT / f"{doc}.ipynb" for doc in course.chapters if (ROOT / f"{doc}.ipynb").exists()]
    if Path(source_dir).resolve() != SOURCE_DIR.resolve():
        paths = sorted(Path(source_dir).glob("*.ipynb"))
    out = {}
    for p in paths:
        nb = exlib.read_notebook(p)
        out[p] = exlib.exercise_numbers(nb, str(p), course, exlib._docname_of(p, course))
    return out


def grade(submission: Path, timeout: float = 60.0, parallel: int = 2,
          source_dir: Path = SOURCE_DIR) -> list[Result]:
    """Grade every exercise of the course against the notebooks in ``submission``."""
    chapters = source_exercises(source_dir)
    results: dict[tuple[str, str], Result] = {}
    jobs: dict[Path, dict] = {}
    for source, found in chapters.items():
        sub = Path(submission) / source.name
        nb, why = None, f"{source.name} is not in the submission"
        if sub.exists():
            try:
                nb = exlib.read_notebook(sub)
            except exlib.ExerciseError as err:
                why = f"cannot read {source.name}: {err}"
        for ex in found:
            r = Result(ex.label, ex.number, source.stem, ex.title, 0.0, ex.points, message=why)
            results[(source.stem, ex.label)] = r
            if nb is None:
                continue
            code = _student_solution(nb, ex)
            if code is None:
                r.message = f"no solution cell for Exercise {ex.number} ({ex.label}) in {source.name}"
                continue
            jobs.setdefault(source, {})[ex.label] = [["student", code]]
    ran = run_chapters(jobs, timeout, parallel)
    for source, out in ran.items():
        for label, by_key in out["results"].items():
            rec = by_key.get("student")
            if rec is None:
                continue
            r = results[(source.stem, label)]
            r.status, r.message, r.seconds = rec["status"], rec["message"], round(rec["seconds"], 3)
            r.output = rec.get("output", "")
            r.passed = r.status == "passed"
            r.points = r.max_points if r.passed else 0.0
        if out["lesson_errors"]:  # a broken course notebook: never blame the student silently
            print("grade.py: warning: " + "; ".join(out["lesson_errors"]), file=sys.stderr)
            for (chap, _), r in results.items():
                if chap == source.stem and r.status == "missing" and Path(submission, source.name).exists():
                    r.status, r.message = "error", "grading failed: " + out["lesson_errors"][0]
    return list(results.values())


# --- reports -------------------------------------------------------------------------------


def report_json(results: list[Result]) -> dict:
    return {
        "score": float(sum(r.points for r in results)),
        "max_score": float(sum(r.max_points for r in results)),
        "exercises": [r.record() for r in results],
    }


def report_table(results: list[Result]) -> str:
    rows = [("Exercise", "Status", "Points", "Message")]
    for r in results:
        rows.append((f"{r.number} {r.label}", r.status, f"{r.points:g}/{r.max_points:g}", r.message[:90]))
    w = [max(len(row[k]) for row in rows) for k in range(3)]
    lines = [f"{a:<{w[0]}}  {b:<{w[1]}}  {c:>{w[2]}}  {d}" for a, b, c, d in rows]
    lines.insert(1, "-" * min(150, sum(w) + 6 + 40))
    data = report_json(results)
    lines.append(f"score: {data['score']:g} / {data['max_score']:g}")
    return "\n".join(lines)


def _md(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ").replace("`", "'")


def report_markdown(results: list[Result]) -> str:
    data = report_json(results)
    icon = {"passed": "✅", "failed": "❌", "error": "💥", "timeout": "⏱️", "missing": "➖"}
    lines = [f"## Grading: {data['score']:g} / {data['max_score']:g} points", "",
             "| Exercise | Title | Status | Points | Message |", "|---|---|---|---|---|"]
    for r in results:
        lines.append(f"| {r.number} | {_md(r.title)} | {icon[r.status]} {r.status} | "
                     f"{r.points:g}/{r.max_points:g} | {_md(r.message[:200])} |")
    return "\n".join(lines) + "\n"


def report_junit(results: list[Result]) -> str:
    by_chapter: dict[str, list[Result]] = {}
    for r in results:
        by_chapter.setdefault(r.chapter, []).append(r)
    out = ['<?xml version="1.0" encoding="UTF-8"?>', "<testsuites>"]
    for chapter, rs in by_chapter.items():
        fails = sum(r.status == "failed" for r in rs)
        errors = sum(r.status in ("error", "timeout") for r in rs)
        skipped = sum(r.status == "missing" for r in rs)
        out.append(f'  <testsuite name={quoteattr(chapter)} tests="{len(rs)}" failures="{fails}" '
                   f'errors="{errors}" skipped="{skipped}" time="{sum(r.seconds for r in rs):.3f}">')
        for r in rs:
            name = quoteattr(f"Exercise {r.number}: {r.title} ({r.label})")
            out.append(f'    <testcase classname={quoteattr(chapter)} name={name} time="{r.seconds:.3f}">')
            msg = quoteattr(r.message)
            if r.status == "failed":
                out.append(f"      <failure message={msg}>{escape(r.output[-5000:])}</failure>")
            elif r.status in ("error", "timeout"):
                out.append(f'      <error type="{r.status}" message={msg}>{escape(r.output[-5000:])}</error>')
            elif r.status == "missing":
                out.append(f"      <skipped message={msg}/>")
            out.append("    </testcase>")
        out.append("  </testsuite>")
    out.append("</testsuites>")
    return "\n".join(out) + "\n"


# --- mutants -------------------------------------------------------------------------------

_MUTANT_HEADER = re.compile(r"^# %%\s+(\S+)\s+(wrong|alternative):\s*(\S.*)$")


@dataclass
class Mutant:
    """One section of ``tests/mutants/<stem>.py``: a wrong or an alternative solution."""

    label: str
    kind: str  # "wrong" | "alternative"
    description: str
    source: str
    line: int

    @property
    def key(self) -> str:
        return f"{self.kind}@{self.line}"


class MutantError(ValueError):
    """A mutants file does not follow the format."""


def parse_mutants(path: Path, labels: set[str] | None = None) -> list[Mutant]:
    """Read a mutants file: a module docstring, then sections introduced by
    ``# %% <label> wrong: <the mistake>`` or ``# %% <label> alternative: <how it differs>``,
    each a complete replacement of that exercise's solution cell."""
    import ast

    path = Path(path)
    text = path.read_text(encoding="utf-8")
    lines = text.splitlines()
    try:
        tree = ast.parse(text)
    except SyntaxError as err:
        raise MutantError(f"{path}:{err.lineno}: syntax error: {err.msg}") from None
    head = tree.body[0] if tree.body else None
    if not (isinstance(head, ast.Expr) and isinstance(head.value, ast.Constant)
            and isinstance(head.value.value, str)):
        raise MutantError(f"{path}: must start with a module docstring saying what the file is")
    doc_end = tree.body[0].end_lineno
    mutants: list[Mutant] = []
    for n, line in enumerate(lines, 1):
        if line.startswith("# %%"):
            m = _MUTANT_HEADER.match(line)
            if not m:
                raise MutantError(f"{path}:{n}: malformed header {line!r}; expected "
                                  "'# %% <label> wrong: <the mistake>' or '# %% <label> alternative: <how>'")
            if labels is not None and m.group(1) not in labels:
                raise MutantError(f"{path}:{n}: unknown exercise label {m.group(1)!r} "
                                  f"(known: {', '.join(sorted(labels))})")
            mutants.append(Mutant(m.group(1), m.group(2), m.group(3).strip(), "", n))
        elif not mutants and n > doc_end and line.strip() and not line.lstrip().startswith("#"):
            raise MutantError(f"{path}:{n}: code before the first '# %%' section header")
    for k, mu in enumerate(mutants):
        end = mutants[k + 1].line - 1 if k + 1 < len(mutants) else len(lines)
        mu.source = "\n".join(lines[mu.line : end]).strip("\n") + "\n"
        if not mu.source.strip():
            raise MutantError(f"{path}:{mu.line}: section {mu.label} {mu.kind} has no code")
    return mutants


# --- command line --------------------------------------------------------------------------


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["--worker"]:
        return _worker_main(argv[1], argv[2])
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("submission", type=Path, help="folder of the student's filled student notebooks")
    p.add_argument("--report", type=Path, help="write the JSON report here")
    p.add_argument("--markdown", type=Path,
                   help="write the Markdown summary here (e.g. $GITHUB_STEP_SUMMARY)")
    p.add_argument("--junit", type=Path, help="write JUnit XML here (one test case per exercise)")
    p.add_argument("--timeout", type=float, default=60.0, help="seconds per exercise (default 60)")
    p.add_argument("--jobs", type=int, default=min(2, os.cpu_count() or 1), help="chapters graded at once")
    p.add_argument("--fail-incomplete", action="store_true", help="exit 1 unless the score is full marks")
    args = p.parse_args(argv)
    if not args.submission.is_dir():
        print(f"grade.py: error: SUBMISSION {str(args.submission)!r} is not a folder of notebooks",
              file=sys.stderr)
        return 2
    start = time.monotonic()
    try:
        results = grade(args.submission, args.timeout, args.jobs)
    except exlib.ExerciseError as err:
        print(f"grade.py: error in the course notebooks: {err}", file=sys.stderr)
        return 2
    data = report_json(results)
    print(report_table(results))
    print(f"graded in {time.monotonic() - start:.1f} s")
    for path, text in ((args.report, json.dumps(data, indent=2) + "\n"),
                       (args.markdown, report_markdown(results)), (args.junit, report_junit(results))):
        if path:
            path.parent.mkdir(parents=True, exist_ok=True)
            with open(path, "a" if str(path) == os.environ.get("GITHUB_STEP_SUMMARY") else "w",
                      encoding="utf-8") as f:
                f.write(text)
    if args.fail_incomplete and data["score"] < data["max_score"]:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
