"""The PDF edition (``make pdf`` -> ``_build/pdf/*.pdf``), read back with poppler.

- every chapter's title (read from the notebooks, so new chapters are covered) and a
  worked example of each chapter (``WORKED_EXAMPLES``: a line its code prints, so the
  PDF has the executed outputs, not just the prose) are in the text (``pdftotext``);
- no page shows raw TeX: in the text set in the PDF's prose and math fonts (code
  listings, in the monospace font, legitimately print TeX such as ``r"$\\theta$"``,
  so ``pdftohtml -xml``'s font of each text run is used to leave them out), there is
  no ``\\command``, ``$...$``, ``\\begin{`` or ``^{``/``_{``;
- each animation appears as a still frame: frame 0 of every player on the HTML site
  (``rotlib.plotting.to_jshtml`` puts it in the player's ``<img src>``) is, pixel for
  pixel, one of the PDF's images (``pdfimages``).

The page count is printed (``-s``) and recorded in ``_build/site-checks``.
"""

from __future__ import annotations

import base64
import io
import re
import shutil
import subprocess
import unicodedata
import xml.etree.ElementTree as ET
from functools import cache
from pathlib import Path

import pytest
from sitekit import ROOT, SITE_DIR, missing, record

nbformat = pytest.importorskip("nbformat")

PDF_DIR = ROOT / "_build" / "pdf"
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))

# chapter notebook stem -> a line of output of its worked example (slide numbers in comments)
WORKED_EXAMPLES = {
    "01_so3": "angle between them: 120.0 deg",  # slide 3: two quarter turns, in either order
    "02_euler_angles": "max |ZYX(phi, theta, psi) - xyz(psi, theta, phi)| = 0.0",  # slide 28
    "03_gimbal_lock": "at theta = 0 the rotations are 120.0 deg apart",  # slide 8
    "04_axis_angle": "angle between R1, R2 = 2.00°",  # slide 14: 358° and -2° are close
    "05_differencing": "so3.angle_between(R1, R2) = 120.00°",  # slides 17-18
    "06_matrices_in_practice": "after 100000 steps: median e",  # slide 19: drift
    "07_quaternions": "angle 2 acos(q0) = 120.00°",  # slide 25
    "08_interpolation": "slerp(q1, q1, t) finite and constant: True",  # slide 26
    "09_numerics": "theta = pi: 4.0e-01",  # slide 13: the skew axis at pi
    "10_kinematics": "first-order + renormalize : error 129.32°",  # gyro integration, large steps
    "11_averaging": "det of U V^T without the correction: -1",  # Kabsch's reflection case
}

RAW_TEX = re.compile(r"\\[A-Za-z]{2,}|\\begin\{|(?<![\w$])\$[^$\s][^$\n]{0,80}?(?<!\s)\$(?![\w$])|[_^]\{")


def norm(text: str) -> str:
    """NFKC (ligatures such as "fi" as two letters), one space for any run of white space."""
    return re.sub(r"\s+", " ", unicodedata.normalize("NFKC", text)).strip()


def tool(name: str) -> str:
    exe = shutil.which(name)
    if exe is None:
        missing(f"{name} not found (Debian package poppler-utils; .ci/run installs it)")
    return exe


@cache
def pdf_file() -> Path:
    found = sorted(PDF_DIR.glob("*.pdf"))
    if not found:
        missing(f"no PDF in {PDF_DIR}: run `make pdf` first (make test does)")
    assert len(found) == 1, f"{PDF_DIR}: expected one PDF, got {[p.name for p in found]}"
    return found[0]


@cache
def pdf_text() -> str:
    out = subprocess.run([tool("pdftotext"), str(pdf_file()), "-"], capture_output=True, check=True)
    return norm(out.stdout.decode("utf-8", errors="replace"))


@cache
def prose_pages() -> dict[int, str]:
    """Page number -> the text of that page set in a font that is not monospace."""
    out = subprocess.run(
        [tool("pdftohtml"), "-xml", "-i", "-q", "-stdout", str(pdf_file())], capture_output=True, check=True
    )
    root = ET.fromstring(out.stdout.decode("utf-8", errors="replace"))
    family = {f.get("id"): f.get("family", "") for f in root.iter("fontspec")}
    pages = {}
    for page in root.iter("page"):
        runs = [
            "".join(t.itertext())
            for t in page.iter("text")
            if not re.search(r"mono|courier", family.get(t.get("font"), ""), re.I)
        ]
        pages[int(page.get("number"))] = norm(" ".join(runs))
    return pages


def chapter_title(path: Path) -> str:
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    return norm(line[2:].replace("$", ""))
    raise AssertionError(f"{path.name}: no '# ' title in any markdown cell")


def page_count() -> int:
    out = subprocess.run([tool("pdfinfo"), str(pdf_file())], capture_output=True, check=True, text=True)
    return int(re.search(r"^Pages:\s+(\d+)", out.stdout, re.M).group(1))


def test_pdf_page_count_recorded():
    n = page_count()
    record("pdf", pdf_file().name, {"pages": n, "bytes": pdf_file().stat().st_size})
    print(f"{pdf_file().name}: {n} pages, {pdf_file().stat().st_size / 1e6:.1f} MB")
    assert n > 10 * len(NOTEBOOKS) // 2, f"{pdf_file().name}: only {n} pages for {len(NOTEBOOKS)} chapters"


@pytest.mark.parametrize("nb", NOTEBOOKS, ids=lambda p: p.stem)
def test_chapter_title_and_worked_example_in_pdf(nb):
    text = pdf_text()
    title = chapter_title(nb)
    assert title in text, f"{pdf_file().name}: chapter title {title!r} of {nb.name} not found"
    assert nb.stem in WORKED_EXAMPLES, (
        f"{nb.name}: no row in WORKED_EXAMPLES (tests/test_site/test_pdf.py): add a line its code prints"
    )
    example = norm(WORKED_EXAMPLES[nb.stem])
    assert example in text, f"{pdf_file().name}: worked example of {nb.name} not found: {example!r}"


def test_raw_tex_detector_sees_raw_tex():
    for raw in (r"the angle \theta of", r"$R_z(\theta)$", r"\begin{aligned}", "x^{2}", r"\frac{1}{2}"):
        assert RAW_TEX.search(raw), f"RAW_TEX misses {raw!r}"
    for fine in ("costs $5 and $6", "R_z(θ) = 𝑅", "90°, −2°"):
        assert not RAW_TEX.search(fine), f"RAW_TEX flags {fine!r}"


def test_no_page_shows_raw_tex():
    bad = []
    for number, text in prose_pages().items():
        for m in RAW_TEX.finditer(text):
            bad.append(f"page {number}: ...{text[max(0, m.start() - 50) : m.end() + 30]}...")
    assert not bad, f"{pdf_file().name}: raw TeX in the prose:\n  " + "\n  ".join(bad[:20])


def player_first_frames() -> dict[str, list[bytes]]:
    """HTML page -> PNG bytes of frame 0 of each animation player on it."""
    img = re.compile(r'<img\b[^>]*\bid="_anim_img[^>]*>')
    src = re.compile(r'src="data:image/png;base64,([^"]+)"')
    frames = {}
    for page in sorted((SITE_DIR / "notebooks").glob("*.html")):
        found = [src.search(m.group(0)) for m in img.finditer(page.read_text(encoding="utf-8"))]
        if found:
            assert all(found), f"{page.name}: an animation player without a still frame src"
            frames[page.name] = [base64.b64decode(m.group(1)) for m in found]
    return frames


def test_animations_appear_as_a_still_frame(tmp_path):
    mpimg = pytest.importorskip("matplotlib.image")
    np = pytest.importorskip("numpy")
    if not SITE_DIR.is_dir():
        missing(f"no built site at {SITE_DIR}: run `make book` first (make test does)")
    frames = player_first_frames()
    assert frames, f"{SITE_DIR}: no animation player with a still frame on any chapter page"
    subprocess.run([tool("pdfimages"), "-png", str(pdf_file()), str(tmp_path / "img")], check=True)
    images = [mpimg.imread(p) for p in sorted(tmp_path.glob("img-*.png"))]
    shapes = {}
    for im in images:
        rgb = np.round(np.asarray(im)[..., :3] * 255) if im.ndim == 3 else None
        if rgb is not None:
            shapes.setdefault(rgb.shape, []).append(rgb)
    missing_frames = []
    for page, pngs in frames.items():
        for k, png in enumerate(pngs):
            want = np.round(mpimg.imread(io.BytesIO(png))[..., :3] * 255)
            if not any(np.array_equal(want, got) for got in shapes.get(want.shape, [])):
                missing_frames.append(f"{page}: animation {k} (frame 0, {want.shape[1]}x{want.shape[0]} px)")
    assert not missing_frames, f"{pdf_file().name}: still frames missing:\n  " + "\n  ".join(missing_frames)
