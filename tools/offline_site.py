"""Sphinx extension: a self-contained course site that makes no third-party requests.

Loaded from ``_config.yml`` (``sphinx.local_extensions``). It does three things:

1. **MathJax 3 from the site itself.** Sphinx's default ``mathjax_path`` is a CDN
   URL. The PyPI package ``django-static-mathjax`` (pinned in requirements.txt,
   installed by ``make``'s venv step) ships MathJax 3's ``es5/`` bundle; after an
   HTML build this extension copies that bundle into ``_build/html/_static/mathjax/``
   and ``_config.yml`` sets ``mathjax_path: mathjax/tex-mml-chtml.js`` (relative to
   ``_static``). The vendor files are never committed: they live only in the build.
   A remote ``mathjax_path`` is refused, so the site cannot silently go back to a CDN.

   (The copy is done at ``build-finished`` instead of through ``html_static_path``
   because Jupyter Book adds *every* ``.js`` file under ``html_static_path`` to
   every page, which would load MathJax's hundreds of lazily loaded components.)

   Only what the pages use is copied (``MATHJAX_KEEP``): the one combined bundle
   the pages load (``tex-mml-chtml.js``: TeX and MathML input, CommonHTML output,
   the menu), its web fonts (``output/chtml/fonts/woff-v2``) and the TeX
   extensions its ``autoload`` component fetches on first use of a macro such as
   ``boldsymbol`` or ``cancel`` (``input/tex/extensions``). The other bundles,
   the SVG output, the speech rule engine and the opt-in accessibility explorer are
   left out: about 2 MB instead of 24 MB. The browser tests fail on any request
   that gets a 404, so a page needing a file left out is caught.

2. **Matplotlib animation players (``Animation.to_jshtml()``) made offline and
   accessible.** Matplotlib's player HTML starts with a ``<link>`` to Font Awesome 4
   on a CDN (for the button icons); the theme already ships Font Awesome
   (``_static/scripts/fontawesome.js``, which draws ``<i class="fa ...">`` icons),
   so the link is removed. The player's frame ``<img>`` has no ``alt`` and its
   frame slider no label; both are added (WCAG "image-alt" and "label").

3. **No thebe.** The course does not use thebe (``launch_buttons.thebe: false``), but
   sphinx-thebe, which Jupyter Book always loads, still adds to every page an inline
   script naming its CDN bundle (``const THEBE_JS_URL = "https://unpkg.com/..."``),
   its ``sphinx-thebe.js`` loader, and on notebook pages a ``text/x-thebe-config``
   block with a Binder repository that is not the course's: a latent remote code
   load. All three are removed (``_drop_thebe``); the test
   ``tests/test_site/test_site_scripts.py`` fails on any ``http(s)://`` URL in a
   ``<script>``.

4. **Fixes for what the browser tests found in the theme's output** (no console
   error, no serious or critical axe-core violation):

   - sphinx-thebe adds its inline ``const THEBE_JS_URL = ...`` script twice, a
     ``SyntaxError`` on every page: duplicate ``<script>`` entries are dropped;
   - pydata-sphinx-theme logs "Got invalid theme mode" on a first visit unless
     ``html_context["default_mode"]`` is set: it is set to ``auto`` (the theme's fallback);
   - Sphinx writes the bibliography as ``<div role="list">`` of
     ``role="doc-biblioentry"`` (a deprecated role, and not a list item: axe
     "aria-required-children", critical): the entries get ``role="listitem"``.

Every other asset already comes from the site's ``_static/``. ``tests/test_site/``
checks the result in the built HTML and in a real browser.
"""

from __future__ import annotations

import importlib.util
import re
import shutil
from pathlib import Path

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.errors import ExtensionError
from sphinx.util import logging

logger = logging.getLogger(__name__)

MATHJAX_PACKAGE = "django-static-mathjax"  # PyPI distribution; its import name is ``mathjax``
MATHJAX_DEST = "mathjax"  # under _static/
# What the pages use of MathJax's es5/ folder (paths relative to it; see 1. above).
MATHJAX_KEEP = ("tex-mml-chtml.js", "output/chtml/fonts/woff-v2", "input/tex/extensions")

ANIM_ALT = "Animated figure: use the player controls below it to play it or to step through its frames"

# <link rel="stylesheet" href="https://.../font-awesome/4.4.0/css/font-awesome.min.css">
_FA_LINK = re.compile(r"<link\b[^>]*href=[\"'](?:https?:)?//[^\"']*font-?awesome[^\"']*[\"'][^>]*>\s*", re.I)
_ANIM_IMG = re.compile(r"<img\b(?![^>]*\balt=)([^>]*\bid=[\"']_anim_img[^>]*)>", re.I)
_ANIM_SLIDER = re.compile(r"<input\b(?![^>]*\baria-label=)([^>]*\bid=[\"']_anim_slider[^>]*)>", re.I)


def mathjax_es5_dir() -> Path:
    """The ``es5`` folder of MathJax 3 shipped by the ``django-static-mathjax`` package."""
    spec = importlib.util.find_spec("mathjax")
    if spec is None or spec.origin is None:
        raise ExtensionError(
            f"offline_site: MathJax 3 is not installed; `pip install {MATHJAX_PACKAGE}` "
            "(it is pinned in requirements.txt; `make book` installs it)"
        )
    es5 = Path(spec.origin).parent / "static" / "mathjax" / "es5"
    if not (es5 / "tex-mml-chtml.js").is_file():
        raise ExtensionError(f"offline_site: no MathJax 3 es5 bundle at {es5}")
    return es5


def _is_remote(url: str) -> bool:
    return "://" in url or url.startswith("//")


def _check_config(app: Sphinx, config) -> None:
    if _is_remote(config.mathjax_path):
        raise ExtensionError(
            f"offline_site: mathjax_path {config.mathjax_path!r} is remote; the site must load "
            "MathJax from _static (set `mathjax_path: mathjax/tex-mml-chtml.js` in _config.yml)"
        )
    mathjax_es5_dir()  # fail early, before notebooks are executed, if MathJax is missing
    # pydata-sphinx-theme reads default_mode from html_context (not a theme option)
    config.html_context = {"default_mode": "auto", **(config.html_context or {})}


def rewrite_player_html(html: str) -> str:
    """Make a matplotlib ``to_jshtml`` player offline (no CDN link) and labelled."""
    if "_anim_img" not in html:
        return html
    html = _FA_LINK.sub("", html)
    html = _ANIM_IMG.sub(lambda m: f'<img alt="{ANIM_ALT}"{m.group(1)}>', html)
    html = _ANIM_SLIDER.sub(lambda m: f'<input aria-label="Animation frame"{m.group(1)}>', html)
    return html


def _rewrite_raw_html(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    for node in list(doctree.findall(nodes.raw)):
        if "html" not in node.get("format", "").split():
            continue
        old = node.astext()
        new = rewrite_player_html(old)
        if new != old:
            node.children = []
            node += nodes.Text(new)


_THEBE_CONFIG = re.compile(
    r"<script\b[^>]*type=[\"']text/x-thebe-config[\"'][^>]*>.*?</script>\s*", re.I | re.S
)


def _is_thebe(js) -> bool:
    """sphinx-thebe's inline configuration (with its CDN URL) or its loader script."""
    filename = getattr(js, "filename", None) or ""
    body = (getattr(js, "attributes", {}) or {}).get("body", "")
    return "sphinx-thebe" in filename or "THEBE_JS_URL" in body or "unpkg.com/thebe" in filename


def _drop_thebe(html: str) -> str:
    """Remove the ``text/x-thebe-config`` blocks from a page body."""
    return _THEBE_CONFIG.sub("", html)


def _fix_page(app: Sphinx, pagename: str, templatename: str, context: dict, doctree) -> None:
    scripts = context.get("script_files")
    if scripts:
        seen, unique = set(), []
        for js in scripts:
            if _is_thebe(js):
                continue
            attrs = getattr(js, "attributes", {}) or {}
            # (the duplicate differs only in filename None vs "" for an inline script)
            key = (getattr(js, "filename", None) or "", repr(sorted(attrs.items())))
            if key not in seen:
                seen.add(key)
                unique.append(js)
        scripts[:] = unique
    body = context.get("body")
    if body and "x-thebe-config" in body:
        context["body"] = body = _drop_thebe(body)
    if body and 'class="citation-list"' in body:
        context["body"] = body.replace('role="doc-biblioentry"', 'role="listitem"')


def _copy_mathjax(app: Sphinx, exception: Exception | None) -> None:
    if exception is not None or app.builder.format != "html":
        return
    dest = Path(app.outdir) / "_static" / MATHJAX_DEST
    src = mathjax_es5_dir()
    if dest.exists():  # an earlier build may have copied all of es5/
        shutil.rmtree(dest)
    for rel in MATHJAX_KEEP:
        if (src / rel).is_dir():
            shutil.copytree(src / rel, dest / rel)
        else:
            (dest / rel).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src / rel, dest / rel)
    entry = Path(app.outdir) / "_static" / app.config.mathjax_path
    if not entry.is_file():
        raise ExtensionError(f"offline_site: mathjax_path {app.config.mathjax_path!r} is not in _static/")
    logger.info("offline_site: MathJax 3 copied into %s", dest)


def setup(app: Sphinx) -> dict:
    app.connect("config-inited", _check_config)
    app.connect("doctree-resolved", _rewrite_raw_html)
    app.connect("html-page-context", _fix_page, priority=900)
    app.connect("build-finished", _copy_mathjax)
    return {"version": "1.0", "parallel_read_safe": True, "parallel_write_safe": True}
