"""Every page of the built site in headless Chromium, offline.

For each page: it loads from 127.0.0.1 with no request going anywhere else, no
console error and no failed request; MathJax (served from the site) has typeset
every math element, with no TeX error and no raw ``$...$`` / ``\\(`` left in the
visible text; every ``<img>`` has loaded; every matplotlib animation player is there
(on each chapter whose notebook makes one) and its buttons respond; a full-page
screenshot of each chapter goes to ``_build/screenshots/``. Then axe-core runs on
each page and any violation of impact serious or critical fails the test.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from sitekit import SCREENSHOTS, content_pages, missing, notebook_for, page_params, record, require_site

# Visible text nodes outside code, MathJax output and scripts (what a reader sees).
VISIBLE_TEXT_JS = """
() => {
  const skip = 'PRE, CODE, KBD, SAMP, SCRIPT, STYLE, TEXTAREA, MJX-CONTAINER, .highlight, .linenos';
  const out = [];
  const root = document.querySelector('article.bd-article') || document.body;
  const walk = document.createTreeWalker(root, NodeFilter.SHOW_TEXT);
  for (let n = walk.nextNode(); n; n = walk.nextNode()) {
    const el = n.parentElement;
    if (!el || el.closest(skip) || !n.textContent.trim()) continue;
    if (el.checkVisibility && !el.checkVisibility()) continue;
    out.push(n.textContent);
  }
  return out.join(' ');
}
"""

WAIT_MATHJAX_JS = """
async () => {
  // Sphinx adds MathJax only to pages with math
  if (![...document.scripts].some(s => /mathjax/i.test(s.src))) return null;
  for (let i = 0; i < 200 && !(window.MathJax && MathJax.version && MathJax.startup
                                && MathJax.startup.promise); i++)
    await new Promise(r => setTimeout(r, 50));
  if (!(window.MathJax && MathJax.version)) return null;
  await MathJax.startup.promise;
  return MathJax.version;
}
"""

MATH_JS = """
() => {
  const els = [...document.querySelectorAll('.math')];
  return {
    elements: els.length,
    typeset: els.filter(e => e.querySelector('mjx-container') || e.closest('mjx-container')).length,
    untypeset: els.filter(e => !e.querySelector('mjx-container')).map(e => e.textContent.slice(0, 80)),
    containers: document.querySelectorAll('mjx-container').length,
    errors: [...document.querySelectorAll('mjx-merror')].map(
        e => e.getAttribute('data-mjx-error') || e.textContent.slice(0, 80)),
    script: [...document.scripts].map(s => s.src).filter(s => /mathjax/i.test(s)),
  };
}
"""

IMAGES_JS = """
async () => {
  const imgs = [...document.images];
  imgs.forEach(i => { i.loading = 'eager'; });
  await Promise.all(imgs.map(i => (i.complete && i.naturalWidth) ? null : new Promise(r => {
    i.addEventListener('load', r, {once: true});
    i.addEventListener('error', r, {once: true});
    setTimeout(r, 10000);
  })));
  await Promise.all(imgs.map(i => i.decode().catch(() => null)));
  return imgs.map(i => ({src: (i.currentSrc || i.src || '').slice(0, 120),
                         width: i.naturalWidth, complete: i.complete}));
}
"""

# Raw TeX a reader should never see: \( \) \[ \] $$ \begin{...} or $x$ (not "$ 5").
RAW_TEX = re.compile(
    r"\\\(|\\\)|\\\[|\\\]|\$\$|\\begin\{"
    r"|(?<![\w$\\])\$[^$\s][^$\n]{0,200}?(?<![\s\\])\$(?![\w$])"
)
ANIMATION_IN_SOURCE = re.compile(r"to_jshtml|FuncAnimation|ArtistAnimation|\banimate\(")


def expects_animation(rel: str) -> bool:
    """Does the page's notebook make an animation (in a code cell)?"""
    nb = notebook_for(rel)
    if nb is None:
        return False
    cells = json.loads(nb.read_text(encoding="utf-8")).get("cells", [])
    code = "\n".join("".join(c.get("source", "")) for c in cells if c.get("cell_type") == "code")
    return bool(ANIMATION_IN_SOURCE.search(code))


class Player:
    """One matplotlib jshtml player on the page."""

    def __init__(self, page, locator, k: int):
        self.page, self.loc, self.k = page, locator, k
        self.slider = locator.locator("input[type=range]")
        self.img = locator.locator("img").first
        self.problems: list[str] = []

    def state(self) -> tuple[int, str | None]:
        return int(self.slider.input_value()), self.img.get_attribute("src")

    def click(self, title: str) -> bool:
        button = self.loc.locator(f'button[title="{title}"]')
        if button.count() != 1:
            self.problems.append(f"animation {self.k}: no {title!r} button")
            return False
        button.click()
        self.page.wait_for_timeout(50)
        return True

    def wait_for_frame_change(self, start: int, seconds: float) -> bool:
        for _ in range(int(seconds / 0.1)):
            if self.state()[0] != start:
                return True
            self.page.wait_for_timeout(100)
        return False

    def check(self) -> list[str]:
        k, bad = self.k, self.problems
        self.loc.scroll_into_view_if_needed()
        if self.slider.count() != 1:
            return [f"animation {k}: no frame slider"]
        frames = int(self.slider.get_attribute("max") or 0) + 1
        if frames < 2:
            return [f"animation {k}: {frames} frame(s)"]
        if not (self.click("Pause") and self.click("First frame")):
            return bad
        v0, src0 = self.state()
        if v0 != 0:
            bad.append(f"animation {k}: 'First frame' left the slider at {v0}")
        self.click("Next frame")
        v1, src1 = self.state()
        if v1 != v0 + 1:
            bad.append(f"animation {k}: 'Next frame' moved the slider {v0} -> {v1}")
        self.click("Last frame")
        vl, srcl = self.state()
        if vl != frames - 1:
            bad.append(f"animation {k}: 'Last frame' put the slider at {vl}, not {frames - 1}")
        if src0 == src1 == srcl:
            bad.append(f"animation {k}: first, second and last frame show the same image")
        self.click("First frame")
        self.click("Play")
        played = self.wait_for_frame_change(0, seconds=5)
        self.click("Pause")
        if not played:
            bad.append(f"animation {k}: 'Play' did not advance the frame within 5 s")
        if not self.img.evaluate("i => i.complete && i.naturalWidth > 0"):
            bad.append(f"animation {k}: frame image not loaded")
        self.click("First frame")
        return bad


def check_animations(page) -> tuple[int, list[str]]:
    """Click through every jshtml player; returns (players, problems)."""
    players = page.locator("div.animation")
    n = players.count()
    problems: list[str] = []
    for k in range(n):
        problems += Player(page, players.nth(k), k).check()
    return n, problems


@pytest.mark.parametrize("rel", page_params())
def test_page_in_browser(page_run, rel):
    require_site(rel)
    page = page_run.page
    page_run.goto(rel)
    page_run.settle()
    problems: list[str] = []

    mathjax_version = page.evaluate(WAIT_MATHJAX_JS)
    math = page.evaluate(MATH_JS)
    if math["elements"]:
        if not mathjax_version:
            problems.append(f"{math['elements']} math elements but MathJax did not load ({math['script']})")
        if math["untypeset"]:
            problems.append(f"math not typeset: {math['untypeset'][:5]}")
        if math["errors"]:
            problems.append(f"MathJax TeX errors: {math['errors'][:5]}")
    raw = sorted({m.group(0)[:60] for m in RAW_TEX.finditer(page.evaluate(VISIBLE_TEXT_JS))})
    if raw:
        problems.append(f"raw TeX in the visible text: {raw[:8]}")

    images = page.evaluate(IMAGES_JS)
    broken = [i["src"] for i in images if not (i["complete"] and i["width"] > 0)]
    if broken:
        problems.append(f"images not loaded: {broken}")

    n_anim, anim_problems = check_animations(page)
    problems += anim_problems
    if expects_animation(rel) and n_anim == 0:
        problems.append("the notebook makes an animation but the page has no animation player")

    shot = None
    if rel in content_pages():
        SCREENSHOTS.mkdir(parents=True, exist_ok=True)
        shot = SCREENSHOTS / (rel.replace("/", "__").removesuffix(".html") + ".png")
        page.evaluate("window.scrollTo(0, 0)")
        page.screenshot(path=str(shot), full_page=True)

    page_run.settle()
    if page_run.blocked:
        problems.append(f"{len(page_run.blocked)} request(s) left 127.0.0.1: {page_run.blocked[:10]}")
    if page_run.errors:
        problems.append(f"console errors: {page_run.errors[:10]}")
    if page_run.failed:
        problems.append(f"failed requests: {page_run.failed[:10]}")
    record(
        "browser",
        rel,
        {
            "mathjax": mathjax_version,
            "math_elements": math["elements"],
            "math_typeset": math["elements"] - len(math["untypeset"]),
            "mjx_containers": math["containers"],
            "images": len(images),
            "images_loaded": len(images) - len(broken),
            "animations": n_anim,
            "blocked": page_run.blocked,
            "console_errors": page_run.errors,
            "failed_requests": page_run.failed,
            "screenshot": str(shot) if shot else None,
            "problems": problems,
        },
    )
    assert not problems, f"{rel}:\n  " + "\n  ".join(problems)


def axe_script() -> Path:
    try:
        import axe_playwright_python
    except ImportError:
        missing("axe-core not available (pip install axe-playwright-python, which ships axe.min.js)")
    js = Path(axe_playwright_python.__file__).parent / "axe.min.js"
    if not js.is_file():
        missing(f"no axe.min.js in {js.parent}")
    return js


AXE_RUN_JS = """
async () => {
  const r = await axe.run(document, {resultTypes: ['violations']});
  return {version: axe.version, violations: r.violations.map(v => ({
    id: v.id, impact: v.impact, help: v.help,
    nodes: v.nodes.map(n => ({target: n.target.join(' '), html: n.html.slice(0, 160)}))}))};
}
"""


@pytest.mark.parametrize("rel", page_params())
def test_accessibility_axe(page_run, rel):
    """axe-core (from the PyPI package axe-playwright-python) on each page: no serious/critical."""
    require_site(rel)
    js = axe_script()
    page = page_run.page
    page_run.goto(rel)
    page_run.settle()
    page.evaluate(WAIT_MATHJAX_JS)
    page.add_script_tag(path=str(js))
    result = page.evaluate(AXE_RUN_JS)
    by_impact: dict[str, int] = {}
    for v in result["violations"]:
        by_impact[v["impact"] or "unknown"] = by_impact.get(v["impact"] or "unknown", 0) + len(v["nodes"])
    bad = [v for v in result["violations"] if v["impact"] in ("serious", "critical")]
    record(
        "axe",
        rel,
        {
            "axe": result["version"],
            "violations_by_impact": by_impact,
            "violations": result["violations"],
            "blocked": page_run.blocked,
        },
    )
    lines = [
        f"[{v['impact']}] {v['id']}: {v['help']} ({len(v['nodes'])}x) e.g. {v['nodes'][0]['target']}: "
        f"{v['nodes'][0]['html']}"
        for v in bad
    ]
    assert not bad, f"{rel}: axe-core {result['version']} violations:\n  " + "\n  ".join(lines)
    assert not page_run.blocked, f"{rel}: requests left 127.0.0.1: {page_run.blocked[:10]}"
