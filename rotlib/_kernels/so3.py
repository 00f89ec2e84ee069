"""Rotation-matrix kernels: elementary rotations, hat and vee, angles, orthonormalization."""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from .. import _numerics

F64 = NDArray[np.float64]


def elementary_one(angle: float, axis: int) -> list[float]:
    k = round(angle / _numerics.HALF_PI)
    if k * _numerics.HALF_PI == angle and abs(k) <= 8:
        c, s = ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[k % 4]
    else:
        c, s = math.cos(angle), math.sin(angle)
    R = [0.0] * 9
    i, j = (axis + 1) % 3, (axis + 2) % 3
    R[4 * axis] = 1.0
    R[4 * i] = c
    R[4 * j] = c
    R[3 * i + j] = -s
    R[3 * j + i] = s
    return R


def elementary(angle: F64, axis: int, out: F64 | None = None) -> F64:
    """Rotation matrices about axis 0, 1 or 2, exact at float multiples of pi/2."""
    c, s = _numerics.sincos(angle)
    R = np.zeros(angle.shape + (3, 3)) if out is None else out
    if out is not None:
        R[...] = 0.0
    i, j = (axis + 1) % 3, (axis + 2) % 3
    R[..., axis, axis] = 1.0
    R[..., i, i] = c
    R[..., j, j] = c
    R[..., i, j] = -s
    R[..., j, i] = s
    return R


def hat(v: F64) -> F64:
    S = np.zeros(v.shape[:-1] + (3, 3))
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    S[..., 0, 1] = -z
    S[..., 0, 2] = y
    S[..., 1, 0] = z
    S[..., 1, 2] = -x
    S[..., 2, 0] = -y
    S[..., 2, 1] = x
    return S


def _half_difference(a: F64, b: F64) -> F64:
    """(a - b) / 2 without overflow near the float limit, exact for subnormals."""
    with np.errstate(over="ignore"):
        d = np.asarray(0.5 * (a - b))
    bad = ~np.isfinite(d)
    if bad.any():
        d[bad] = (0.5 * a - 0.5 * b)[bad]
    return d


def vee(S: F64) -> F64:
    out = np.empty(S.shape[:-2] + (3,))
    out[..., 0] = _half_difference(S[..., 2, 1], S[..., 1, 2])
    out[..., 1] = _half_difference(S[..., 0, 2], S[..., 2, 0])
    out[..., 2] = _half_difference(S[..., 1, 0], S[..., 0, 1])
    return out


def relative_angle_one(r1: list[float], r2: list[float]) -> float:
    """:func:`relative_angle` for two row-major matrices of nine floats."""
    a00, a01, a02, a10, a11, a12, a20, a21, a22 = r1
    b00, b01, b02, b10, b11, b12, b20, b21, b22 = r2
    d00 = a00 * b00 + a10 * b10 + a20 * b20
    d11 = a01 * b01 + a11 * b11 + a21 * b21
    d22 = a02 * b02 + a12 * b12 + a22 * b22
    d21 = a02 * b01 + a12 * b11 + a22 * b21
    d12 = a01 * b02 + a11 * b12 + a21 * b22
    d02 = a00 * b02 + a10 * b12 + a20 * b22
    d20 = a02 * b00 + a12 * b10 + a22 * b20
    d10 = a01 * b00 + a11 * b10 + a21 * b20
    d01 = a00 * b01 + a10 * b11 + a20 * b21
    c = 0.5 * (d00 + d11 + d22 - 1.0)
    s = 0.5 * math.sqrt((d21 - d12) ** 2 + (d02 - d20) ** 2 + (d10 - d01) ** 2)
    return math.atan2(s, c)


def relative_angle(R1: F64, R2: F64, out: F64 | None = None) -> F64:
    """Angle of R1^T R2 by atan2(sin, cos), exact near 0 and pi, without forming the product.

    With D = R1^T R2: tr D = sum of R1 * R2 entrywise, and D - D^T from the
    column cross products, D_ij = c1_i . c2_j.
    """
    a0, a1, a2 = R1[..., :, 0], R1[..., :, 1], R1[..., :, 2]
    b0, b1, b2 = R2[..., :, 0], R2[..., :, 1], R2[..., :, 2]

    def dot(u: F64, v: F64) -> F64:
        return np.asarray(_numerics.dot(u, v))

    c = 0.5 * (dot(a0, b0) + dot(a1, b1) + dot(a2, b2) - 1.0)
    sx = dot(a2, b1) - dot(a1, b2)
    sy = dot(a0, b2) - dot(a2, b0)
    sz = dot(a1, b0) - dot(a0, b1)
    s = 0.5 * np.sqrt(sx * sx + sy * sy + sz * sz)
    if out is None:
        return np.asarray(np.arctan2(s, c))
    np.arctan2(s, c, out=out)
    return out


def orthonormalize_svd(M: F64, out: tuple[F64, F64] | None = None) -> tuple[F64, F64]:
    """Nearest rotations (Higham 1989) and the ratio of the smallest to the largest singular value.

    Each matrix is first scaled exactly by a power of two, so any scale works alike.
    """
    M = M * _numerics.matrix_scale(M)[..., None, None]
    U, sv, Vt = np.linalg.svd(M)
    d = np.sign(_numerics.det3(U) * _numerics.det3(Vt))
    d = np.where(d == 0, 1.0, d)
    U[..., :, 2] *= d[..., None]
    Q = np.matmul(U, Vt)
    # LAPACK's factors are orthogonal to a few ulps only (~4e-15 here); one
    # Newton-Schulz step, Q <- Q (3 I - Q^T Q) / 2, brings that to ~1e-16.
    Q = 1.5 * Q - 0.5 * np.matmul(Q, np.matmul(np.swapaxes(Q, -1, -2), Q))
    ratio = np.divide(sv[..., 2], sv[..., 0], out=np.zeros(sv.shape[:-1]), where=sv[..., 0] > 0)
    if out is None:
        return np.ascontiguousarray(Q), ratio
    out[0][...] = Q
    out[1][...] = ratio
    return out


def orthonormalize_gram_schmidt(M: F64, out: tuple[F64, F64] | None = None) -> tuple[F64, F64]:
    """Gram-Schmidt on the first two columns, and |y_perp| / |y| (-1 for a zero first column)."""
    M = M * _numerics.matrix_scale(M)[..., None, None]
    x, nx = _numerics.unit_rows(np.ascontiguousarray(M[..., :, 0]))
    y0 = np.ascontiguousarray(M[..., :, 1])
    y = y0 - _numerics.dot(x, y0)[..., None] * x
    yu, ny = _numerics.unit_rows(y)
    z = np.cross(x, yu)
    n0 = _numerics.norm(y0)
    ratio = np.where(nx > 0, np.divide(ny, n0, out=np.zeros(ny.shape), where=n0 > 0), -1.0)
    Q = np.stack([x, yu, z], axis=-1)
    if out is None:
        return Q, ratio
    out[0][...] = Q
    out[1][...] = ratio
    return out
