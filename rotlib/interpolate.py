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

import numpy as np

from ._validation import as_array, as_quaternion, as_rotation_matrix

__all__ = ["slerp", "nlerp", "lerp_matrix"]


def _endpoints(q0, q1, t, shortest: bool):
    q0 = as_quaternion(q0, "q0")
    q1 = as_quaternion(q1, "q1")
    t = as_array(t, "t")
    d = np.einsum("...i,...i->...", q0, q1)
    if shortest:
        q1 = np.where((d < 0)[..., None], -q1, q1)
        d = np.abs(d)
    return q0, q1, t, d


def _sin_ratio(x: np.ndarray, omega: np.ndarray) -> np.ndarray:
    r"""sin(x omega) / sin(omega) as x sinc(x omega / pi) / sinc(omega / pi): no 0/0."""
    return x * np.sinc(x * omega / np.pi) / np.sinc(omega / np.pi)


def slerp(q0, q1, t, shortest: bool = True) -> np.ndarray:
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
    q0, q1, t, d = _endpoints(q0, q1, t, shortest)
    diff = np.linalg.norm(q0 - q1, axis=-1)
    omega = 2.0 * np.arctan2(diff, np.linalg.norm(q0 + q1, axis=-1))
    antipodal = omega == np.pi
    if antipodal.any():
        # q1 = -q0 exactly: pick the great circle through q0 * i.
        q_perp = np.stack([-q0[..., 1], q0[..., 0], q0[..., 3], -q0[..., 2]], axis=-1)
        q1 = np.where(antipodal[..., None], q_perp, q1)
        omega = np.where(antipodal, 0.5 * np.pi, omega)
        t = np.where(antipodal, 2.0 * t, t)
    a = _sin_ratio(1.0 - t, omega)
    b = _sin_ratio(t, omega)
    q = a[..., None] * q0 + b[..., None] * q1
    q /= np.linalg.norm(q, axis=-1, keepdims=True)
    same = diff == 0
    if same.any():
        q = np.where(same[..., None], np.broadcast_to(q0, q.shape), q)
    return q


def nlerp(q0, q1, t, shortest: bool = True) -> np.ndarray:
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
    q0, q1, t, _ = _endpoints(q0, q1, t, shortest)
    q = (1.0 - t)[..., None] * q0 + t[..., None] * q1
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    if (n == 0).any():
        raise ValueError(
            "q1 is -q0 and shortest=False: the NLERP chord passes through zero at "
            "t = 0.5, where no rotation is defined (use shortest=True or slerp)"
        )
    return q / n


def lerp_matrix(R0, R1, t) -> np.ndarray:
    r"""Entry-by-entry linear interpolation :math:`(1-t) R_0 + t R_1` (slide 26).

    Kept to show why it fails: the result is generally **not** a rotation
    (it shrinks, and its determinant drops, reaching 0 halfway between
    rotations that are :math:`\pi` apart). Use :func:`slerp` instead.

    Parameters
    ----------
    R0, R1 : array_like, shape (..., 3, 3)
        Rotation matrices.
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
    R0 = as_rotation_matrix(R0, "R0")
    R1 = as_rotation_matrix(R1, "R1")
    t = as_array(t, "t")[..., None, None]
    return (1.0 - t) * R0 + t * R1
