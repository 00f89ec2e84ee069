"""Every page at a phone's width (390 px) and a laptop's (1280 px), in Chromium.

At both widths:

- the page body has no horizontal overflow (``scrollWidth`` of the document is the
  viewport's width): anything wider scrolls inside its own box, and no element of the
  article sticks out of the viewport unless it is inside such a box;
- every box that does scroll sideways shows a cue (a gradient shadow, from
  ``book/_static/layout.css``);
- animation players fit: image, slider and every button inside the viewport.

At 390 px, figures stay readable: no figure is shown smaller than its own width or
560 px, whichever is smaller (a wider figure scrolls in its output box instead of
shrinking until its labels cannot be read). At 1280 px, no table needs a horizontal
scroll (the conventions page's pitfalls table used to hide its last column).

Then the cheat sheet (``book/cheatsheet.html``) printed by Chromium fits on one page
of A4 and one of Letter.
"""

from __future__ import annotations

import re

import pytest
from sitekit import SITE_DIR, is_redirect, missing, page_params, record, require_site
from test_site_browser import IMAGES_JS, WAIT_MATHJAX_JS

WIDTHS = (390, 1280)
READABLE_PX = 560  # a figure is not shrunk below min(its own width, this)

LAYOUT_JS = """
(readable) => {
  const vw = document.documentElement.clientWidth;
  const doc = {scroll: document.documentElement.scrollWidth, body: document.body.scrollWidth, vw};
  const article = document.querySelector('article.bd-article') || document.querySelector('main')
                  || document.body;
  const scrolls = el => ['auto', 'scroll', 'hidden', 'clip'].includes(getComputedStyle(el).overflowX);
  // the nearest box that scrolls (or clips) sideways around el
  const boxOf = el => { for (let a = el.parentElement; a && a !== document.body; a = a.parentElement)
                          if (scrolls(a)) return a; return null; };
  // is el inside some scrolling box that itself lies within the viewport?
  const contained = el => { for (let a = el.parentElement; a && a !== document.body; a = a.parentElement) {
                              if (!scrolls(a)) continue;
                              const b = a.getBoundingClientRect();
                              if (b.right <= vw + 1 && b.left >= -1) return true; }
                            return false; };
  const name = el => el.tagName.toLowerCase() + (el.id ? '#' + el.id : '') +
                     (el.className && typeof el.className === 'string' ?
                      '.' + el.className.trim().split(/\\s+/).slice(0, 2).join('.') : '');
  const sticking = [];
  for (const el of article.querySelectorAll('*')) {
    if (el.closest('mjx-assistive-mml')) continue;  // MathJax's visually hidden MathML copy
    const r = el.getBoundingClientRect();
    if (!r.width || (r.right <= vw + 1 && r.left >= -1)) continue;
    if (contained(el)) continue;
    sticking.push(`${name(el)} spans ${Math.round(r.left)}..${Math.round(r.right)} px`);
    if (sticking.length > 8) break;
  }
  const boxes = [...article.querySelectorAll('*')].filter(el => {
    const cs = getComputedStyle(el);
    return ['auto', 'scroll'].includes(cs.overflowX) && el.scrollWidth > el.clientWidth + 1
           && cs.display !== 'none' && el.getBoundingClientRect().width > 0;
  });
  const noCue = boxes.filter(el => {
    for (let a = el; a && a !== article; a = a.parentElement)
      if (/gradient/.test(getComputedStyle(a).backgroundImage)) return false;
    return true;
  }).map(el => `${name(el)} (${el.scrollWidth} px in ${el.clientWidth} px)`);
  const tables = [...article.querySelectorAll('table')].map(t => {
    const box = boxOf(t) || t;
    return {name: name(t), scroll: box.scrollWidth, client: box.clientWidth};
  });
  const figures = [...article.querySelectorAll('.cell_output img, figure img')]
    .filter(i => !i.closest('.animation') && i.naturalWidth > 0)
    .map(i => ({src: (i.getAttribute('src') || '').slice(-40), natural: i.naturalWidth,
                shown: Math.round(i.getBoundingClientRect().width)}))
    .filter(f => f.shown + 1 < Math.min(f.natural, readable));
  const players = [...article.querySelectorAll('.animation')].flatMap((a, k) =>
    [...a.querySelectorAll('img, button, input[type=range]')].filter(el => {
      const r = el.getBoundingClientRect();
      return r.width && (r.right > vw + 1 || r.left < -1);
    }).map(el => `animation ${k}: ${name(el)} at ${Math.round(el.getBoundingClientRect().right)} px`));
  return {doc, sticking, boxes: boxes.length, noCue, tables, figures, players,
          animations: article.querySelectorAll('.animation').length};
}
"""


@pytest.mark.parametrize("width", WIDTHS, ids=lambda w: f"{w}px")
@pytest.mark.parametrize("rel", page_params())
def test_layout_at_width(page_run_at, rel, width):
    require_site(rel)
    if is_redirect(rel):
        pytest.skip("redirect page (meta refresh to the landing page)")
    run = page_run_at(width)
    page = run.page
    page.set_default_timeout(90_000)  # two cores shared with other builds
    run.goto(rel)  # waits for "load": stylesheets, scripts, images
    page.evaluate(WAIT_MATHJAX_JS)  # MathJax has typeset the page
    page.evaluate(IMAGES_JS)
    page.evaluate("document.fonts.ready.then(() => true)")
    m = page.evaluate(LAYOUT_JS, READABLE_PX)
    problems = []
    doc = m["doc"]
    if doc["scroll"] > doc["vw"] + 1:
        problems.append(f"the page is {doc['scroll']} px wide in a {doc['vw']} px viewport")
    if m["sticking"]:
        problems.append(f"outside the viewport, not in a scroll box: {m['sticking']}")
    if m["noCue"]:
        problems.append(f"scroll boxes without a visible cue: {m['noCue'][:5]}")
    if m["players"]:
        problems.append(f"animation controls outside the viewport: {m['players'][:5]}")
    if width == 390 and m["figures"]:
        shown = [f"{f['src']}: {f['shown']} px of {f['natural']} px" for f in m["figures"][:5]]
        problems.append(f"figures shrunk below min(own width, {READABLE_PX} px): {shown}")
    if width >= 1280:
        wide = [f"{t['name']} ({t['scroll']} px in {t['client']} px)" for t in m["tables"]
                if t["scroll"] > t["client"] + 1]
        if wide:
            problems.append(f"tables that scroll sideways at {width} px: {wide}")
    record(
        "layout",
        f"{rel}@{width}",
        {"width": width, "scroll_boxes": m["boxes"], "animations": m["animations"], "problems": problems},
    )
    assert not problems, f"{rel} at {width} px:\n  " + "\n  ".join(problems)


def pdf_pages(data: bytes) -> int:
    return len(re.findall(rb"/Type\s*/Page(?![s\w])", data))


@pytest.mark.parametrize("paper", ["A4", "Letter"])
def test_cheatsheet_prints_on_one_page(page_run, paper):
    rel = "book/cheatsheet.html"
    if not (SITE_DIR / rel).is_file():
        missing(f"no {rel} in {SITE_DIR}: run `make book` first")
    page_run.goto(rel)
    page = page_run.page
    page.set_default_timeout(90_000)
    page.evaluate(WAIT_MATHJAX_JS)
    page.evaluate("document.fonts.ready.then(() => true)")
    page.emulate_media(media="print")
    data = page.pdf(format=paper, print_background=False)
    n = pdf_pages(data)
    assert n == 1, f"{rel} printed on {paper}: expected 1 page, got {n}"
    rows = page.locator(".cheatsheet table tbody tr").count()
    assert rows >= 15, f"{rel}: expected the conversion table (>= 15 rows), got {rows} rows"


def animation_pages() -> list[str]:
    from test_site_browser import expects_animation

    found = [rel for rel in page_params() if isinstance(rel, str) and expects_animation(rel)]
    return found or [pytest.param(None, id="no-animation-page")]


@pytest.mark.parametrize("rel", animation_pages())
def test_animations_show_their_first_frame_without_javascript(browser, site_server, rel):
    """With JavaScript off, each animation player's image is frame 0, not an empty box."""
    require_site(rel)
    base, _ = site_server
    context = browser.new_context(java_script_enabled=False, viewport={"width": 390, "height": 900})
    try:
        page = context.new_page()
        page.set_default_timeout(90_000)
        page.goto(f"{base}/{rel}", wait_until="load")
        imgs = page.locator("div.animation img")
        n = imgs.count()
        assert n > 0, f"{rel}: no animation player in the page's HTML"
        shown = [imgs.nth(k).evaluate("i => i.complete && i.naturalWidth > 0") for k in range(n)]
        assert all(shown), f"{rel}: with JavaScript off, animation images shown: {shown}"
        # with scripting off, <noscript> content is parsed as elements
        note = page.locator("noscript p.anim-noscript, p.anim-noscript").count()
        assert note >= n, f"{rel}: expected a <noscript> note per animation ({n}), got {note}"
    finally:
        context.close()
