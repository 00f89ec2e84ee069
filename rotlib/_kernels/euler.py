"""Euler-angle kernels: angles <-> quaternion for the 12 axis sequences (both conventions).

``axes`` are the axis indices (0, 1, 2 for x, y, z) in the order written;
``intrinsic`` is True for uppercase sequences. Every sequence goes through
the quaternion: three elementary half-angle quaternions multiplied one way,
and Bernardes & Viollet's direct method the other way.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .. import _numerics
from . import quaternion as _q

F64 = NDArray[np.float64]

LOCK_TOL = 5e-16
"""Relative size below which a pair of quaternion components counts as zero.

At gimbal lock exactly, rounding leaves them at ~1e-16. Dropping a pair this
small changes the rotation by less than about 2e-15 rad."""


def to_quaternion_one(angles: list[float], axes: tuple[int, int, int], intrinsic: bool) -> list[float]:
    qs = []
    for angle, axis in zip(angles, axes, strict=True):
        c, s = _numerics.half_sincos_float(angle)
        e = [c, 0.0, 0.0, 0.0]
        e[1 + axis] = s
        qs.append(e)
    if intrinsic:  # R = R_a0(t0) R_a1(t1) R_a2(t2)
        return _q.multiply_one(_q.multiply_one(qs[0], qs[1]), qs[2])
    return _q.multiply_one(_q.multiply_one(qs[2], qs[1]), qs[0])


def to_quaternion(
    angles: F64, axes: tuple[int, int, int], intrinsic: bool, out: F64 | None = None
) -> F64:
    c, s = _numerics.half_sincos(angles)
    e = np.zeros((3,) + angles.shape[:-1] + (4,))
    for n in range(3):
        e[n, ..., 0] = c[..., n]
        e[n, ..., 1 + axes[n]] = s[..., n]
    if intrinsic:
        return _q.multiply(_q.multiply(e[0], e[1]), e[2], out)
    return _q.multiply(_q.multiply(e[2], e[1]), e[0], out)


def _wrap_one(x: float) -> float:
    return x - 2.0 * math.pi if x > math.pi else (x + 2.0 * math.pi if x <= -math.pi else x)


def _wrap(x: F64) -> F64:
    """Wrap angles in [-2 pi, 2 pi] to (-pi, pi] in place, leaving those in range untouched.

    A single conditional shift by 2 pi is exact where it matters; the usual
    ``remainder`` formula moves angles near -pi by a few ulps.
    """
    x = np.asarray(x)
    np.subtract(x, 2.0 * np.pi, out=x, where=x > np.pi)
    np.add(x, 2.0 * np.pi, out=x, where=x <= -np.pi)
    return x


def _pairs(axes: tuple[int, int, int], intrinsic: bool) -> tuple[int, int, int, bool, int]:
    # Work with the equivalent extrinsic sequence: intrinsic "ABC" with
    # angles (t0, t1, t2) is extrinsic "cba" with angles (t2, t1, t0).
    i, j, k = axes[::-1] if intrinsic else axes
    proper = i == k
    if proper:
        k = 3 - i - j
    sign = (i - j) * (j - k) * (k - i) // 2  # Levi-Civita symbol of (i, j, k)
    return i, j, k, proper, sign


def from_quaternion_one(
    q: list[float], axes: tuple[int, int, int], intrinsic: bool
) -> tuple[list[float], bool]:
    """Bernardes & Viollet's direct method for one quaternion (any non-zero scale)."""
    i, j, k, proper, sign = _pairs(axes, intrinsic)
    w, qi, qj, qk = q[0], q[1 + i], q[1 + j], q[1 + k] * sign
    if proper:
        a, b, c, d = w, qi, qj, qk
    else:
        a, b, c, d = w - qj, qi + qk, qj + w, qk - qi
    n_ab, n_cd = math.hypot(a, b), math.hypot(c, d)
    middle = 2.0 * math.atan2(n_cd, n_ab)
    half_sum, half_diff = math.atan2(b, a), math.atan2(d, c)
    first, third = half_sum - half_diff, half_sum + half_diff
    lock0 = n_cd <= LOCK_TOL * n_ab
    lock_pi = n_ab <= LOCK_TOL * n_cd
    if lock0 or lock_pi:
        if intrinsic:
            first = 0.0
            third = 2.0 * half_sum if lock0 else 2.0 * half_diff
        else:
            third = 0.0
            first = 2.0 * half_sum if lock0 else -2.0 * half_diff
    if not proper:
        third = third * sign
        middle = middle - 0.5 * math.pi
    out = [_wrap_one(first), middle, _wrap_one(third)]
    return (out[::-1] if intrinsic else out), (lock0 or lock_pi)


def from_quaternion(
    q: F64, axes: tuple[int, int, int], intrinsic: bool, out: tuple[F64, F64] | None = None
) -> tuple[F64, F64]:
    """Bernardes & Viollet's direct method. Returns (angles, locked mask)."""
    i, j, k, proper, sign = _pairs(axes, intrinsic)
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
    lock0 = n_cd <= LOCK_TOL * n_ab  # middle angle 0: only first + third is defined
    lock_pi = n_ab <= LOCK_TOL * n_cd  # middle angle pi: only third - first is defined
    locked = lock0 | lock_pi
    if np.count_nonzero(locked):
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
    if out is None:
        angles, lock = np.empty(q.shape[:-1] + (3,)), np.empty(q.shape[:-1], dtype=bool)
    else:
        angles, lock = out
    lo, hi = (2, 0) if intrinsic else (0, 2)  # written straight into place: C-contiguous
    angles[..., lo] = _wrap(first)
    angles[..., 1] = middle
    angles[..., hi] = _wrap(third)
    lock[...] = locked
    return angles, lock


def to_matrix_one(angles: list[float], axes: tuple[int, int, int], intrinsic: bool) -> list[float]:
    return _q.to_matrix_one(to_quaternion_one(angles, axes, intrinsic))


def to_matrix(angles: F64, axes: tuple[int, int, int], intrinsic: bool, out: F64 | None = None) -> F64:
    return _q.to_matrix(to_quaternion(angles, axes, intrinsic), out)


def from_matrix_one(
    r: list[float], axes: tuple[int, int, int], intrinsic: bool
) -> tuple[list[float], bool]:
    return from_quaternion_one(_q.from_matrix_one(r), axes, intrinsic)


def from_matrix(
    R: F64, axes: tuple[int, int, int], intrinsic: bool, out: tuple[F64, F64] | None = None
) -> tuple[F64, F64]:
    return from_quaternion(_q.from_matrix(R), axes, intrinsic, out)
