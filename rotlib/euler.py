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

import numpy as np

from . import _single
from ._validation import as_array, blockwise, rotation_input
from .quaternion import _from_matrix_unchecked, _multiply, _to_matrix_unit
from .so3 import _elementary

__all__ = ["SEQUENCES", "GimbalLockWarning", "to_matrix", "from_matrix", "rates_matrix"]


class GimbalLockWarning(UserWarning):
    """Euler angles were extracted at gimbal lock; the third angle was set to 0."""


_PROPER = ("ZYZ", "ZXZ", "XYX", "XZX", "YXY", "YZY")
_TAIT_BRYAN = ("XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX")
SEQUENCES: tuple[str, ...] = (
    _PROPER + _TAIT_BRYAN + tuple(s.lower() for s in _PROPER + _TAIT_BRYAN)
)
"""The 24 accepted sequences, 12 intrinsic (uppercase) then 12 extrinsic (lowercase)."""

_AXIS = {"x": 0, "y": 1, "z": 2}

# Relative size below which a pair of quaternion components counts as zero:
# at gimbal lock exactly, rounding leaves them at ~1e-16. Dropping a pair
# this small changes the rotation by less than about 2e-15 rad.
_LOCK_TOL = 5e-16


def _parse(seq) -> tuple[tuple[int, int, int], bool]:
    """Return the axis indices (in the order written) and whether intrinsic."""
    if not isinstance(seq, str) or seq not in SEQUENCES:
        raise ValueError(
            f"seq must be one of the 24 sequences, uppercase = intrinsic, "
            f"lowercase = extrinsic (no mixed case): {', '.join(SEQUENCES)}; got {seq!r}"
        )
    return tuple(_AXIS[c] for c in seq.lower()), seq.isupper()


def _elementary_quaternion(angle: np.ndarray, axis: int) -> np.ndarray:
    q = np.zeros(angle.shape + (4,))
    q[..., 0] = np.cos(0.5 * angle)
    q[..., 1 + axis] = np.sin(0.5 * angle)
    return q


def _to_quaternion(angles: np.ndarray, axes, intrinsic: bool) -> np.ndarray:
    q = [_elementary_quaternion(angles[..., n], axes[n]) for n in range(3)]
    if intrinsic:  # R = R_a0(t0) R_a1(t1) R_a2(t2)
        return _multiply(_multiply(q[0], q[1]), q[2])
    return _multiply(_multiply(q[2], q[1]), q[0])  # R = R_a2(t2) R_a1(t1) R_a0(t0)


def to_matrix(angles, seq: str, degrees: bool = False) -> np.ndarray:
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
    a = as_array(angles, "angles", (3,))
    if degrees:
        a = np.deg2rad(a)
    if a.ndim == 1:
        return _single.to_matrix(*_single.euler_to_quaternion(a.tolist(), axes, intrinsic))
    kernel = lambda b, out: _to_matrix_unit(_to_quaternion(b, axes, intrinsic), out)  # noqa: E731
    return blockwise(kernel, [a], [1], (3, 3), write_out=True)


def _wrap(x: np.ndarray) -> np.ndarray:
    """Wrap angles in [-2 pi, 2 pi] to (-pi, pi], leaving those in range untouched.

    A single conditional shift by 2 pi is exact where it matters; the usual
    ``remainder`` formula moves angles near -pi by a few ulps.
    """
    return np.where(x > np.pi, x - 2.0 * np.pi, np.where(x <= -np.pi, x + 2.0 * np.pi, x))


def _from_quaternion(q: np.ndarray, axes, intrinsic: bool):
    """Bernardes & Viollet's direct method. Returns (angles, locked mask)."""
    # Work with the equivalent extrinsic sequence: intrinsic "ABC" with
    # angles (t0, t1, t2) is extrinsic "cba" with angles (t2, t1, t0).
    i, j, k = axes[::-1] if intrinsic else axes
    proper = i == k
    if proper:
        k = 3 - i - j
    sign = (i - j) * (j - k) * (k - i) // 2  # Levi-Civita symbol of (i, j, k)
    w, qi, qj, qk = q[..., 0], q[..., 1 + i], q[..., 1 + j], q[..., 1 + k] * sign
    if proper:
        a, b, c, d = w, qi, qj, qk
    else:
        a, b, c, d = w - qj, qi + qk, qj + w, qk - qi
    n_ab = np.hypot(a, b)
    n_cd = np.hypot(c, d)
    middle = 2.0 * np.arctan2(n_cd, n_ab)
    half_sum = np.arctan2(b, a)
    half_diff = np.arctan2(d, c)
    first = half_sum - half_diff  # extrinsic first angle
    third = half_sum + half_diff  # extrinsic third angle
    lock0 = n_cd <= _LOCK_TOL * n_ab  # middle angle 0: only first + third is defined
    lock_pi = n_ab <= _LOCK_TOL * n_cd  # middle angle pi: only third - first is defined
    locked = lock0 | lock_pi
    if locked.any():
        # The returned third angle is zeroed: that is the extrinsic first
        # angle for an intrinsic sequence, the extrinsic third otherwise.
        if intrinsic:
            first = np.where(locked, 0.0, first)
            third = np.where(lock0, 2.0 * half_sum, np.where(lock_pi, 2.0 * half_diff, third))
        else:
            third = np.where(locked, 0.0, third)
            first = np.where(lock0, 2.0 * half_sum, np.where(lock_pi, -2.0 * half_diff, first))
    if not proper:
        third = third * sign
        middle = middle - 0.5 * np.pi
    out = np.empty(q.shape[:-1] + (3,))
    out[..., 0] = _wrap(first)
    out[..., 1] = middle
    out[..., 2] = _wrap(third)
    if intrinsic:
        out = out[..., ::-1]
    return out, locked


def from_matrix(R, seq: str, degrees: bool = False) -> np.ndarray:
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
        Rotation matrices.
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
    single, R = rotation_input(R, "R")
    if single is not None:
        q = _single.from_matrix(single)
        angles, locked = _single.euler_from_quaternion(q, axes, intrinsic, _LOCK_TOL)
        angles, locked = np.array(angles), np.array(locked)
    else:
        kernel = lambda b: _from_quaternion(_from_matrix_unchecked(b), axes, intrinsic)  # noqa: E731
        angles, locked = blockwise(kernel, [R], [2], [(3,), ()])
    if locked.any():
        warnings.warn(
            f"gimbal lock in {int(locked.sum())} of {locked.size} matrices: the "
            f"outer angles of {seq!r} are not unique there, the third angle was set to 0",
            GimbalLockWarning,
            stacklevel=2,
        )
    return np.rad2deg(angles) if degrees else angles


def rates_matrix(angles, seq: str, frame: str = "space", degrees: bool = False) -> np.ndarray:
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
    if frame not in ("space", "body"):
        raise ValueError(f"frame must be 'space' or 'body', got {frame!r}")
    a = as_array(angles, "angles", (3,))
    if degrees:
        a = np.deg2rad(a)
    R = [_elementary(a[..., n], axes[n]) for n in range(3)]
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
    return E
