"""Sphinx extension: the PDF edition (``make pdf``) with Debian's TeX packages only.

Loaded from ``_config.yml`` (``sphinx.local_extensions``); it acts only on the LaTeX
builder. Jupyter Book's LaTeX support (``sphinx-jupyterbook-latex``, on with
``latex.use_jupyterbook_latex``) turns the table of contents' parts into parts and
its chapters into chapters, moves the landing page to the front, frames code cells
and their outputs, and writes math with ``unicode-math``. Its LaTeX class,
``jupyterBook.cls``, also loads ``bbm.sty`` for seven blackboard-bold shorthands
(``\\RR``, ``\\NN``, ...) that this course never uses; ``bbm`` is only in Debian's
``texlive-fonts-extra`` (hundreds of megabytes, minutes of CI install). So, once the
builder has copied the class into ``_build/latex``, this extension removes that one
``\\RequirePackage{bbm}`` and maps the shorthands to ``amssymb``'s ``\\mathbb``.
The packages the PDF then needs are the ones ``.ci/run`` installs: texlive-xetex,
texlive-latex-extra, latexmk, fonts-freefont-otf, fonts-lmodern (and poppler-utils
for the test).

Animations: the PDF shows each one as its first frame (``rotlib.plotting.to_jshtml``
offers it as ``image/png``, which the LaTeX builder prefers to HTML).
"""

from __future__ import annotations

from pathlib import Path

from sphinx.application import Sphinx
from sphinx.util import logging

logger = logging.getLogger(__name__)

CLASS_FILE = "jupyterBook.cls"


def patch_class(text: str) -> str:
    """``jupyterBook.cls`` without ``bbm`` (``\\mathbbm`` -> ``\\mathbb``)."""
    return text.replace("\\RequirePackage{bbm}\n", "").replace("\\mathbbm", "\\mathbb")


def _patch_latex_class(app: Sphinx, exception: Exception | None) -> None:
    if exception is not None or app.builder.format != "latex":
        return
    cls = Path(app.outdir) / CLASS_FILE
    if cls.is_file():
        cls.write_text(patch_class(cls.read_text(encoding="utf-8")), encoding="utf-8")
        logger.info("pdf_edition: %s no longer needs bbm.sty", CLASS_FILE)


def setup(app: Sphinx) -> dict:
    app.connect("build-finished", _patch_latex_class)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
