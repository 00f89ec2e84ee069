"""Fixtures of the browser tests: the built site on 127.0.0.1, and Debian's Chromium.

The site is served by a thread running ``http.server`` on 127.0.0.1 (a free port).
Chromium is the system one (``/usr/bin/chromium``, Debian package ``chromium``;
``$CHROMIUM`` overrides), driven by Playwright: no browser is ever downloaded.
Every request that is not to that server is aborted and counted, and Chromium is
started with its background networking off, so the tests run on a machine with no
internet and would notice any asset the site tried to fetch from elsewhere.

Each browser test writes what it measured to ``_build/site-checks/*.json``; the
terminal summary adds those numbers up (pages, images, requests blocked, console
errors, axe-core violations by impact). The folder is named ``test_site`` so that
pytest loads this conftest at startup (it loads ``test*/conftest.py`` under the first
test path, ``tests``), on the xdist controller too, which prints that summary.
"""

from __future__ import annotations

import functools
import http.server
import json
import threading
import time
from collections import Counter
from pathlib import Path

import pytest
from sitekit import CHECKS, SITE_DIR, chromium_path, missing

_T0 = pytest.StashKey[float]()

CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",  # runs as root in CI
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-default-apps",
    "--disable-extensions",
    # nothing but the local server resolves, whatever a page (or Chromium) asks for
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
]
VIEWPORT = {"width": 1280, "height": 900}


class _QuietHandler(http.server.SimpleHTTPRequestHandler):
    not_found: list[str]

    def log_message(self, format, *args):  # noqa: A002 - http.server's signature
        pass

    def send_error(self, code, message=None, explain=None):
        if code == 404:
            self.not_found.append(self.path)
        super().send_error(code, message, explain)


@pytest.fixture(scope="session")
def site_server():
    """(base URL, list of paths that got a 404) for the built site on 127.0.0.1."""
    if not SITE_DIR.is_dir():
        missing(f"no built site at {SITE_DIR}: run `make book` first (make test does)")
    not_found: list[str] = []
    handler = type("Handler", (_QuietHandler,), {"not_found": not_found})
    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(handler, directory=str(SITE_DIR))
    )
    thread = threading.Thread(target=server.serve_forever, name="site-server", daemon=True)
    thread.start()
    host, port = server.server_address[:2]
    try:
        yield f"http://{host}:{port}", not_found
    finally:
        server.shutdown()
        server.server_close()


@pytest.fixture(scope="session")
def browser():
    exe = chromium_path()
    if exe is None:
        missing("Chromium not found (apt-get install chromium; or set $CHROMIUM)")
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        missing("Playwright is not installed (pip install -r requirements.txt)")
    with sync_playwright() as p:
        # Playwright gives the browser a new, empty profile (user data dir) of its own.
        b = p.chromium.launch(executable_path=exe, headless=True, args=CHROMIUM_FLAGS)
        try:
            yield b
        finally:
            b.close()


class PageRun:
    """A page in a fresh browser context that records console errors and blocked requests."""

    def __init__(self, browser, base: str, viewport: dict | None = None):
        from urllib.parse import urlsplit

        self.base = base
        self.host = urlsplit(base).netloc
        self.blocked: list[str] = []
        self.errors: list[str] = []
        self.failed: list[str] = []
        self.context = browser.new_context(viewport=viewport or VIEWPORT, service_workers="block")
        self.context.route("**/*", self._route)
        self.page = self.context.new_page()
        # generous: the two cores are shared with notebook and TeX builds
        self.page.set_default_timeout(90_000)
        self.page.on("console", self._console)
        self.page.on("pageerror", lambda exc: self.errors.append(f"uncaught: {exc}"))
        self.page.on("requestfailed", self._failed)
        self.page.on("response", self._response)
        self.pending: dict[object, str] = {}  # requests in flight (for settle)
        self.page.on("request", lambda r: self.pending.__setitem__(r, r.url))
        self.page.on("requestfinished", lambda r: self.pending.pop(r, None))
        self.page.on("requestfailed", lambda r: self.pending.pop(r, None))

    def _route(self, route):
        from urllib.parse import urlsplit

        url = route.request.url
        parts = urlsplit(url)
        if parts.scheme in ("http", "https") and parts.netloc == self.host:
            route.continue_()
        else:
            self.blocked.append(url)
            route.abort("blockedbyclient")

    def _console(self, msg):
        if msg.type == "error":
            loc = msg.location or {}
            self.errors.append(f"{msg.text} ({loc.get('url', '')}:{loc.get('lineNumber', '')})")

    def _failed(self, request):
        if request.url not in self.blocked:
            self.failed.append(f"{request.url}: {request.failure}")

    def _response(self, response):
        if response.status >= 400:
            self.failed.append(f"{response.url}: HTTP {response.status}")

    def goto(self, rel: str):
        resp = self.page.goto(f"{self.base}/{rel}", wait_until="load")
        assert resp is not None and resp.ok, f"{rel}: HTTP {resp.status if resp else 'no response'}"
        return resp

    def settle(self, quiet_ms: int = 500, timeout_s: float = 90.0):
        """Wait until no request has been in flight for ``quiet_ms`` (Playwright's "networkidle",
        with our own count), failing with the URLs still pending after ``timeout_s``."""
        import time

        deadline = time.monotonic() + timeout_s
        quiet_since = None
        while time.monotonic() < deadline:
            now = time.monotonic()
            if self.pending:
                quiet_since = None
            elif quiet_since is None:
                quiet_since = now
            elif (now - quiet_since) * 1000 >= quiet_ms:
                return
            self.page.wait_for_timeout(50)
        raise AssertionError(
            f"requests still in flight after {timeout_s:.0f} s: {sorted(self.pending.values())[:10]}"
        )

    def close(self):
        self.context.close()


@pytest.fixture
def page_run(browser, site_server):
    base, _ = site_server
    run = PageRun(browser, base)
    try:
        yield run
    finally:
        run.close()


@pytest.fixture
def page_run_at(browser, site_server):
    """A factory: ``page_run_at(width, height=900)`` -> a PageRun with that viewport."""
    base, _ = site_server
    runs: list[PageRun] = []

    def make(width: int, height: int = 900) -> PageRun:
        run = PageRun(browser, base, {"width": width, "height": height})
        runs.append(run)
        return run

    try:
        yield make
    finally:
        for run in runs:
            run.close()


def pytest_configure(config):
    # (historic hook: also called for this conftest, which is not an initial one)
    config.stash[_T0] = time.time()


def pytest_terminal_summary(terminalreporter, exitstatus, config):
    if hasattr(config, "workerinput") or not CHECKS.is_dir():
        return
    t0 = config.stash.get(_T0, 0.0)
    # only this run's measurements (older files are from earlier runs; not deleted,
    # since another run may be going on at the same time)
    runs = [
        json.loads(f.read_text(encoding="utf-8"))
        for f in sorted(CHECKS.glob("*.json"))
        if f.stat().st_mtime >= t0 - 1
    ]
    if not runs:
        return
    browse = [r for r in runs if r["kind"] == "browser"]
    axe = [r for r in runs if r["kind"] == "axe"]
    impacts: Counter = Counter()
    for r in axe:
        impacts.update(r.get("violations_by_impact", {}))
    blocked = sum(len(r.get("blocked", [])) for r in runs)
    errors = sum(len(r.get("console_errors", [])) for r in runs)
    tr = terminalreporter
    tr.section("site in a browser")
    tr.write_line(
        f"pages opened: {len(browse)} (axe-checked: {len(axe)}); "
        f"images loaded: {sum(r.get('images_loaded', 0) for r in browse)}"
        f"/{sum(r.get('images', 0) for r in browse)}; "
        f"math elements typeset: {sum(r.get('math_typeset', 0) for r in browse)}"
        f"/{sum(r.get('math_elements', 0) for r in browse)}; "
        f"animations clicked: {sum(r.get('animations', 0) for r in browse)}"
    )
    tr.write_line(
        f"requests blocked (left 127.0.0.1): {blocked}; console errors: {errors}; "
        "axe violations by impact: "
        + (", ".join(f"{k}={impacts.get(k, 0)}" for k in ("critical", "serious", "moderate", "minor")))
    )
    layout = [r for r in runs if r["kind"] == "layout"]
    if layout:
        widths = Counter(r["width"] for r in layout)
        tr.write_line(
            "layout: pages checked "
            + ", ".join(f"at {w} px: {n}" for w, n in sorted(widths.items()))
            + f"; scroll boxes with overflow: {sum(r.get('scroll_boxes', 0) for r in layout)}"
            + f"; problems: {sum(len(r.get('problems', [])) for r in layout)}"
        )
    shots = [r["screenshot"] for r in browse if r.get("screenshot")]
    if shots:
        tr.write_line(f"screenshots: {len(shots)} in {Path(shots[0]).parent}")
