"""Checks of the built HTML, page by page, without a browser (fast, run first).

- no asset is loaded from outside the site (scripts, stylesheets, icons, preloads,
  images, frames, media, CSS ``url()``/``@import``); links in prose (``<a href>``) to
  references are fine;
- every internal link and asset resolves to a file of the build, and every
  ``#fragment`` to an ``id`` on the target page (an offline stand-in for linkcheck);
- accessibility basics: ``<html lang>``, a non-empty ``<title>``, one ``<h1>`` in
  the article and no skipped heading levels, every ``<img>`` with a non-empty ``alt``
  that is not just its file name.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

import pytest
from sitekit import SITE_DIR, is_external, is_local_ref, is_redirect, page_params, require_site, resolve

bs4 = pytest.importorskip("bs4")

# <link rel=...> values that only name a related document; every other rel (stylesheet,
# icon, preload, modulepreload, prefetch, preconnect, dns-prefetch, manifest) fetches.
NAV_RELS = {"index", "search", "next", "prev", "canonical", "alternate", "author", "license", "help", "top"}
# element -> attributes that make the browser fetch something
FETCHING = {
    "script": ("src",),
    "img": ("src", "srcset"),
    "source": ("src", "srcset"),
    "iframe": ("src",),
    "frame": ("src",),
    "video": ("src", "poster"),
    "audio": ("src",),
    "track": ("src",),
    "embed": ("src",),
    "object": ("data",),
    "input": ("src",),
}
CSS_URL = re.compile(r"""url\(\s*['"]?([^'")\s]+)|@import\s+['"]([^'"]+)""", re.I)


@cache
def soup(path: Path):
    return bs4.BeautifulSoup(path.read_text(encoding="utf-8"), "html.parser")


@cache
def ids(path: Path) -> frozenset[str]:
    s = soup(path)
    named = [t["name"] for t in s.find_all("a", attrs={"name": True})]
    return frozenset([t["id"] for t in s.find_all(id=True)] + named)


def srcset_urls(value: str) -> list[str]:
    return [part.strip().split()[0] for part in value.split(",") if part.strip()]


def fetched_urls(s) -> list[tuple[str, str]]:
    """(what, url) for everything the page makes the browser fetch."""
    out = []
    for link in s.find_all("link", href=True):
        rels = {r.lower() for r in (link.get("rel") or [])}
        if not rels or rels - NAV_RELS:
            out.append((f"<link rel={' '.join(sorted(rels))}>", link["href"]))
    for tag, attrs in FETCHING.items():
        for el in s.find_all(tag):
            for attr in attrs:
                if el.get(attr):
                    urls = srcset_urls(el[attr]) if attr == "srcset" else [el[attr]]
                    out += [(f"<{tag} {attr}>", u) for u in urls]
    for el in s.find_all(style=True):
        out += [("style=", a or b) for a, b in CSS_URL.findall(el["style"])]
    for el in s.find_all("style"):
        out += [("<style>", a or b) for a, b in CSS_URL.findall(el.get_text())]
    return out


@pytest.mark.parametrize("rel", page_params())
def test_no_external_assets(rel):
    path = require_site(rel)
    bad = [f"{what} {url}" for what, url in fetched_urls(soup(path)) if is_external(url)]
    assert not bad, f"{rel} loads assets from outside the site:\n  " + "\n  ".join(bad)


def test_no_external_urls_in_css():
    require_site("")
    bad = []
    for css in sorted(SITE_DIR.glob("_static/**/*.css")):
        for a, b in CSS_URL.findall(css.read_text(encoding="utf-8", errors="replace")):
            if is_external(a or b):
                bad.append(f"{css.relative_to(SITE_DIR)}: {a or b}")
    assert not bad, "stylesheets fetch from outside the site:\n  " + "\n  ".join(bad)


@pytest.mark.parametrize("rel", page_params())
def test_internal_links_and_anchors(rel):
    """Every relative href/src resolves to a file of the build and every #id exists there."""
    page = require_site(rel)
    s = soup(page)
    refs = [("a", a["href"]) for a in s.find_all("a", href=True)]
    refs += [(what, url) for what, url in fetched_urls(s)]
    problems = []
    for what, url in refs:
        if not is_local_ref(url) or url.startswith("#") and len(url) == 1:
            continue
        target, fragment = resolve(page, url)
        if not target.is_file():
            shown = target.relative_to(SITE_DIR) if SITE_DIR in target.parents else target
            problems.append(f"{what} {url}: no file {shown}")
        elif fragment and target.suffix == ".html" and fragment not in ids(target):
            problems.append(f"{what} {url}: no id {fragment!r} in {target.relative_to(SITE_DIR)}")
    assert not problems, f"{rel}: broken internal links:\n  " + "\n  ".join(sorted(set(problems)))


def article(s):
    return s.find("article", class_="bd-article") or s.find("main") or s.body


@pytest.mark.parametrize("rel", page_params())
def test_title_lang_and_headings(rel):
    page = require_site(rel)
    if is_redirect(rel):
        pytest.skip("redirect page (meta refresh to the landing page)")
    s = soup(page)
    assert s.html.get("lang"), f"{rel}: <html> has no lang"
    assert s.title and s.title.get_text(strip=True), f"{rel}: empty <title>"
    body = article(s)
    heads = [(int(h.name[1]), h.get_text(" ", strip=True)) for h in body.find_all(re.compile(r"^h[1-6]$"))]
    assert heads, f"{rel}: no headings in the article"
    h1 = [t for lvl, t in heads if lvl == 1]
    assert len(h1) == 1, f"{rel}: {len(h1)} <h1> in the article (want one): {h1}"
    assert heads[0][0] == 1, f"{rel}: the article starts with <h{heads[0][0]}> {heads[0][1]!r}, not <h1>"
    assert all(h.strip(" #¶") for _, h in heads), f"{rel}: an empty heading"
    pairs = zip(heads, heads[1:], strict=False)
    skips = [f"<h{a}> {ta!r} -> <h{b}> {tb!r}" for (a, ta), (b, tb) in pairs if b > a + 1]
    assert not skips, f"{rel}: skipped heading levels:\n  " + "\n  ".join(skips)


@pytest.mark.parametrize("rel", page_params())
def test_images_have_alt_text(rel):
    page = require_site(rel)
    bad = []
    for img in soup(page).find_all("img"):
        alt = (img.get("alt") or "").strip()
        src = img.get("src", "")
        name = Path(src.split("?")[0]).name
        if not alt:
            bad.append(f"no alt: <img src={src[:80]!r}>")
        elif alt == src or Path(alt).name == name or re.fullmatch(r"[\w./-]+\.(png|jpe?g|svg|gif|webp)", alt):
            bad.append(f"alt is a file name, not a description: {alt!r}")
    assert not bad, f"{rel}: images without a text alternative:\n  " + "\n  ".join(bad)
