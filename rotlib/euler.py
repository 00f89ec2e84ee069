r"""Euler and fixed angles: all 12 axis sequences, both ways (slides 5-11, 28).

A sequence is three axis letters with no two consecutive letters equal.
**Uppercase is intrinsic** ("Euler angles" on the slides: each rotation is
about an axis of the frame produced by the previous one), **lowercase is
extrinsic** ("fixed angles": every rotation is about the original axes).
This matches SciPy's ``Rotation.from_euler``. For angles
:math:`(\alpha, \beta, \gamma)`:

.. math::

   \texttt{"ZYX"}:\ R = R_z(\alpha) R_y(\beta) R_x(\gamma), \qquad
   \texttt{"xyz"}:\ R = R_z(\gamma) R_y(\beta) R_x(\alpha),

so ZYX Euler angles :math:`(\phi, \theta, \psi)` are XYZ fixed angles
:math:`(\psi, \theta, \phi)` (slide 28).

Extraction returns the first and third angles in :math:`(-\pi, \pi]` and the
middle angle in :math:`[0, \pi]` (proper sequences such as ZYZ) or
:math:`[-\pi/2, \pi/2]` (Tait-Bryan sequences such as ZYX). At gimbal lock
(middle angle 0 or :math:`\pi` for proper, :math:`\pm\pi/2` for Tait-Bryan)
only the sum or the difference of the outer angles is determined (the
"don't care" manifold of slide 8): the third angle is set to 0 and one
:class:`~rotlib.GimbalLockWarning` is issued per call.

References
----------
E. Bernardes and S. Viollet, "Quaternion to Euler angles conversion: A
direct, general and computationally efficient method", *PLoS ONE* 17(11),
2022.
"""

from __future__ import annotations

import warnings
from functools import partial

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _batch, _validate
from ._kernels import euler as _e
from ._kernels import so3 as _so3

__all__ = [
    "SEQUENCES",
    "GimbalLockWarning",
    "to_matrix",
    "from_matrix",
    "to_quaternion",
    "from_quaternion",
    "rates_matrix",
]

F64 = NDArray[np.float64]


class GimbalLockWarning(UserWarning):
    """Euler angles were extracted at gimbal lock; the third angle was set to 0."""


_PROPER = ("ZYZ", "ZXZ", "XYX", "XZX", "YXY", "YZY")
_TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
SEQUENCES: tuple[str, ...] = (
    _PROPER + _TAIT_BRYAN + tuple(s.lower() for s in _PROPER + _TAIT_BRYAN)
)
"""The 24 accepted sequences, 12 intrinsic (uppercase) then 12 extrinsic (lowercase)."""

_AXIS = {"x": 0, "y": 1, "z": 2}
_LOCK_TYPES: list[type] = [np.float64, bool]  # outputs of the blockwise path: angles, locked

def _parse(seq: object) -> tuple[tuple[int, int, int], bool]:
    """Return the axis indices (in the order written) and whether intrinsic."""
    if not isinstance(seq, str) or seq not in SEQUENCES:
        raise ValueError(
            f"seq must be one of the 24 sequences, uppercase = intrinsic, "
            f"lowercase = extrinsic (no mixed case): {', '.join(SEQUENCES)}; got {seq!r}"
        )
    a, b, c = (_AXIS[ch] for ch in seq.lower())
    return (a, b, c), seq.isupper()


def _angles(angles: ArrayLike, degrees: object) -> F64:
    deg = _validate.as_flag(degrees, "degrees")
    a = _validate.as_array(angles, "angles", (3,))
    return np.deg2rad(a) if deg else a


def _warn_locked(locked: NDArray[np.bool_], seq: str, what: str) -> None:
    if np.count_nonzero(locked):
        warnings.warn(
            f"gimbal lock in {int(locked.sum())} of {locked.size} {what}: the "
            f"outer angles of {seq!r} are not unique there, the third angle was set to 0",
            GimbalLockWarning,
            stacklevel=3,
        )


def to_matrix(angles: ArrayLike, seq: str, degrees: bool = False) -> F64:
    r"""Rotation matrices of Euler (intrinsic) or fixed (extrinsic) angles.

    For an intrinsic sequence ``"ABC"`` and angles :math:`(\alpha, \beta,
    \gamma)`, :math:`R = R_A(\alpha) R_B(\beta) R_C(\gamma)` (slides 6 and
    7); for an extrinsic ``"abc"``, :math:`R = R_c(\gamma) R_b(\beta)
    R_a(\alpha)`. The product is formed with quaternions and converted once,
    which is both faster and exact to rounding.

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        The three angles, in the order of ``seq``.
    seq : str
        One of :data:`SEQUENCES`, e.g. ``"ZYZ"``, ``"ZYX"`` or ``"xyz"``.
    degrees : bool
        Angles in degrees instead of radians.

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Raises
    ------
    ValueError
        For an unknown or mixed-case ``seq``, wrong shapes or non-finite angles.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> phi, theta, psi = 0.1, 0.2, 0.3
    >>> R = rl.euler.to_matrix([phi, theta, psi], "ZYX")
    >>> bool(np.allclose(R, rl.so3.rot_z(phi) @ rl.so3.rot_y(theta) @ rl.so3.rot_x(psi)))
    True
    >>> bool(np.allclose(R, rl.euler.to_matrix([psi, theta, phi], "xyz")))  # slide 28
    True
    """
    axes, intrinsic = _parse(seq)
    af = _validate.floats(angles, 3) if degrees is False else None
    if af is not None:
        return _validate.matrix(_e.to_matrix_one(af, axes, intrinsic))
    a = _angles(angles, degrees)
    one = partial(_e.to_matrix_one, axes=axes, intrinsic=intrinsic)
    return _batch.dispatch(one, partial(_e.to_matrix, axes=axes, intrinsic=intrinsic), [a], [1], (3, 3))


def to_quaternion(angles: ArrayLike, seq: str, degrees: bool = False) -> F64:
    r"""Unit quaternions of Euler (intrinsic) or fixed (extrinsic) angles.

    For an intrinsic sequence ``"ABC"``,
    :math:`q = q_A(\alpha)\, q_B(\beta)\, q_C(\gamma)` with the elementary
    quaternions :math:`q_A(\alpha) = (\cos\frac{\alpha}{2}, \sin\frac{\alpha}{2}\,
    e_A)`; for an extrinsic ``"abc"``, :math:`q = q_c(\gamma)\, q_b(\beta)\,
    q_a(\alpha)`. ``to_matrix(angles, seq)`` is the matrix of this quaternion.
    The sign is not canonicalized (``q`` and ``-q`` are the same rotation).

    Parameters
    ----------
    angles : array_like, shape (..., 3)
        The three angles, in the order of ``seq``.
    seq : str
        One of :data:`SEQUENCES`.
    degrees : bool
        Angles in degrees instead of radians.

    Returns
    -------
    ndarray, shape (..., 4)
        Scalar-first unit quaternions.

    Raises
    ------
    ValueError
        For an unknown ``seq``, a non-bool ``degrees``, wrong shapes or non-finite angles.

    References
    ----------
    J. Diebel, "Representing attitude: Euler angles, unit quaternions, and
    rotation vectors", Stanford University, 2006, section 5.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> rl.euler.to_quaternion([90, 0, 0], "ZYX", degrees=True)  # 90 degrees about z
    array([0.70710678, 0.        , 0.        , 0.70710678])
    """
    axes, intrinsic = _parse(seq)
    af = _validate.floats(angles, 3) if degrees is False else None
    if af is not None:
        return np.array(_e.to_quaternion_one(af, axes, intrinsic))
    a = _angles(angles, degrees)
    one = partial(_e.to_quaternion_one, axes=axes, intrinsic=intrinsic)
    return _batch.dispatch(one, partial(_e.to_quaternion, axes=axes, intrinsic=intrinsic), [a], [1], (4,))


def from_matrix(R: ArrayLike, seq: str, degrees: bool = False) -> F64:
    r"""Euler or fixed angles of rotation matrices, for any of the 12 sequences.

    The matrix is converted to a unit quaternion (largest-component
    branching), and the angles are read off the quaternion with the direct
    method of Bernardes & Viollet (2022): for the extrinsic axes
    :math:`(i, j, k)` it forms two pairs :math:`(a, b)`, :math:`(c, d)` of
    quaternion components, and

    .. math::

       \theta_2 = 2\operatorname{atan2}\bigl(\sqrt{c^2+d^2},
       \sqrt{a^2+b^2}\bigr),\quad
       \theta_{1,3} = \operatorname{atan2}(b, a) \mp \operatorname{atan2}(d, c)

    (Tait-Bryan sequences then shift :math:`\theta_2` by :math:`-\pi/2`).
    Every step is an ``atan2`` of exact inputs, so the angles reproduce the
    matrix to rounding everywhere, including the neighbourhood of gimbal
    lock: no threshold larger than rounding is used to detect it.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices, accepted by the rule of
        :func:`rotlib.so3.is_rotation_matrix`: :math:`\max|R^\top R - I| \le
        \max(10^{-9}, 8\varepsilon)` for the input's dtype, and :math:`\det R > 0`.
    seq : str
        One of :data:`SEQUENCES`.
    degrees : bool
        Return degrees instead of radians.

    Returns
    -------
    ndarray, shape (..., 3)
        First and third angles in :math:`(-\pi, \pi]`; the middle angle in
        :math:`[0, \pi]` (proper) or :math:`[-\pi/2, \pi/2]` (Tait-Bryan).
        At gimbal lock the third angle is 0.

    Warns
    -----
    GimbalLockWarning
        Once per call if any matrix is at gimbal lock.

    Raises
    ------
    ValueError
        For an unknown ``seq`` or a matrix that is not a rotation.

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> R = rl.euler.to_matrix([10, 20, 30], "ZYX", degrees=True)
    >>> rl.euler.from_matrix(R, "ZYX", degrees=True)
    array([10., 20., 30.])
    >>> import warnings
    >>> with warnings.catch_warnings(record=True) as caught:
    ...     warnings.simplefilter("always")
    ...     locked = rl.euler.from_matrix(rl.so3.rot_y(np.pi / 2), "ZYX")
    >>> locked, caught[0].category.__name__
    (array([0.        , 1.57079633, 0.        ]), 'GimbalLockWarning')
    """
    axes, intrinsic = _parse(seq)
    deg = _validate.as_flag(degrees, "degrees")
    r = _validate.rotation_floats(R)
    if r is not None:
        one, lock1 = _e.from_matrix_one(r, axes, intrinsic)
        angles, locked = np.array(one), np.array(lock1)
    else:
        Ra = _validate.as_rotation_matrix(R, "R")
        kernels = (partial(_e.from_matrix_one, axes=axes, intrinsic=intrinsic),
                   partial(_e.from_matrix, axes=axes, intrinsic=intrinsic))
        angles, locked = _batch.dispatch_pair(*kernels, [Ra], [2], [(3,), ()], out_dtypes=_LOCK_TYPES)
    _warn_locked(locked, seq, "matrices")
    return np.rad2deg(angles) if deg else angles


def from_quaternion(q: ArrayLike, seq: str, degrees: bool = False) -> F64:
    r"""Euler or fixed angles of quaternions, for any of the 12 sequences.

    The direct method of Bernardes & Viollet (2022), the one
    :func:`from_matrix` uses after converting the matrix: for the extrinsic
    axes :math:`(i, j, k)` two pairs :math:`(a, b)`, :math:`(c, d)` of
    quaternion components give

    .. math::

       \theta_2 = 2\operatorname{atan2}\bigl(\sqrt{c^2+d^2}, \sqrt{a^2+b^2}\bigr),\quad
       \theta_{1,3} = \operatorname{atan2}(b, a) \mp \operatorname{atan2}(d, c)

    It is invariant under the scale and sign of ``q`` (non-unit quaternions
    are fine; a zero quaternion raises).

    Parameters
    ----------
    q : array_like, shape (..., 4)
        Scalar-first quaternions.
    seq : str
        One of :data:`SEQUENCES`.
    degrees : bool
        Return degrees instead of radians.

    Returns
    -------
    ndarray, shape (..., 3)
        The angle ranges and the gimbal-lock rule of :func:`from_matrix`.

    Warns
    -----
    GimbalLockWarning
        Once per call if any quaternion is at gimbal lock.

    Raises
    ------
    ValueError
        For an unknown ``seq``, a zero quaternion, wrong shapes or non-finite values.

    References
    ----------
    E. Bernardes and S. Viollet, PLoS ONE 17(11), 2022.

    Examples
    --------
    >>> import rotlib as rl
    >>> q = rl.euler.to_quaternion([10, 20, 30], "zyz", degrees=True)
    >>> rl.euler.from_quaternion(q, "zyz", degrees=True)
    array([10., 20., 30.])
    """
    axes, intrinsic = _parse(seq)
    deg = _validate.as_flag(degrees, "degrees")
    qf = _validate.floats(q, 4)
    if qf is not None:
        one, lock1 = _e.from_quaternion_one(_validate.unit_quaternion_floats(qf), axes, intrinsic)
        angles, locked = np.array(one), np.array(lock1)
    else:
        qa = _validate.nonzero_quaternion(q, "q")
        kernels = (partial(_e.from_quaternion_one, axes=axes, intrinsic=intrinsic),
                   partial(_e.from_quaternion, axes=axes, intrinsic=intrinsic))
        angles, locked = _batch.dispatch_pair(*kernels, [qa], [1], [(3,), ()], out_dtypes=_LOCK_TYPES)
    _warn_locked(locked, seq, "quaternions")
    return np.rad2deg(angles) if deg else angles


def rates_matrix(angles: ArrayLike, seq: str, frame: str = "space", degrees: bool = False) -> F64:
    r"""Matrix :math:`E(\alpha, \beta, \gamma)` mapping angle rates to angular velocity.

    :math:`\boldsymbol\omega = E\,(\dot\alpha, \dot\beta, \dot\gamma)^\top`.
    For an intrinsic sequence ``"ABC"`` (space frame):

    .. math::

       E = \bigl[\, e_A \;\big|\; R_A(\alpha)\, e_B \;\big|\;
           R_A(\alpha) R_B(\beta)\, e_C \,\bigr]

    and in the body frame :math:`E_b = R^\top E`. Its determinant is
    :math:`\pm\cos\beta` (Tait-Bryan) or :math:`\pm\sin\beta` (proper): it
    vanishes at gimbal lock, where some angular velocities need infinite
    angle rates (slide 9).

    Parameters
    ----------
    angles : array_like, shape (..., 3)
    seq : str
        One of :data:`SEQUENCES`.
    frame : {"space", "body"}
        Express :math:`\boldsymbol\omega` in the fixed (space) frame or the
        rotated (body) frame.
    degrees : bool
        Angles in degrees (the matrix then maps rad/s rates; only the
        angles are converted).

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> import numpy as np, rotlib as rl
    >>> E = rl.euler.rates_matrix([0.3, np.pi / 2, -0.2], "ZYX")
    >>> round(float(abs(np.linalg.det(E))), 12)
    0.0
    """
    axes, intrinsic = _parse(seq)
    _validate.as_choice(frame, "frame", ("space", "body"))
    a = _angles(angles, degrees)
    R = [_so3.elementary(a[..., n], axes[n]) for n in range(3)]
    e = np.eye(3)
    if intrinsic:
        c0 = np.broadcast_to(e[axes[0]], a.shape)
        c1 = R[0][..., :, axes[1]]
        c2 = np.matmul(R[0], R[1])[..., :, axes[2]]
        full = np.matmul(np.matmul(R[0], R[1]), R[2])
    else:
        c2 = np.broadcast_to(e[axes[2]], a.shape)
        c1 = R[2][..., :, axes[1]]
        c0 = np.matmul(R[2], R[1])[..., :, axes[0]]
        full = np.matmul(np.matmul(R[2], R[1]), R[0])
    E = np.stack([c0, c1, c2], axis=-1)
    if frame == "body":
        E = np.matmul(np.swapaxes(full, -1, -2), E)
    return np.ascontiguousarray(E)
