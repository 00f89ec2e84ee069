"""Sphinx extension: ``window.rotlibjs`` on every page, each explorer's code only where it is used.

Loaded from ``_config.yml`` (``sphinx.local_extensions``). Files, all plain JavaScript
and CSS with no build step, under ``book/_static/`` (``html_static_path``):

- ``rotlibjs.js``: the course's rotation formulas in JavaScript (``window.rotlibjs``,
  the twin of rotlib), small, added to every page;
- ``explorers/common.js`` and ``explorers/explorers.css``: drawing, layout and the
  render loop shared by the explorers;
- ``explorers/<name>.js``: one file per explorer.

A chapter embeds an explorer with a raw HTML container in a markdown cell tagged
``explorer``: ``<div class="rotlib-explorer" data-explorer="<name>">...</div>``. On a
page whose HTML has such a container, this extension adds the shared files and that
explorer's file (deferred, after ``rotlibjs.js``); other pages get none of them. A
container naming an explorer that has no file is a build warning, so the strict build
(``-W``) fails. Jupyter Book adds every ``.js`` and ``.css`` under a ``_static`` folder
at the project root to every page; entries under ``explorers/`` are taken back out of
``html_js_files`` and ``html_css_files`` so that they stay page-specific.
"""

from __future__ import annotations

import re
from pathlib import Path

from sphinx.application import Sphinx
from sphinx.util import logging

logger = logging.getLogger(__name__)

STATIC = Path(__file__).resolve().parents[1] / "book" / "_static"
FOLDER = "explorers"
CONTAINER = re.compile(r"<div\b[^>]*\bclass=\"rotlib-explorer\"[^>]*\bdata-explorer=\"([a-z0-9-]+)\"")


def explorers_in(html: str) -> list[str]:
    """Names of the explorers whose containers are in ``html``, in order, once each."""
    return list(dict.fromkeys(CONTAINER.findall(html)))


def available() -> set[str]:
    """Explorer names that have a script in ``book/_static/explorers/``."""
    return {p.stem for p in (STATIC / FOLDER).glob("*.js")} - {"common"}


def _entry_name(entry) -> str:
    return entry if isinstance(entry, str) else entry[0]


def _config_inited(app: Sphinx, config) -> None:
    for key in ("html_js_files", "html_css_files"):
        kept = [e for e in getattr(config, key) if not _entry_name(e).startswith(FOLDER + "/")]
        setattr(config, key, kept)


def _page(app: Sphinx, pagename: str, templatename: str, context: dict, doctree) -> None:
    names = explorers_in(context.get("body") or "")
    if not names:
        return
    known = available()
    for name in names:
        if name not in known:
            logger.warning(
                "explorers_site: %s embeds explorer %r, but book/_static/%s/%s.js does not exist "
                "(known: %s)", pagename, name, FOLDER, name, ", ".join(sorted(known)),
            )
    app.add_css_file(f"{FOLDER}/explorers.css")
    app.add_js_file(f"{FOLDER}/common.js", loading_method="defer")
    for name in names:
        if name in known:
            app.add_js_file(f"{FOLDER}/{name}.js", loading_method="defer")


def setup(app: Sphinx) -> dict:
    # every page: small, and it lets outside checks call window.rotlibjs anywhere
    app.add_js_file("rotlibjs.js", loading_method="defer")
    app.connect("config-inited", _config_inited, priority=900)
    app.connect("html-page-context", _page)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
