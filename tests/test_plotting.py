"""Smoke and structure tests for rotlib.plotting (Agg backend, no display)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.animation import FuncAnimation  # noqa: E402
from matplotlib.artist import Artist  # noqa: E402

import rotlib as rl  # noqa: E402

plotting = rl.plotting


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _all_artists(ax):
    return list(ax.collections) + list(ax.lines) + list(ax.texts) + list(ax.patches)


def test_axes3d():
    from mpl_toolkits.mplot3d import Axes3D

    ax = plotting.axes3d(lim=2.0, title="frames")
    assert isinstance(ax, Axes3D)
    assert ax.get_title() == "frames"
    np.testing.assert_allclose(ax.get_xlim(), (-2.0, 2.0))
    np.testing.assert_allclose(ax.get_zlim(), (-2.0, 2.0))
    ax2 = plotting.axes3d(ax=ax)
    assert ax2 is ax


def test_draw_frame_artists():
    ax = plotting.axes3d()
    arts = plotting.draw_frame(ax)
    assert isinstance(arts, list) and len(arts) == 3
    assert all(isinstance(a, Artist) for a in arts)
    assert all(a in _all_artists(ax) for a in arts)
    labelled = plotting.draw_frame(ax, rl.so3.rot_z(0.5), origin=(1, 0, 0), label="B")
    assert len(labelled) == 6
    texts = [a.get_text() for a in labelled if hasattr(a, "get_text")]
    assert any("x_" in t and "B" in t for t in texts), texts
    ax.figure.canvas.draw()  # renders without error


def test_draw_frame_does_not_mutate_and_validates():
    ax = plotting.axes3d()
    R = rl.so3.rot_x(0.3)
    R0 = R.copy()
    plotting.draw_frame(ax, R)
    np.testing.assert_array_equal(R, R0)
    bad = R.copy()
    bad[0, 0] = np.nan
    with pytest.raises(ValueError, match="R"):
        plotting.draw_frame(ax, bad)


@pytest.mark.parametrize(
    "angles, seq, degrees",
    [([0.3, -0.4, 1.0], "ZYX", False), ([30, 90, 10], "ZYX", True), ([0.2, 0.0, 0.5], "ZYZ", False)],
    ids=["zyx", "zyx-lock-deg", "zyz-lock"],
)
def test_draw_gimbal(angles, seq, degrees):
    ax = plotting.axes3d()
    arts = plotting.draw_gimbal(ax, angles, seq=seq, degrees=degrees)
    assert isinstance(arts, list) and len(arts) >= 4  # three rings + a body frame
    assert all(isinstance(a, Artist) for a in arts)
    assert all(a in _all_artists(ax) for a in arts)
    # at least three closed rings (lines whose points all lie at one radius)
    rings = 0
    for a in arts:
        if hasattr(a, "get_data_3d"):
            pts = np.array(a.get_data_3d()).T
            r = np.linalg.norm(pts, axis=-1)
            if len(pts) > 8 and np.ptp(r) < 1e-12:
                rings += 1
    assert rings >= 3
    ax.figure.canvas.draw()


def test_animate_and_to_jshtml():
    ax = plotting.axes3d()
    fig = ax.figure
    calls = []
    state = {"arts": []}

    def update(i):
        calls.append(i)
        for a in state["arts"]:
            a.remove()
        state["arts"] = plotting.draw_frame(ax, rl.so3.rot_z(0.3 * i))
        return state["arts"]

    anim = plotting.animate(fig, update, frames=3, interval=50)
    assert isinstance(anim, FuncAnimation)
    html = plotting.to_jshtml(anim)
    text = html.data if hasattr(html, "data") else str(html)
    assert "<script" in text
    assert "Animation" in text or "anim" in text
    assert text.count("data:image/png;base64") >= 3 or text.count("base64") >= 3
    assert set(range(3)) <= set(calls)
    assert not plt.fignum_exists(fig.number), "to_jshtml should close the figure"
    assert hasattr(html, "_repr_html_")
