r"""Interpolating rotations: naive matrix LERP, NLERP and SLERP (slide 26).

Shapes: ``q0`` and ``q1`` are ``(..., 4)``, ``t`` is ``(...)``; all batch
shapes broadcast, so one pair of endpoints with ``t`` of shape ``(n,)``
gives ``n`` samples of shape ``(n, 4)``.

``shortest=True`` (the default) replaces ``q1`` by ``-q1`` when
:math:`q_0 \cdot q_1 < 0`: both are the same rotation, and the flip makes
the path the short way round (at most :math:`\pi`), not the long way.

References
----------
K. Shoemake, "Animating rotation with quaternion curves", *SIGGRAPH* 1985.
"""

from __future__ import annotations

from functools import partial

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _batch, _validate
from ._kernels import interpolate as _i

__all__ = ["slerp", "nlerp", "lerp_matrix"]

F64 = NDArray[np.float64]


def _endpoints(
    q0: ArrayLike, q1: ArrayLike, t: ArrayLike
) -> tuple[F64, F64, F64, tuple[int, ...]]:
    a = _validate.nonzero_quaternion(q0, "q0")
    b = _validate.nonzero_quaternion(q1, "q1")
    tt = _validate.as_array(t, "t")
    batch = _validate.broadcast_batch(("q0", a, 1), ("q1", b, 1), ("t", tt, 0))
    return a, b, tt, batch


def _single(q0: object, q1: object, t: object) -> tuple[list[float], list[float], float] | None:
    """One pair at one t, as floats (the fast path), or None."""
    a, b = _validate.floats(q0, 4), _validate.floats(q1, 4)
    if a is None or b is None or not isinstance(t, (float, int)) or isinstance(t, bool):
        return None
    tf = _validate.floats([t], 1)
    if tf is None:
        return None
    return _validate.unit_quaternion_floats(a, "q0"), _validate.unit_quaternion_floats(b, "q1"), tf[0]


def slerp(q0: ArrayLike, q1: ArrayLike, t: ArrayLike, shortest: bool = True) -> F64:
    r"""Spherical linear interpolation (Shoemake 1985).

    .. math::

       q(t) = \frac{\sin((1-t)\Omega)}{\sin\Omega}\, q_0
            + \frac{\sin(t\Omega)}{\sin\Omega}\, q_1, \qquad
       \Omega = 2\operatorname{atan2}(\lVert q_0 - q_1\rVert, \lVert q_0 + q_1\rVert)

    :math:`q(t)` moves along the great circle of :math:`S^3` through
    :math:`q_0` and :math:`q_1` at constant speed: the rotation turns about
    a fixed axis at a constant rate. The ratios are evaluated as
    :math:`x\,\operatorname{sinc}(x\Omega/\pi) / \operatorname{sinc}(\Omega/\pi)`,
    so nothing is divided by the sine of a tiny angle, and ``q0 == q1``
    returns ``q0`` exactly. For ``q1 == -q0`` with ``shortest=True`` the
    path is constant; with ``shortest=False`` (a full turn, no unique great
    circle) the path goes through ``q0 * (0, 1, 0, 0)``, a rotation by
    :math:`\pi` about the body x axis.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Endpoints (normalized for you).
    t : array_like, shape (...)
        Interpolation parameters; 0 gives ``q0``, 1 gives ``q1`` (or
        ``-q1``, the same rotation, when the shortest path flipped it).
    shortest : bool
        Take the shorter of the two arcs (see the module docstring).

    Returns
    -------
    ndarray, shape (..., 4)
        Unit quaternions.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> q0 = rl.quaternion.identity()
    >>> q1 = rl.quaternion.from_axis_angle([0, 0, 1], np.pi / 2)
    >>> q = rl.interpolate.slerp(q0, q1, [0.0, 0.5, 1.0])
    >>> np.degrees(2 * np.arctan2(np.linalg.norm(q[:, 1:], axis=1), q[:, 0]))
    array([ 0., 45., 90.])
    """
    flag = _validate.as_flag(shortest, "shortest")
    one = _single(q0, q1, t)
    if one is not None:
        return np.array(_i.slerp_one(*one, flag))
    a, b, tt, batch = _endpoints(q0, q1, t)
    kernels = partial(_i.slerp_one, shortest=flag), partial(_i.slerp, shortest=flag)
    return _batch.dispatch(*kernels, [a, b, tt], [1, 1, 0], (4,), batch)


def nlerp(q0: ArrayLike, q1: ArrayLike, t: ArrayLike, shortest: bool = True) -> F64:
    r"""Normalized linear interpolation (NLERP).

    .. math::

       q(t) = \frac{(1-t)\,q_0 + t\,q_1}{\lVert (1-t)\,q_0 + t\,q_1 \rVert}

    Slide 26: "surprisingly, this actually works". The path is the same
    great circle as SLERP's, but traversed at non-uniform speed: fastest in
    the middle, by a factor :math:`1/\cos^2(\Omega/2)` over the ends'
    (about 1.17 for a 90-degree turn).

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Endpoints (normalized for you).
    t : array_like, shape (...)
    shortest : bool
        Flip ``q1`` to the hemisphere of ``q0`` first.

    Returns
    -------
    ndarray, shape (..., 4)

    Raises
    ------
    ValueError
        If the chord passes through zero (``q1 == -q0`` with
        ``shortest=False`` at ``t = 0.5``), where no rotation is defined.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> q1 = rl.quaternion.from_axis_angle([0, 0, 1], np.pi / 2)
    >>> q = rl.interpolate.nlerp([1, 0, 0, 0], q1, 0.5)
    >>> float(np.degrees(rl.quaternion.to_axis_angle(q)[1]))  # the midpoint is exact
    45.0
    """
    flag = _validate.as_flag(shortest, "shortest")
    one = _single(q0, q1, t)
    if one is not None:
        u = _i.nlerp_one(*one, flag)
        if u is not None:
            return np.array(u)
        n = np.zeros(())
    else:
        a, b, tt, _ = _endpoints(q0, q1, t)
        res, n = _i.nlerp(a, b, tt, flag)
    if not (n > 0).all():
        raise ValueError(
            "q1 is -q0 and shortest=False: the NLERP chord passes through zero at "
            "t = 0.5, where no rotation is defined (use shortest=True or slerp)"
        )
    return res


def lerp_matrix(R0: ArrayLike, R1: ArrayLike, t: ArrayLike) -> F64:
    r"""Entry-by-entry linear interpolation :math:`(1-t) R_0 + t R_1` (slide 26).

    Kept to show why it fails: the result is generally **not** a rotation
    (it shrinks, and its determinant drops, reaching 0 halfway between
    rotations that are :math:`\pi` apart). Use :func:`slerp` instead.

    Parameters
    ----------
    R0, R1 : array_like, shape (..., 3, 3)
        Rotation matrices, accepted by the rule of
        :func:`rotlib.so3.is_rotation_matrix`: :math:`\max|R^\top R - I| \le
        \max(10^{-9}, 8\varepsilon)` for the input's dtype, and :math:`\det R > 0`.
    t : array_like, shape (...)

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Not rotation matrices, in general.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> M = rl.interpolate.lerp_matrix(np.eye(3), rl.so3.rot_z(np.pi), 0.5)
    >>> float(np.linalg.det(M))
    0.0
    """
    A = _validate.as_rotation_matrix(R0, "R0")
    B = _validate.as_rotation_matrix(R1, "R1")
    tt = _validate.as_array(t, "t")
    _validate.broadcast_batch(("R0", A, 2), ("R1", B, 2), ("t", tt, 0))
    w = tt[..., None, None]
    return np.ascontiguousarray((1.0 - w) * A + w * B)
