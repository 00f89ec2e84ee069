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

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _batch, _validate
from ._kernels import axis_angle as _aa

__all__ = ["to_matrix", "from_matrix", "exp", "log"]

F64 = NDArray[np.float64]


def to_matrix(axis: ArrayLike, angle: ArrayLike) -> F64:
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
    kf = _validate.floats(axis, 3)
    if kf is not None and isinstance(angle, (float, int)) and math.isfinite(angle):
        theta = float(angle)
        return _validate.matrix(_aa.to_matrix_one(_validate.axis_angle_floats(kf, theta), theta))
    k, theta, batch = _validate.axis_angle(axis, angle)
    return _batch.dispatch(
        _aa.to_matrix_one, _aa.to_matrix, [k, theta], [1, 0], (3, 3), batch, block=_batch.MATRIX_BLOCK
    )


def exp(rotvec: ArrayLike) -> F64:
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
    vf = _validate.floats(rotvec, 3)
    if vf is not None:
        return _validate.matrix(_aa.exp_one(_validate.finite_norm_floats(vf, "rotvec")))
    v = _validate.as_array(rotvec, "rotvec", (3,), finite=False)
    return _batch.dispatch_checked(  # zero, tiny, huge or non-finite vectors: validated in full
        _aa.exp_one, _aa.exp, [v], [1], (3, 3), _validate.rotvecs, block=_batch.MATRIX_BLOCK
    )


def log(R: ArrayLike) -> F64:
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
        Rotation matrices, accepted by the rule of
        :func:`rotlib.so3.is_rotation_matrix`: :math:`\max|R^\top R - I| \le
        \max(10^{-9}, 8\varepsilon)` for the input's dtype, and :math:`\det R > 0`.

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
    r = _validate.rotation_floats(R)
    if r is not None:
        return np.array(_aa.log_one(r))
    Ra = _validate.as_rotation_matrix(R, "R")
    return _batch.dispatch(_aa.log_one, _aa.log, [Ra], [2], (3,))


def from_matrix(R: ArrayLike) -> tuple[F64, F64]:
    r"""Axis and angle of rotation matrices (slide 13, computed stably).

    Slide 13's formulas, :math:`\theta = \arccos\frac{\operatorname{tr}R -
    1}{2}` and :math:`\hat k = \frac{1}{2\sin\theta}(r_{32} - r_{23},
    r_{13} - r_{31}, r_{21} - r_{12})`, are exact in exact arithmetic but
    lose digits near 0 and break down at :math:`\pi`. This function goes
    through the quaternion instead, like :func:`log`.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices, accepted by the rule of
        :func:`rotlib.so3.is_rotation_matrix`: :math:`\max|R^\top R - I| \le
        \max(10^{-9}, 8\varepsilon)` for the input's dtype, and :math:`\det R > 0`.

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
    r = _validate.rotation_floats(R)
    if r is not None:
        axis, angle = _aa.from_matrix_one(r)
        return np.array(axis), np.array(angle)
    Ra = _validate.as_rotation_matrix(R, "R")
    return _batch.dispatch_pair(_aa.from_matrix_one, _aa.from_matrix, [Ra], [2], [(3,), ()])
