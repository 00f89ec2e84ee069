"""Matplotlib helpers for the course: frame triads, a gimbal rig, animations.

Imported lazily (``rotlib.plotting`` on first access), so ``import rotlib``
needs only NumPy. Every drawing function takes a 3-D ``Axes`` and returns the
artists it added, so an animation's update function can remove and redraw
them.

Examples
--------
>>> import matplotlib
>>> matplotlib.use("Agg")
>>> import rotlib as rl
>>> ax = rl.plotting.axes3d()
>>> len(rl.plotting.draw_frame(ax, rl.so3.rot_z(0.5), label="B"))  # 3 arrows, 3 labels
6
"""

from __future__ import annotations

import base64
import re
from collections.abc import Callable
from typing import Any

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import animation
from numpy.typing import ArrayLike

from . import euler as _euler_mod
from . import so3 as _so3_mod
from ._validate import as_array

__all__ = ["axes3d", "draw_frame", "draw_gimbal", "animate", "to_jshtml", "JSAnimation", "first_frame_png"]

AXIS_COLORS = ("tab:red", "tab:green", "tab:blue")


def axes3d(
    ax: Any = None, lim: float = 1.2, title: str | None = None, figsize: tuple[float, float] = (4, 4)
) -> Any:
    """Return a 3-D axes with equal aspect, limits ``[-lim, lim]`` and labels.

    Parameters
    ----------
    ax : Axes3D, optional
        Reuse (and clear) this axes; by default a new figure is made.
    lim : float
        Half-width of the cube shown.
    title : str, optional
    figsize : tuple
        Size of the new figure, if one is made.

    Returns
    -------
    Axes3D
    """
    if ax is None:
        fig = plt.figure(figsize=figsize)
        ax = fig.add_subplot(projection="3d")
    else:
        ax.cla()
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(-lim, lim)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    if title:
        ax.set_title(title)
    return ax


def draw_frame(
    ax: Any,
    R: ArrayLike | None = None,
    origin: ArrayLike = (0.0, 0.0, 0.0),
    scale: float = 1.0,
    label: str | None = None,
    alpha: float = 1.0,
    linewidth: float = 2.0,
    colors: tuple[str, str, str] = AXIS_COLORS,
) -> list[Any]:
    r"""Draw the frame :math:`R` as a triad of arrows (x red, y green, z blue).

    The columns of :math:`R` are the rotated frame's axes expressed in the
    fixed frame, so the arrows are ``R[:, 0]``, ``R[:, 1]``, ``R[:, 2]``.

    Parameters
    ----------
    ax : Axes3D
    R : array_like, shape (3, 3), optional
        Any 3x3 matrix (a reflection can be drawn too); identity by default.
    origin : array_like, shape (3,)
    scale : float
        Arrow length.
    label : str, optional
        Text at the arrow tips, e.g. ``"B"`` gives ``x_B``, ``y_B``, ``z_B``.
    alpha, linewidth : float
    colors : sequence of three colors

    Returns
    -------
    list of matplotlib artists
    """
    M = np.eye(3) if R is None else as_array(R, "R", (3, 3))
    if M.shape != (3, 3):
        raise ValueError(f"R must have shape (3, 3), got shape {M.shape}")
    o = as_array(origin, "origin", (3,))
    artists = []
    for n, name in enumerate("xyz"):
        d = scale * M[:, n]
        artists.append(
            ax.quiver(*o, *d, color=colors[n], alpha=alpha, linewidth=linewidth,
                      arrow_length_ratio=0.15)
        )
        if label is not None:
            tip = o + 1.12 * d
            artists.append(ax.text(*tip, f"${name}_{{{label}}}$", color=colors[n], alpha=alpha))
    return artists


def _ring(radius: float, axis: int, n: int = 64) -> np.ndarray:
    """Points (n, 3) of a circle of ``radius`` in the plane normal to ``axis``."""
    t = np.linspace(0.0, 2.0 * np.pi, n)
    pts = np.zeros((n, 3))
    i, j = (axis + 1) % 3, (axis + 2) % 3
    pts[:, i] = radius * np.cos(t)
    pts[:, j] = radius * np.sin(t)
    return pts


def draw_gimbal(ax: Any, angles: ArrayLike, seq: str = "ZYX", degrees: bool = False) -> list[Any]:
    r"""Draw a three-ring gimbal rig set to the Euler angles ``angles``.

    Ring ``n`` (outermost first) spins about the ``n``-th axis of an
    intrinsic sequence; each ring carries the rings inside it. With ``"ZYX"``
    the outer ring turns about z (yaw), the middle about its y (pitch), the
    inner about its x (roll). When the middle angle is at gimbal lock
    (:math:`\pm 90^\circ` for Tait-Bryan), the outer and inner rings lie in
    one plane and their axes coincide: one degree of freedom is lost.

    Parameters
    ----------
    ax : Axes3D
    angles : array_like, shape (3,)
    seq : str
        An intrinsic (uppercase) sequence.
    degrees : bool

    Returns
    -------
    list of matplotlib artists
    """
    _euler_mod.to_matrix([0.0, 0.0, 0.0], seq)  # validates seq (names the 24 valid ones)
    axes_idx = ["xyz".index(c) for c in seq.lower()]
    if not seq.isupper():
        raise ValueError(f"seq must be an intrinsic (uppercase) sequence for a gimbal, got {seq!r}")
    a = as_array(angles, "angles", (3,))
    if a.shape != (3,):
        raise ValueError(f"angles must have shape (3,), got shape {a.shape}")
    if degrees:
        a = np.deg2rad(a)
    artists = []
    frame = np.eye(3)
    radii = (1.0, 0.82, 0.64)
    colors = ("tab:purple", "tab:orange", "tab:cyan")
    for n in range(3):
        frame = frame @ (_so3_mod.rot_x, _so3_mod.rot_y, _so3_mod.rot_z)[axes_idx[n]](a[n])
        # Ring n turns about its own diameter (axis n): draw it in the plane
        # normal to another axis, the next one of the sequence.
        ring_axis = axes_idx[n + 1] if n < 2 else 3 - axes_idx[1] - axes_idx[2]
        pts = _ring(radii[n], ring_axis) @ frame.T
        (line,) = ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], color=colors[n], linewidth=3)
        artists.append(line)
        spin = frame[:, axes_idx[n]] * radii[n] * 1.15
        (ax_line,) = ax.plot([-spin[0], spin[0]], [-spin[1], spin[1]], [-spin[2], spin[2]],
                             color=colors[n], linestyle="--", linewidth=1)
        artists.append(ax_line)
    R = _euler_mod.to_matrix(a, seq)
    artists += draw_frame(ax, R, scale=0.5, linewidth=2.5)
    return artists


def animate(fig: Any, update: Callable[..., Any], frames: Any, interval: int = 80, blit: bool = False) -> Any:
    """Wrap :class:`matplotlib.animation.FuncAnimation` with the course's defaults.

    Parameters
    ----------
    fig : Figure
    update : callable
        ``update(i)`` redraws frame ``i``.
    frames : int or iterable
    interval : int
        Milliseconds between frames.
    blit : bool

    Returns
    -------
    matplotlib.animation.FuncAnimation
    """
    return animation.FuncAnimation(fig, update, frames=frames, interval=interval, blit=blit)


_FIRST_FRAME = re.compile(r'frames\[0\]\s*=\s*"data:image/png;base64,([^"]*)"')
_PLAYER_IMG = re.compile(r'(<img\b[^>]*\bid="_anim_img[^"]*")')


def first_frame_png(html: str) -> bytes:
    """The first frame (PNG bytes) embedded in a matplotlib ``to_jshtml`` player.

    Parameters
    ----------
    html : str
        The player's HTML, as written by :meth:`matplotlib.animation.Animation.to_jshtml`
        with the default PNG frame format.

    Returns
    -------
    bytes
        The PNG file of frame 0.

    Raises
    ------
    ValueError
        If ``html`` holds no PNG frame 0 (not a matplotlib player, or not PNG frames).
    """
    m = _FIRST_FRAME.search(html)
    if m is None:
        raise ValueError("html: no PNG frame 0 found (expected a matplotlib to_jshtml player)")
    # the player splits the base64 text into lines ending in a JavaScript "\\" continuation
    return base64.b64decode(re.sub(r"[\\\s]", "", m.group(1)), validate=True)


try:  # IPython comes with Jupyter; without it the player is still a plain object
    from IPython.display import HTML
except ImportError:  # pragma: no cover - every course environment has IPython

    class HTML:  # type: ignore[no-redef]
        def __init__(self, data: str):
            self.data = data

        def _repr_html_(self) -> str:
            return self.data


class JSAnimation(HTML):
    """An animation player that also shows its first frame where JavaScript is not run.

    Displayed in a notebook or on the HTML site it is the interactive player
    (``text/html``). Its ``<img>`` shows frame 0 before any script runs, so a reader
    with JavaScript off sees a still first frame, not an empty box. Builders that
    cannot run JavaScript (the PDF edition: Sphinx's LaTeX builder prefers
    ``image/png``) get the same first frame as a PNG image (``_repr_png_()``).
    """

    def __init__(self, html: str):
        self.first_frame = first_frame_png(html)
        src = "data:image/png;base64," + base64.b64encode(self.first_frame).decode("ascii")
        html = _PLAYER_IMG.sub(lambda m: f'{m.group(1)} src="{src}"', html, count=1)
        note = (
            '<noscript><p class="anim-noscript">A still of the first frame: the player '
            "needs JavaScript to play the animation.</p></noscript>"
        )
        super().__init__(html + note)

    def _repr_png_(self) -> bytes:
        return self.first_frame


def to_jshtml(anim, default_mode: str = "loop") -> JSAnimation:
    r"""Render an animation as a self-contained JavaScript player with a still first frame.

    The frames are embedded in the HTML (PNG, base64), so the player works on the
    static site without a kernel. The player's image shows frame 0 even without
    JavaScript, and the returned object also offers frame 0 as ``image/png``, the
    still that the PDF edition prints. The figure is closed so that the notebook
    does not also show its last frame as a still image.

    The player holds :math:`n` frames at :math:`1000/\text{interval}` frames per
    second; ``default_mode`` is what happens after the last frame.

    Parameters
    ----------
    anim : matplotlib.animation.Animation
    default_mode : {"loop", "once", "reflect"}

    Returns
    -------
    JSAnimation
        An :class:`IPython.display.HTML` (the player, ``.data``) whose
        ``first_frame`` attribute and ``_repr_png_()`` method give frame 0 as PNG bytes.

    References
    ----------
    Matplotlib, ``Animation.to_jshtml`` (the player this wraps).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> import matplotlib.pyplot as plt
    >>> import rotlib as rl
    >>> fig, ax = plt.subplots(figsize=(1, 1), dpi=20)
    >>> (line,) = ax.plot([0, 1], [0, 0])
    >>> anim = rl.plotting.animate(fig, lambda i: (line.set_ydata([0, i]),), frames=2)
    >>> player = rl.plotting.to_jshtml(anim)
    >>> player.first_frame[:8] == b"\x89PNG\r\n\x1a\n"
    True
    """
    html = anim.to_jshtml(default_mode=default_mode)
    plt.close(anim._fig)
    return JSAnimation(html)
