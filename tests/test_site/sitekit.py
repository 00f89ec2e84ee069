"""Shared helpers for the site tests: where the built site is, its pages, and skips.

The site tests check the built HTML (``_build/html``, or ``$SITE_DIR``), so they run
after a book build: ``make test`` builds the book first. Where something they need
is missing (the build, Chromium, Playwright, axe-core), they skip with the reason,
except under ``CI=true``, where a missing piece is a failure.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

ROOT = Path(__file__).resolve().parents[2]
SITE_DIR = Path(os.environ.get("SITE_DIR", ROOT / "_build" / "html")).resolve()
# Build artefacts of the browser tests, beside the site: _build/screenshots, _build/site-checks
ARTEFACTS = SITE_DIR.parent
SCREENSHOTS = ARTEFACTS / "screenshots"
CHECKS = ARTEFACTS / "site-checks"

IN_CI = os.environ.get("CI", "").lower() == "true"

# Folders of the build that hold assets, not pages.
_NOT_PAGES = {"_static", "_sources", "_images", "_downloads"}
# Pages Sphinx generates itself (no chapter content); they are still opened and checked.
GENERATED = {"genindex.html", "search.html", "py-modindex.html"}


def missing(reason: str):
    """Skip (on a developer's machine) or fail (under CI=true) for a missing prerequisite."""
    if IN_CI:
        pytest.fail(f"{reason} (CI=true: the site tests must run)", pytrace=False)
    pytest.skip(reason)


def pages() -> list[str]:
    """Every HTML page of the built site, as a path relative to SITE_DIR (posix)."""
    if not SITE_DIR.is_dir():
        return []
    out = []
    for p in SITE_DIR.rglob("*.html"):
        rel = p.relative_to(SITE_DIR)
        if rel.parts[0] in _NOT_PAGES:
            continue
        out.append(rel.as_posix())
    return sorted(out)


def is_redirect(rel: str) -> bool:
    """Jupyter Book's root index.html is a bare ``<meta http-equiv=Refresh>`` to the landing page."""
    text = (SITE_DIR / rel).read_text(encoding="utf-8", errors="replace")
    return "<body" not in text.lower() and 'http-equiv="refresh"' in text.lower()


def content_pages() -> list[str]:
    """Pages with a chapter or prose page in them (not Sphinx's indexes, not the redirect)."""
    return [p for p in pages() if p not in GENERATED and not is_redirect(p)]


def page_params(select=pages):
    """pytest params, one per page; a single skipping/failing param when no site is built."""
    found = select()
    if found:
        return found
    return [pytest.param(None, id="no-site")]


def require_site(rel: str | None) -> Path:
    if rel is None or not SITE_DIR.is_dir():
        missing(f"no built site at {SITE_DIR}: run `make book` first (make test does)")
    return SITE_DIR / rel


def chromium_path() -> str | None:
    """Debian's Chromium (``$CHROMIUM`` overrides, and is then the only candidate)."""
    default = [shutil.which("chromium"), "/usr/bin/chromium"]
    cands = [os.environ["CHROMIUM"]] if os.environ.get("CHROMIUM") else default
    for cand in cands:
        if cand and Path(cand).is_file() and os.access(cand, os.X_OK):
            return cand
    return None


def is_external(url: str) -> bool:
    """True for a URL that leaves the site: a scheme with a network location, or ``//host``."""
    url = url.strip()
    if url.startswith("//"):
        return True
    parts = urlsplit(url)
    return bool(parts.scheme) and parts.scheme.lower() not in ("data", "blob", "file") and bool(parts.netloc)


def is_local_ref(url: str) -> bool:
    """A relative or site-absolute reference (no scheme such as http:, mailto:, data:)."""
    url = url.strip()
    if not url or url.startswith("//"):
        return False
    return not urlsplit(url).scheme


def resolve(page: Path, url: str) -> tuple[Path, str]:
    """The file a local reference on ``page`` points at, and its #fragment (unquoted)."""
    parts = urlsplit(url)
    if parts.path.startswith("/"):
        target = SITE_DIR / unquote(parts.path.lstrip("/"))
    elif parts.path:
        target = page.parent / unquote(parts.path)
    else:
        target = page
    target = Path(os.path.normpath(target))
    if target.is_dir():
        target = target / "index.html"
    return target, unquote(parts.fragment)


def notebook_for(rel: str) -> Path | None:
    """The source notebook of a built page (``notebooks/x.html`` -> ``notebooks/x.ipynb``)."""
    src = ROOT / Path(rel).with_suffix(".ipynb")
    return src if src.is_file() else None


def record(kind: str, rel: str, data: dict) -> None:
    """Save one test's measurements for the terminal summary (and for people)."""
    CHECKS.mkdir(parents=True, exist_ok=True)
    name = f"{kind}--{rel.replace('/', '__')}.json"
    (CHECKS / name).write_text(json.dumps({"kind": kind, "page": rel, **data}, indent=1), encoding="utf-8")
