"""The site machinery itself, without a build: the checkers catch what they must, and
tools/offline_site.py makes a real matplotlib animation player offline and labelled."""

from __future__ import annotations

import sys

import pytest
from sitekit import ROOT, is_external, is_local_ref
from test_site_static import fetched_urls

sys.path.insert(0, str(ROOT / "tools"))
import offline_site  # noqa: E402  (tools/ is not a package)


@pytest.mark.parametrize(
    ("url", "external"),
    [
        ("https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js", True),
        ("http://example.org/a.css", True),
        ("//fonts.googleapis.com/css?family=Lato", True),
        ("../_static/mathjax/tex-mml-chtml.js", False),
        ("/_static/x.js", False),
        ("data:image/png;base64,AAAA", False),
        ("#section", False),
    ],
)
def test_is_external(url, external):
    assert is_external(url) is external


def test_is_local_ref():
    assert is_local_ref("../book/references.html#id3")
    assert is_local_ref("#top")
    assert not is_local_ref("mailto:someone@example.org")
    assert not is_local_ref("https://github.com/")
    assert not is_local_ref("//cdn.example.org/x.js")


def test_fetched_urls_sees_every_kind_of_asset():
    bs4 = pytest.importorskip("bs4")
    html = """<html><head>
      <link rel="stylesheet" href="https://cdn.example.org/a.css">
      <link rel="preload" as="font" href="//cdn.example.org/f.woff2">
      <link rel="icon" href="https://cdn.example.org/favicon.ico">
      <link rel="next" href="next.html"><link rel="canonical" href="https://example.org/p.html">
      <script src="https://cdn.example.org/m.js"></script>
      <style>@import "https://cdn.example.org/b.css"; p { background: url(//cdn.example.org/bg.png) }</style>
    </head><body>
      <img src="https://cdn.example.org/i.png" alt="x" srcset="a.png 1x, https://cdn.example.org/i2.png 2x">
      <iframe src="https://www.youtube.com/embed/x"></iframe>
      <a href="https://example.org/reference">a reference in prose is fine</a>
    </body></html>"""
    found = [u for _, u in fetched_urls(bs4.BeautifulSoup(html, "html.parser")) if is_external(u)]
    assert sorted(found) == sorted(
        [
            "https://cdn.example.org/a.css",
            "//cdn.example.org/f.woff2",
            "https://cdn.example.org/favicon.ico",
            "https://cdn.example.org/m.js",
            "https://cdn.example.org/b.css",
            "//cdn.example.org/bg.png",
            "https://cdn.example.org/i.png",
            "https://cdn.example.org/i2.png",
            "https://www.youtube.com/embed/x",
        ]
    )


def test_offline_site_rewrites_a_real_matplotlib_player():
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.animation import FuncAnimation

    fig, ax = plt.subplots(figsize=(1, 1), dpi=20)
    (line,) = ax.plot([0, 1], [0, 1])
    anim = FuncAnimation(fig, lambda i: (line.set_ydata([0, i]),), frames=2)
    html = anim.to_jshtml()
    plt.close(fig)
    assert "font-awesome" in html and "<img id=\"_anim_img" in html  # matplotlib's template as assumed

    out = offline_site.rewrite_player_html(html)
    assert "font-awesome" not in out
    assert not [u for u in ("https://", "http://") if f'href="{u}' in out]
    assert f'<img alt="{offline_site.ANIM_ALT}" id="_anim_img' in out
    assert '<input aria-label="Animation frame" id="_anim_slider' in out
    assert offline_site.rewrite_player_html(out) == out  # idempotent
    assert offline_site.rewrite_player_html("<p>no player</p>") == "<p>no player</p>"


def test_mathjax_bundle_is_installed():
    es5 = offline_site.mathjax_es5_dir()
    assert (es5 / "tex-mml-chtml.js").is_file()
    assert (es5 / "output" / "chtml" / "fonts" / "woff-v2").is_dir()


def test_to_jshtml_shows_the_first_frame_without_javascript():
    """rotlib.plotting.to_jshtml: the player's <img> has frame 0 as its src (no-JS readers),
    and the object offers the same frame as image/png (what the PDF edition prints)."""
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import base64
    import re

    import matplotlib.pyplot as plt
    from IPython.core.formatters import DisplayFormatter

    import rotlib as rl

    fig, ax = plt.subplots(figsize=(1, 1), dpi=20)
    (line,) = ax.plot([0, 1], [0, 0])
    anim = rl.plotting.animate(fig, lambda i: (line.set_ydata([0, i]),), frames=3)
    player = rl.plotting.to_jshtml(anim)
    frame0 = player.first_frame
    assert frame0.startswith(b"\x89PNG\r\n\x1a\n"), f"first_frame: expected PNG bytes, got {frame0[:8]!r}"
    img = re.search(r'<img\b[^>]*id="_anim_img[^>]*>', player.data)
    assert img, "to_jshtml(anim): no player <img> in the HTML"
    src = re.search(r'src="data:image/png;base64,([^"]+)"', img.group(0))
    assert src, f"to_jshtml(anim): the player <img> has no still frame src: {img.group(0)[:120]}"
    assert base64.b64decode(src.group(1)) == frame0, "to_jshtml(anim): <img src> is not frame 0"
    # frame 0 in the player's own frame list is the same image
    assert rl.plotting.first_frame_png(player.data) == frame0
    bundle, _ = DisplayFormatter().format(player)
    assert {"text/html", "image/png"} <= set(bundle), (
        f"mime bundle of to_jshtml(anim): expected text/html and image/png, got {sorted(bundle)}"
    )
    # offline_site's rewrite still labels a player that has a src
    out = offline_site.rewrite_player_html(player.data)
    assert f'<img alt="{offline_site.ANIM_ALT}" id="_anim_img' in out, (
        "offline_site.rewrite_player_html: the still-frame player got no alt"
    )
    with pytest.raises(ValueError, match="html"):
        rl.plotting.first_frame_png("<p>no player</p>")
