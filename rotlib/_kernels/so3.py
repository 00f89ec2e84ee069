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


def orthonormalize_one(m: list[float]) -> list[float] | None:
    r"""Nearest rotation to one well-conditioned matrix (nine floats) by Newton's polar iteration.

    For :math:`\det M > 0` the nearest rotation is the orthogonal polar factor
    of :math:`M`, the limit of the scaled Newton iteration (Higham 1986)

    .. math:: X_{k+1} = \tfrac12\bigl(\gamma_k X_k + \gamma_k^{-1} X_k^{-\top}\bigr),
              \qquad \gamma_k = \bigl(\lVert X_k^{-1}\rVert_F / \lVert X_k\rVert_F\bigr)^{1/2},

    with :math:`X^{-\top} = \operatorname{cof}(X) / \det X`; it converges
    quadratically (two or three steps for a drifted rotation), and the last
    steps are unscaled. This is the SVD method's result (U V^T) without the
    SVD, in Python floats. Returns None where the SVD must decide: a
    determinant <= 0, or a Frobenius condition number above 1e10 (which
    bounds the 2-norm one, so the rank test of the SVD cannot fail here).
    """
    big = max(abs(x) for x in m)
    if not big > 0.0:
        return None
    e = -math.frexp(big)[1]
    X = [math.ldexp(x, e) for x in m]  # exact scaling: largest entry in [0.5, 1)
    scaled = True
    for _ in range(40):
        a, b, c, d, f, g, h, i, j = X
        C = [f * j - g * i, g * h - d * j, d * i - f * h,
             c * i - b * j, a * j - c * h, b * h - a * i,
             b * g - c * f, c * d - a * g, a * f - b * d]  # cofactors: X^-T = C / det
        det = a * C[0] + b * C[1] + c * C[2]
        if not det > 0.0:
            return None
        nx = math.sqrt(sum(x * x for x in X))
        nc = math.sqrt(sum(x * x for x in C)) / det  # |X^-1|_F
        if nx * nc > 1e10:
            return None
        gam = math.sqrt(nc / nx) if scaled else 1.0
        p, q = 0.5 * gam, 0.5 / (gam * det)
        Y = [p * x + q * y for x, y in zip(X, C, strict=True)]
        delta = max(abs(x - y) for x, y in zip(X, Y, strict=True))
        X = Y
        if delta <= 1e-15:
            return X
        if delta <= 1e-3:  # near the limit, unscaled steps converge quadratically
            scaled = False
    return None


def orthonormalize_polar(M: F64, out: tuple[F64, F64] | None = None) -> tuple[F64, F64]:
    """:func:`orthonormalize_one` on arrays, row for row the same arithmetic; the SVD where it gives up.

    The nine entries of every matrix are rows of a (9, n) array; each matrix
    stops at its own step (converged ones are frozen), so a matrix's result
    does not depend on the others in its batch or block. Matrices that
    :func:`orthonormalize_one` leaves to the SVD (determinant <= 0, Frobenius
    condition above 1e10, no convergence) go through
    :func:`orthonormalize_svd`. The second output is a lower bound of the
    ratio of the smallest to the largest singular value (1 / the Frobenius
    condition number) on the Newton rows, the ratio itself on the SVD rows.
    """
    n = M.size // 9
    M9 = M.reshape(n, 9)
    big = np.abs(M9).max(axis=1) if n else np.zeros(0)
    _, e = np.frexp(big)
    T = np.ascontiguousarray(np.ldexp(M9, -e[:, None]).T)  # exact scaling: largest entry in [0.5, 1)
    fail = ~(big > 0.0)
    done = np.zeros(n, dtype=bool)
    scaled = np.ones(n, dtype=bool)
    ratio: F64 = np.zeros(n)
    C = np.empty((9, n))
    with np.errstate(all="ignore"):  # failed rows compute nonsense, replaced below
        for step in range(40):
            act = ~(done | fail)
            if not act.any():
                break
            a, b, c, d, f, g, h, i, j = T
            np.subtract(f * j, g * i, out=C[0])
            np.subtract(g * h, d * j, out=C[1])
            np.subtract(d * i, f * h, out=C[2])
            np.subtract(c * i, b * j, out=C[3])
            np.subtract(a * j, c * h, out=C[4])
            np.subtract(b * h, a * i, out=C[5])
            np.subtract(b * g, c * f, out=C[6])
            np.subtract(c * d, a * g, out=C[7])
            np.subtract(a * f, b * d, out=C[8])
            det = a * C[0] + b * C[1]
            det += c * C[2]
            fail |= act & ~(det > 0.0)
            nx = np.sqrt(np.add.reduce(T * T, axis=0))
            nc = np.sqrt(np.add.reduce(C * C, axis=0)) / det
            cond = nx * nc
            fail |= act & (cond > 1e10)
            if step == 0:
                ratio = 1.0 / cond
            act &= ~fail
            gam = np.where(scaled, np.sqrt(nc / nx), 1.0)
            Y = (0.5 * gam) * T
            Y += (0.5 / (gam * det)) * C
            delta = np.abs(T - Y).max(axis=0)
            T = np.where(act, Y, T)
            done |= act & (delta <= 1e-15)
            scaled &= ~(act & (delta <= 1e-3))
    Q = np.ascontiguousarray(T.T).reshape(M.shape)
    svd = ~done
    if svd.any():
        Qs, rs = orthonormalize_svd(np.ascontiguousarray(M9[svd]).reshape(-1, 3, 3))
        Q.reshape(n, 3, 3)[svd] = Qs
        ratio[svd] = rs
    ratio = ratio.reshape(M.shape[:-2])
    if out is None:
        return Q, ratio
    out[0][...] = Q
    out[1][...] = ratio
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
