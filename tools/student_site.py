"""Sphinx extension: every way from the course site to a notebook leads to the STUDENT version.

Loaded from ``_config.yml`` (``sphinx.local_extensions``). The repository is named in
one place only, ``repository.url`` of ``_config.yml``; everything here derives from it
(``tools/exercises.py`` says how the published site URL is derived).

1. **Downloads.** After the HTML build, every notebook the site serves
   (``_sources/notebooks/*.ipynb``, the toolbar's ``.ipynb`` button, and any copy
   under ``_downloads/``) is overwritten with the student version written by
   ``tools/exercises.py`` (the source notebook itself never reaches the site).
2. **rotlib for students.** ``make book`` builds rotlib's wheel into ``_build/wheel``;
   it is copied to ``downloads/`` with an ``index.html`` listing it, so
   ``pip install --no-index --find-links <folder or URL> rotlib`` finds it (the
   recipe on the "running the notebooks" page). A missing wheel is a build warning.
3. **Launch buttons.** The theme's Binder and Colab links point at the source
   notebooks; they are replaced by

   - Binder: ``https://mybinder.org/v2/gh/ORG/REPO/main?urlpath=lab/tree/_build/student/NAME.ipynb``
     (``binder/postBuild`` installs rotlib and writes the student notebooks there);
   - Colab: ``https://colab.research.google.com/github/ORG/REPO/blob/student-notebooks/NAME.ipynb``
     (the publish workflow pushes ``_build/student/*.ipynb`` to the branch ``student-notebooks``).
Exercise numbers per chapter ("Exercise 7.3") need no code here: ``_toc.yml`` numbers
the Course part and sphinx-exercise numbers each exercise within its chapter, in its
title and in ``{numref}`` (tests/test_student_site.py checks that the student
notebooks say the same).
"""

from __future__ import annotations

import html
import shutil
import sys
from pathlib import Path

from sphinx.util import logging

LOGGER = logging.getLogger(__name__)
HERE = Path(__file__).resolve().parent
STUDENT_BRANCH = "student-notebooks"
STUDENT_DIR = "_build/student"


def _exercises():
    if str(HERE) not in sys.path:
        sys.path.insert(0, str(HERE))
    import exercises

    return exercises


def _org_repo(app) -> tuple[str, str]:
    url = app.config.html_theme_options.get("repository_url", "")
    org, repo = url.rstrip("/").split("/")[-2:]
    return org, repo


def _chapter_notebook(app, pagename: str) -> Path | None:
    path = Path(app.srcdir) / f"{pagename}.ipynb"
    return path if pagename.startswith("notebooks/") and path.exists() else None


def fix_launch_buttons(app, pagename, templatename, context, doctree):
    """Binder and Colab open the student notebook (runs after the theme's own handler)."""
    if _chapter_notebook(app, pagename) is None:
        return
    org, repo = _org_repo(app)
    name = Path(pagename).name + ".ipynb"
    urls = {
        "Binder": f"https://mybinder.org/v2/gh/{org}/{repo}/main?urlpath=lab/tree/{STUDENT_DIR}/{name}",
        "Colab": f"https://colab.research.google.com/github/{org}/{repo}/blob/{STUDENT_BRANCH}/{name}",
    }
    for group in context.get("header_buttons", []):
        if group.get("label") != "launch-buttons":
            continue
        for button in group.get("buttons", []):
            if button.get("text") in urls:
                button["url"] = urls[button["text"]]
            elif button.get("type") == "link":  # any other launcher would open the solutions
                button["url"] = urls["Binder"]
        group["tooltip"] = "Open the student notebook (solutions left for you to write)"


def _student_versions(app) -> dict[str, object]:
    ex = _exercises()
    course = ex.load_course(Path(app.srcdir))
    out = {}
    for doc in course.chapters:
        src = Path(app.srcdir) / f"{doc}.ipynb"
        if src.exists():
            out[src.name] = ex.make_student(ex.read_notebook(src), str(src), course, doc)
    return out


def _write_downloads(app, outdir: Path) -> None:
    wheels = sorted((Path(app.srcdir) / "_build" / "wheel").glob("rotlib-*.whl"))
    dest = outdir / "downloads"
    if not wheels:
        LOGGER.warning("student_site: no rotlib wheel in _build/wheel (run `make book`, which builds it)")
        return
    dest.mkdir(exist_ok=True)
    for old in dest.glob("rotlib-*.whl"):
        old.unlink()
    shutil.copy2(wheels[-1], dest / wheels[-1].name)
    req = Path(app.srcdir) / "requirements-student.txt"
    if req.exists():
        shutil.copy2(req, dest / req.name)
    items = "\n".join(
        f'<li><a href="{html.escape(p.name)}">{html.escape(p.name)}</a></li>' for p in sorted(dest.iterdir())
        if p.name != "index.html"
    )
    (dest / "index.html").write_text(
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        "<title>Downloads: rotlib for the course notebooks</title></head>\n<body><main>\n"
        "<h1>Downloads</h1>\n<p>rotlib, the course library, as a wheel, and the students' "
        'requirements. See <a href="../book/index.html#run-locally">running the notebooks</a>.</p>\n'
        f"<ul>\n{items}\n</ul>\n</main></body></html>\n",
        encoding="utf-8",
    )


def replace_notebooks(app, exception):
    """After an HTML build: every served chapter notebook is its student version."""
    if exception is not None or app.builder.format != "html":
        return
    import nbformat

    outdir = Path(app.outdir)
    students = _student_versions(app)
    served = list((outdir / "_sources").rglob("*.ipynb")) + list((outdir / "_downloads").rglob("*.ipynb"))
    for path in served:
        if path.name in students:
            nbformat.write(students[path.name], path)
        else:  # a notebook the site must not serve as it is
            LOGGER.warning(f"student_site: {path.relative_to(outdir)} is not a chapter's student notebook")
    for name, student in students.items():  # the toolbar's download, even if Sphinx did not copy it
        target = outdir / "_sources" / "notebooks" / name
        target.parent.mkdir(parents=True, exist_ok=True)
        nbformat.write(student, target)
    _write_downloads(app, outdir)


def setup(app):
    app.connect("html-page-context", fix_launch_buttons, priority=600)
    app.connect("build-finished", replace_notebooks)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
