r"""Axis-angle and exponential coordinates (slides 12-16).

Euler's rotation theorem: every rotation :math:`R \in SO(3)` is a rotation
by an angle :math:`\theta` about a fixed unit axis :math:`\hat k`, and
Rodrigues' formula gives the matrix,

.. math::

   R = e^{S(\hat k)\theta} = I + \sin\theta\, S(\hat k)
       + (1 - \cos\theta)\, S(\hat k)^2 ,

where :math:`S` is the skew-symmetric matrix of :func:`rotlib.so3.hat`. The
rotation vector (exponential coordinates) packs both into three numbers,
:math:`\boldsymbol\omega = \hat k\theta`.

Ambiguities (slide 15): at :math:`\theta = 0` any axis describes the
identity (this module returns ``(1, 0, 0)``); at :math:`\theta = \pi` the
axes :math:`\hat k` and :math:`-\hat k` give the same rotation. Angles
returned are in :math:`[0, \pi]`.

The inverse map is computed through the quaternion (largest-component
branching, then :math:`\theta = 2\operatorname{atan2}(\lVert\mathbf q\rVert,
q_0)`), which stays exact near :math:`\theta = 0` and :math:`\theta = \pi`
for every axis, where the textbook trace-and-skew formulas of slide 13 lose
precision or break down.

References
----------
O. Rodrigues, "Des lois géométriques qui régissent les déplacements d'un
système solide dans l'espace", *J. Math. Pures Appl.* 5, 1840.
K. M. Lynch and F. C. Park, *Modern Robotics*, 2017, section 3.2.3.
"""

from __future__ import annotations

import numpy as np

from . import _single, _validation
from ._validation import as_array, as_rotation_matrix, blockwise, norm, rotation_input, unit
from .quaternion import (
    _from_matrix_unchecked,
    _from_rotvec,
    _to_axis_angle_unit,
    _to_matrix_unit,
    _to_rotvec_unit,
)

__all__ = ["to_matrix", "from_matrix", "exp", "log"]


def _unit_axis(axis, angle):
    """Validate (axis, angle); return the unit axis and the float64 angle."""
    k = as_array(axis, "axis", (3,))
    theta = as_array(angle, "angle")
    n = norm(k)
    zero = n == 0
    if zero.any():
        if (np.broadcast_to(zero, np.broadcast_shapes(zero.shape, theta.shape))
                & (theta != 0)).any():
            raise ValueError("axis is a zero vector while angle is non-zero: no rotation axis")
        k = np.where(zero[..., None], [1.0, 0.0, 0.0], k)
        n = np.where(zero, 1.0, n)
    return unit(k, n), theta


def _rotation_from(cos, sin_coeff, outer_coeff, v):
    """R = cos I + sin_coeff hat(v) + outer_coeff v v^T, entry by entry."""
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    shape = np.broadcast_shapes(cos.shape, v.shape[:-1])
    R = np.empty(shape + (3, 3))
    bx, by, bz = outer_coeff * x, outer_coeff * y, outer_coeff * z
    ax, ay, az = sin_coeff * x, sin_coeff * y, sin_coeff * z
    R[..., 0, 0] = cos + bx * x
    R[..., 1, 1] = cos + by * y
    R[..., 2, 2] = cos + bz * z
    R[..., 0, 1] = bx * y - az
    R[..., 1, 0] = bx * y + az
    R[..., 0, 2] = bx * z + ay
    R[..., 2, 0] = bx * z - ay
    R[..., 1, 2] = by * z - ax
    R[..., 2, 1] = by * z + ax
    return R


def to_matrix(axis, angle) -> np.ndarray:
    r"""Rodrigues' formula: the matrix of a rotation by ``angle`` about ``axis`` (slide 12).

    .. math::

       R = I + \sin\theta\, S(\hat k) + (1 - \cos\theta)\, S(\hat k)^2
         = \cos\theta\, I + \sin\theta\, S(\hat k)
           + 2\sin^2\tfrac{\theta}{2}\, \hat k \hat k^\top

    The second form, evaluated entry by entry with
    :math:`1 - \cos\theta = 2\sin^2(\theta/2)`, avoids cancellation at small
    angles.

    Parameters
    ----------
    axis : array_like, shape (..., 3)
        Rotation axes, normalized for you. A zero axis is accepted only with
        a zero angle (the identity).
    angle : array_like, shape (...)
        Angles in radians (right-hand rule); broadcasts with the axes.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        For a zero axis with a non-zero angle, wrong shapes or non-finite
        values.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> R = rl.axis_angle.to_matrix([1, 1, 1], 2 * np.pi / 3)
    >>> np.round(R, 12)  # cycles x -> y -> z -> x
    array([[ 0., -0.,  1.],
           [ 1.,  0., -0.],
           [-0.,  1.,  0.]])
    """
    k, theta = _unit_axis(axis, angle)
    h = np.sin(0.5 * theta)
    return _rotation_from(np.cos(theta), np.sin(theta), 2.0 * h * h, k)


def exp(rotvec) -> np.ndarray:
    r"""Matrix exponential of :math:`S(\boldsymbol\omega)`: rotation vector to matrix.

    .. math::

       e^{S(\boldsymbol\omega)} = \cos\theta\, I
         + \frac{\sin\theta}{\theta} S(\boldsymbol\omega)
         + \frac{1 - \cos\theta}{\theta^2} \boldsymbol\omega\boldsymbol\omega^\top,
       \qquad \theta = \lVert\boldsymbol\omega\rVert

    Evaluated through the unit quaternion
    :math:`(\cos\frac{\theta}{2}, \boldsymbol\omega\,\sin\frac{\theta}{2}/\theta)`
    (:math:`\sin\frac{\theta}{2}/\theta = \tfrac12` at :math:`\theta = 0`):
    two sines and cosines, no cancellation at small angles, and no division
    by a small :math:`\theta` (or :math:`\theta^2`).

    Parameters
    ----------
    rotvec : array_like, shape (..., 3)
        Rotation vectors :math:`\hat k\theta` (any length).

    Returns
    -------
    ndarray, shape (..., 3, 3)

    See Also
    --------
    log : the inverse map.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> np.round(rl.axis_angle.exp([0, 0, np.pi / 2]), 12)
    array([[ 0., -1.,  0.],
           [ 1.,  0.,  0.],
           [ 0.,  0.,  1.]])
    """
    v = as_array(rotvec, "rotvec", (3,))
    if v.ndim == 1 and (q := _single.from_rotvec(*v.tolist())) is not None:
        return _single.to_matrix(*q)
    if v.size > 3 * _validation.BLOCK:
        return _exp_rows(v.reshape(-1, 3), _validation.BLOCK).reshape(v.shape[:-1] + (3, 3))
    return _to_matrix_unit(_from_rotvec(v))


def _exp_rows(v: np.ndarray, block: int) -> np.ndarray:
    r"""exp of a large (n, 3) batch, block by block on contiguous rows.

    Each block is transposed once into rows x, y, z; everything else runs on
    contiguous rows into scratch reused across blocks (``out=``), and the nine
    entries go to the output in one transposed copy. With :math:`s, c = \sin,
    \cos(\theta/2)` and :math:`h = s/\theta` (1/2 at 0): :math:`\sin\theta /
    \theta = 2ch`, :math:`(1 - \cos\theta)/\theta^2 = 2h^2` and
    :math:`\cos\theta = (c - s)(c + s)`, exact near 0 and within an ulp
    everywhere; about 1.4 times faster than the strided kernels at N = 10**6.
    """
    n = v.shape[0]
    out = np.empty((n, 3, 3))
    flat = out.reshape(n, 9)
    xyz = np.empty((3, block))
    t = np.empty((10, block))
    S = np.empty((9, block))
    for start in range(0, n, block):
        b = min(block, n - start)
        rows, tb, Sb = xyz[:, :b], t[:, :b], S[:, :b]
        np.copyto(rows, v[start : start + b].T)
        x, y, z = rows
        theta, s, c, h, a, bb, cos, u, w, p = tb
        np.multiply(x, x, out=theta)
        theta += np.multiply(y, y, out=u)
        theta += np.multiply(z, z, out=u)
        np.sqrt(theta, out=theta)
        np.multiply(theta, 0.5, out=u)
        np.sin(u, out=s)
        np.cos(u, out=c)
        h.fill(0.5)
        np.divide(s, theta, out=h, where=theta > 0)
        np.multiply(c, h, out=a)
        a += a  # sin(theta) / theta = 2 c h
        np.multiply(h, h, out=bb)
        bb += bb  # (1 - cos theta) / theta^2 = 2 h^2
        np.subtract(c, s, out=cos)
        cos *= np.add(c, s, out=u)  # cos theta = (c - s)(c + s)
        for k, vi in ((0, x), (4, y), (8, z)):  # diagonal: cos + b v_i^2
            np.multiply(bb, vi, out=u)
            np.multiply(u, vi, out=Sb[k])
            Sb[k] += cos
        # off-diagonal pairs (lo, hi) = b v_i v_j -/+ a v_k
        for (i, j), (lo, hi), vk in (((x, y), (1, 3), z), ((x, z), (6, 2), y), ((y, z), (5, 7), x)):
            np.multiply(bb, i, out=u)
            np.multiply(u, j, out=w)  # b v_i v_j
            np.multiply(a, vk, out=p)  # a v_k
            np.subtract(w, p, out=Sb[lo])
            np.add(w, p, out=Sb[hi])
        np.copyto(flat[start : start + b], Sb.T)
    return out


def log(R) -> np.ndarray:
    r"""Rotation vector of rotation matrices: the inverse of :func:`exp`.

    Returns :math:`\boldsymbol\omega = \hat k\theta` with
    :math:`\theta \in [0, \pi]`, computed through the largest-component
    quaternion and :math:`\theta = 2\operatorname{atan2}(\lVert\mathbf
    q\rVert, q_0)`, exact near 0 and near :math:`\pi` for any axis. At
    exactly :math:`\pi` both :math:`\pm\hat k\pi` are valid; the one whose
    quaternion is canonical (see :func:`rotlib.quaternion.canonical`) is
    returned.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        If ``R`` is not a rotation matrix.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> k = np.array([1.0, -1.0, 1.0]) / np.sqrt(3)
    >>> w = rl.axis_angle.log(rl.axis_angle.to_matrix(k, np.pi))
    >>> float(np.linalg.norm(w)), bool(np.allclose(abs(w / np.pi), abs(k)))
    (3.141592653589793, True)
    """
    single, R = rotation_input(R, "R")
    if single is not None and (w := _single.to_rotvec(_single.from_matrix(single))) is not None:
        return np.array(w)
    if R is None:
        R = np.array(single).reshape(3, 3)
    return blockwise(lambda b: _to_rotvec_unit(_from_matrix_unchecked(b)), [R], [2], (3,))


def from_matrix(R):
    r"""Axis and angle of rotation matrices (slide 13, computed stably).

    Slide 13's formulas, :math:`\theta = \arccos\frac{\operatorname{tr}R -
    1}{2}` and :math:`\hat k = \frac{1}{2\sin\theta}(r_{32} - r_{23},
    r_{13} - r_{31}, r_{21} - r_{12})`, are exact in exact arithmetic but
    lose digits near 0 and break down at :math:`\pi`. This function goes
    through the quaternion instead, like :func:`log`.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.

    Returns
    -------
    axis : ndarray, shape (..., 3)
        Unit axes; ``(1, 0, 0)`` where the angle is 0 (the axis of the
        identity is arbitrary).
    angle : ndarray, shape (...)
        Angles in :math:`[0, \pi]`.

    Raises
    ------
    ValueError
        If ``R`` is not a rotation matrix.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> axis, angle = rl.axis_angle.from_matrix(np.eye(3))
    >>> axis, float(angle)
    (array([1., 0., 0.]), 0.0)
    """
    R = as_rotation_matrix(R, "R")
    kernel = lambda b: _to_axis_angle_unit(_from_matrix_unchecked(b))  # noqa: E731
    return blockwise(kernel, [R], [2], [(3,), ()])
