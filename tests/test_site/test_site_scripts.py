"""No third-party script on any page: no ``http(s)://`` URL in any ``<script>``.

A ``<script>``'s ``src`` and every other attribute, and its inline body (configuration
blocks such as sphinx-thebe's ``THEBE_JS_URL`` or a ``text/x-thebe-config`` Binder
repository included, whatever their ``type``), must not name an ``http://`` or
``https://`` URL (or a protocol-relative ``//host/``): such a URL is code the page
would fetch, or could be made to fetch, from elsewhere. Plain links that the reader
clicks (``<a href>``) are not scripts and are fine. Checked on every page of the site
and of the term site.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from sitekit import ROOT, SITE_DIR, missing, page_params, pages, require_site

bs4 = pytest.importorskip("bs4")

URL = re.compile(r"(?:https?:)?//[A-Za-z0-9.-]+\.[A-Za-z]{2,}", re.I)
TERM_DIR = ROOT / "_build" / "term" / "html"


def script_urls(html: str) -> list[str]:
    """Every http(s) or protocol-relative URL in a <script> attribute or body."""
    found = []
    for s in bs4.BeautifulSoup(html, "html.parser").find_all("script"):
        for attr, value in s.attrs.items():
            for v in value if isinstance(value, list) else [value]:
                found += [f"<script {attr}>: {m.group(0)}" for m in URL.finditer(str(v))]
        body = s.string or s.get_text() or ""
        for m in URL.finditer(body):
            found.append(f"<script> body: ...{body[max(0, m.start() - 40) : m.end() + 20]!r}")
    return found


def test_detector_finds_script_urls():
    html = """<html><head>
      <script src="https://cdn.example.org/a.js"></script>
      <script>const THEBE_JS_URL = "https://unpkg.com/thebe@0.8.2/lib/index.js"</script>
      <script type="text/x-thebe-config">{ binderOptions: { repo: "x/y" }, url: "//mybinder.org" }</script>
      <script data-x="http://example.org/cfg.json"></script>
    </head><body><a href="https://example.org/paper">a reference</a>
      <script>var n = 3 / 2; // a comment, no URL</script></body></html>"""
    found = script_urls(html)
    assert len(found) == 4, f"script_urls: expected 4 URLs, got {len(found)}: {found}"


@pytest.mark.parametrize("rel", page_params())
def test_no_url_in_any_script(rel):
    path = require_site(rel)
    found = script_urls(path.read_text(encoding="utf-8"))
    assert not found, f"{rel}: third-party URLs in <script>:\n  " + "\n  ".join(found[:10])


def term_pages() -> list[Path]:
    return sorted(TERM_DIR.rglob("*.html")) if TERM_DIR.is_dir() else []


def test_no_url_in_any_script_of_the_term_site():
    found = term_pages()
    if not found:
        missing(f"no term site at {TERM_DIR}: run `make book-term` first (make test does)")
    bad = []
    for path in found:
        if path.relative_to(TERM_DIR).parts[0] in ("_static",):
            continue
        bad += [f"{path.relative_to(TERM_DIR)}: {u}" for u in script_urls(path.read_text(encoding="utf-8"))]
    assert not bad, "term site: third-party URLs in <script>:\n  " + "\n  ".join(bad[:10])


def test_every_page_was_checked():
    assert pages() or not SITE_DIR.is_dir(), f"{SITE_DIR}: no pages found"
