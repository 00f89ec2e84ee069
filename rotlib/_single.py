"""One rotation at a time, in Python floats: the fast path for unbatched calls.

A NumPy call costs about a microsecond even on four numbers, and the
vectorized kernels make dozens of them; for a single rotation the same
formulas in plain Python floats (``math``) are several times faster. Every
function here mirrors a vectorized kernel of the same name in its module
(same formulas, same branches), so results agree with the batched path to
within an ulp (libm and NumPy's SIMD ``sin``/``atan2`` may round
differently). Inputs are already validated float64 values; anything unusual
(a zero or extreme-scale quaternion, a matrix that fails the rotation test)
is sent back to the vectorized path, which raises or rescales with the
usual messages.
"""

from __future__ import annotations

import math

import numpy as np


def unit_quaternion(q):
    """Normalize four floats; None when the norm is zero or extreme (use the vector path)."""
    w, x, y, z = q
    n = math.sqrt(w * w + x * x + y * y + z * z)
    if not 1e-150 < n < 1e150:
        return None
    return [w / n, x / n, y / n, z / n]


def to_matrix(w, x, y, z) -> np.ndarray:
    """Matrix of a unit quaternion (quaternion._to_matrix_unit)."""
    x2, y2, z2 = x + x, y + y, z + z
    xx, yy, zz = x * x2, y * y2, z * z2
    xy, xz, yz = x * y2, x * z2, y * z2
    wx, wy, wz = w * x2, w * y2, w * z2
    return np.array(
        [
            [1.0 - (yy + zz), xy - wz, xz + wy],
            [xy + wz, 1.0 - (xx + zz), yz - wx],
            [xz - wy, yz + wx, 1.0 - (xx + yy)],
        ]
    )


def is_rotation(r, atol: float) -> bool:
    """The test of _validation.as_rotation_matrix on nine floats (row-major)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    err = max(
        abs(r00 * r00 + r10 * r10 + r20 * r20 - 1.0),
        abs(r01 * r01 + r11 * r11 + r21 * r21 - 1.0),
        abs(r02 * r02 + r12 * r12 + r22 * r22 - 1.0),
        abs(r00 * r01 + r10 * r11 + r20 * r21),
        abs(r00 * r02 + r10 * r12 + r20 * r22),
        abs(r01 * r02 + r11 * r12 + r21 * r22),
    )
    det = r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20) + r02 * (r10 * r21 - r11 * r20)
    return err <= atol and det >= 0


def from_matrix(r) -> list:
    """Canonical unit quaternion of nine floats (quaternion._from_matrix_unchecked)."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    tr = r00 + r11 + r22
    m = 1.0 - tr
    diag = (1.0 + tr, m + 2.0 * r00, m + 2.0 * r11, m + 2.0 * r22)
    pivot = diag.index(max(diag))
    if pivot == 0:
        q = [diag[0], r21 - r12, r02 - r20, r10 - r01]
    elif pivot == 1:
        q = [r21 - r12, diag[1], r10 + r01, r20 + r02]
    elif pivot == 2:
        q = [r02 - r20, r10 + r01, diag[2], r21 + r12]
    else:
        q = [r10 - r01, r20 + r02, r21 + r12, diag[3]]
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    q = [c / n for c in q]
    key = next((c for c in q if c != 0.0), 1.0)
    return [-c for c in q] if key < 0 else q


def from_rotvec(x, y, z) -> list:
    """Quaternion of a rotation vector (quaternion._from_rotvec)."""
    theta = math.sqrt(x * x + y * y + z * z)
    if theta < 1e-150:
        return None  # tiny: the vector path avoids underflow in the norm
    half = 0.5 * theta
    ratio = math.sin(half) / theta
    return [math.cos(half), x * ratio, y * ratio, z * ratio]


def to_rotvec(q) -> list | None:
    """Rotation vector of a unit quaternion (quaternion._to_rotvec_unit)."""
    w, x, y, z = q
    if w < 0:
        w, x, y, z = -w, -x, -y, -z
    s = math.sqrt(x * x + y * y + z * z)
    if 0 < s < 1e-150:
        return None  # subnormal vector part: the vector path rescales
    angle = 2.0 * math.atan2(s, w)
    ratio = angle / s if s > 0 else 2.0 / w
    return [x * ratio, y * ratio, z * ratio]


def rotate(q, v) -> np.ndarray:
    """v' = v + w t + u x t with t = 2 u x v (quaternion._rotate_unit)."""
    w, ux, uy, uz = q
    vx, vy, vz = v
    tx = 2.0 * (uy * vz - uz * vy)
    ty = 2.0 * (uz * vx - ux * vz)
    tz = 2.0 * (ux * vy - uy * vx)
    return np.array(
        [
            vx + w * tx + (uy * tz - uz * ty),
            vy + w * ty + (uz * tx - ux * tz),
            vz + w * tz + (ux * ty - uy * tx),
        ]
    )


def _multiply(p, q):
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return [
        pw * qw - px * qx - py * qy - pz * qz,
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
    ]


def euler_to_quaternion(angles, axes, intrinsic: bool) -> list:
    """euler._to_quaternion for one triple."""
    qs = []
    for angle, axis in zip(angles, axes, strict=True):
        e = [math.cos(0.5 * angle), 0.0, 0.0, 0.0]
        e[1 + axis] = math.sin(0.5 * angle)
        qs.append(e)
    if intrinsic:
        return _multiply(_multiply(qs[0], qs[1]), qs[2])
    return _multiply(_multiply(qs[2], qs[1]), qs[0])


def _wrap(x: float) -> float:
    return x - 2.0 * math.pi if x > math.pi else (x + 2.0 * math.pi if x <= -math.pi else x)


def euler_from_quaternion(q, axes, intrinsic: bool, lock_tol: float):
    """euler._from_quaternion for one quaternion: (angles, locked)."""
    i, j, k = axes[::-1] if intrinsic else axes
    proper = i == k
    if proper:
        k = 3 - i - j
    sign = (i - j) * (j - k) * (k - i) // 2
    w, qi, qj, qk = q[0], q[1 + i], q[1 + j], q[1 + k] * sign
    if proper:
        a, b, c, d = w, qi, qj, qk
    else:
        a, b, c, d = w - qj, qi + qk, qj + w, qk - qi
    n_ab, n_cd = math.hypot(a, b), math.hypot(c, d)
    middle = 2.0 * math.atan2(n_cd, n_ab)
    half_sum, half_diff = math.atan2(b, a), math.atan2(d, c)
    first, third = half_sum - half_diff, half_sum + half_diff
    lock0 = n_cd <= lock_tol * n_ab
    lock_pi = n_ab <= lock_tol * n_cd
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
    out = [_wrap(first), middle, _wrap(third)]
    return (out[::-1] if intrinsic else out), (lock0 or lock_pi)
