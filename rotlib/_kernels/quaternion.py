r"""Quaternion kernels: products, matrices, rotation vectors, rotating vectors.

Scalar-first ``(w, x, y, z)``, Hamilton product. Each array kernel has its
Python-float twin ``*_one`` right beside it (same formula, same branches).
"""

from __future__ import annotations

import contextlib
import math

import numpy as np
from numpy.typing import NDArray

from .. import _numerics

F64 = NDArray[np.float64]


# ---------------------------------------------------------------------------
# Hamilton product
# ---------------------------------------------------------------------------


def multiply_one(p: list[float], q: list[float]) -> list[float]:
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return [
        pw * qw - px * qx - py * qy - pz * qz,
        pw * qx + px * qw + py * qz - pz * qy,
        pw * qy - px * qz + py * qw + pz * qx,
        pw * qz + px * qy - py * qx + pz * qw,
    ]


def multiply(p: F64, q: F64, out: F64 | None = None) -> F64:
    pw, px, py, pz = p[..., 0], p[..., 1], p[..., 2], p[..., 3]
    qw, qx, qy, qz = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    r = np.empty(_numerics.batch_shape(p.shape, q.shape)) if out is None else out
    r[..., 0] = pw * qw - px * qx - py * qy - pz * qz
    r[..., 1] = pw * qx + px * qw + py * qz - pz * qy
    r[..., 2] = pw * qy - px * qz + py * qw + pz * qx
    r[..., 3] = pw * qz + px * qy - py * qx + pz * qw
    return r


# ---------------------------------------------------------------------------
# Sign of the double cover
# ---------------------------------------------------------------------------


def canonical_one(q: list[float]) -> list[float]:
    """w > 0, or w == 0 and the first non-zero of x, y, z > 0."""
    key = next((c for c in q if c != 0.0), 1.0)
    return [0.0 - c for c in q] if key < 0 else q  # 0.0 - c: no negative zeros


def canonical(q: F64) -> F64:
    key = q[..., 0]
    for i in (1, 2, 3):
        key = np.where(key == 0, q[..., i], key)
    return np.where((key < 0)[..., None], 0.0 - q, q)  # 0.0 - q: no negative zeros


# ---------------------------------------------------------------------------
# Quaternion -> matrix, with the normalization folded in
# ---------------------------------------------------------------------------

def to_matrix_one(q: list[float], check: bool = False) -> list[float]:
    r"""Row-major matrix of a non-zero quaternion of moderate scale (not necessarily unit).

    .. math:: R = I + s \begin{pmatrix} -(y^2 + z^2) & xy - wz & xz + wy \\
              xy + wz & -(x^2 + z^2) & yz - wx \\ xz - wy & yz + wx & -(x^2 + y^2)
              \end{pmatrix}, \qquad s = \frac{2}{w^2 + x^2 + y^2 + z^2}

    The normalization folds into the one factor :math:`s`; with
    :math:`n^2 = (w^2 + x^2) + (y^2 + z^2)` summed in that order, exact
    quarter turns (components equal in magnitude) give exact zeros and ones.
    ``check``: the input is unvalidated; raise OutOfRange unless Q_LO <= n^2 <= Q_HI.
    """
    w, x, y, z = q
    n2 = (w * w + x * x) + (y * y + z * z)
    if check and not _numerics.Q_LO <= n2 <= _numerics.Q_HI:  # NaN and inf fail too
        raise _numerics.OutOfRange
    s = 2.0 / n2
    xs, ys, zs = x * s, y * s, z * s
    wx, wy, wz = w * xs, w * ys, w * zs
    xx, xy, xz = x * xs, x * ys, x * zs
    yy, yz, zz = y * ys, y * zs, z * zs
    return [
        1.0 - (yy + zz), xy - wz, xz + wy,
        xy + wz, 1.0 - (xx + zz), yz - wx,
        xz - wy, yz + wx, 1.0 - (xx + yy),
    ]


def to_matrix(q: F64, out: F64 | None = None, check: bool = False) -> F64:
    """:func:`to_matrix_one` on arrays: (..., 4) non-zero quaternions of moderate scale.

    ``check``: as :func:`to_matrix_one`, on the squared norms the kernel computes anyway.
    """
    n = q.size // 4
    if out is None:
        out = np.empty(q.shape[:-1] + (3, 3))
    matrix_rows(q.reshape(n, 4).T, out.reshape(n, 9), check=check)
    return out


# Few rows: fewer NumPy calls. With c = (w, x, y, z, -w), M[i, j] = c_i * (s c_{j+1})
# flattened to 15 rows (0 wx 1 wy 2 wz 3 xx 4 xy 5 xz 6 yx 7 yy 8 yz 9 zx 10 zy 11 zz
# 12 -wx 13 -wy 14 -wz), entry k of R (row-major) is M[_A[k]] + M[_B[k]] (1 - that on
# the diagonal): the sign of a - b sits in the gathered -w row, since a + (-b) is a - b.
_A = np.array([7, 4, 5, 4, 3, 8, 5, 8, 3])
_B = np.array([11, 14, 1, 2, 11, 12, 13, 0, 7])
_AB = np.concatenate([_A, _B])
_AB_ROW, _AB_COL = _AB // 3, _AB % 3
FEW = 512
"""Up to this many rows :func:`matrix_rows` gathers (fewer calls); above, it computes row by row."""


def matrix_rows(c: F64, out: F64, check: bool = False) -> F64:
    """:func:`to_matrix_one` on component rows: ``c`` is (4, n) (rows w, x, y, z), ``out`` (n, 9).

    Up to :data:`FEW` rows, a dozen NumPy calls with one gather; above, the
    row-by-row form below, which moves less memory.

    The same arithmetic in the same order as :func:`to_matrix_one`, on whole
    contiguous rows (the fast layout for NumPy): the nine products, then the
    nine entries as rows of one buffer, which reaches ``out`` in one
    transposed copy (writing each entry into its strided column of ``out``
    costs more than that copy).
    """
    n = c.shape[1]
    if n <= FEW:
        return _matrix_rows_few(c, out, check)
    c = np.ascontiguousarray(c)
    buf = np.empty((19, n))
    t, p = buf[:9], buf[9:]  # t: the entries, row-major; p: scratch
    s = _two_over_sq_norms(c, p[:4], p[4], check)
    cs = np.multiply(c[1:], s, out=p[1:4])  # x s, y s, z s
    wv = np.multiply(c[0], cs, out=p[4:7])  # wx, wy, wz
    d = np.multiply(c[1:], cs, out=p[7:10])  # xx, yy, zz
    xy = np.multiply(c[1], cs[1], out=p[0])
    np.subtract(xy, wv[2], out=t[1])
    np.add(xy, wv[2], out=t[3])
    xz = np.multiply(c[1], cs[2], out=p[0])
    np.add(xz, wv[1], out=t[2])
    np.subtract(xz, wv[1], out=t[6])
    yz = np.multiply(c[2], cs[2], out=p[0])
    np.subtract(yz, wv[0], out=t[5])
    np.add(yz, wv[0], out=t[7])
    diag = t[0::4]
    np.add(d[1], d[2], out=diag[0])
    np.add(d[0], d[2], out=diag[1])
    np.add(d[0], d[1], out=diag[2])
    np.subtract(1.0, diag, out=diag)
    out.T[...] = t
    return out


def _two_over_sq_norms(c: F64, sq: F64, s: F64, check: bool) -> F64:
    """``s = 2 / ((w^2 + x^2) + (y^2 + z^2))`` for the (4, n) rows ``c``, in ``s``; ``sq`` (4, n) is scratch.

    ``check``: raise OutOfRange unless every squared norm is in [Q_LO, Q_HI] (NaN fails too).
    """
    with np.errstate(over="ignore", under="ignore", invalid="ignore") if check else _NO_CONTEXT:
        np.multiply(c, c, out=sq)
        np.add(sq[0], sq[1], out=s)
        s += np.add(sq[2], sq[3], out=sq[2])
    if check and s.size:
        if not (np.minimum.reduce(s) >= _numerics.Q_LO and np.maximum.reduce(s) <= _numerics.Q_HI):
            raise _numerics.OutOfRange
    return np.divide(2.0, s, out=s)


_NO_CONTEXT = contextlib.nullcontext()


def _matrix_rows_few(c: F64, out: F64, check: bool = False) -> F64:
    n = c.shape[1]
    ce = np.empty((5, n))
    ce[:4] = c
    np.negative(c[0], out=ce[4])
    s = _two_over_sq_norms(ce[:4], np.empty((4, n)), np.empty(n), check)
    cs = ce[1:4] * s
    T = ce.take(_AB_ROW, axis=0)  # the 18 products M[_AB] = c_i * (s c_j), gathered
    T *= cs.take(_AB_COL, axis=0)  # from the factors (cheaper than all 15, then a gather)
    t = np.add(T[:9], T[9:], out=T[:9])
    d = T[0:9:4]
    np.subtract(1.0, d, out=d)
    out.T[...] = t
    return out


# ---------------------------------------------------------------------------
# Matrix -> quaternion (Shepperd's largest pivot)
# ---------------------------------------------------------------------------


def from_matrix_one(r: list[float]) -> list[float]:
    """Canonical unit quaternion of a row-major rotation matrix (nine floats)."""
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
    return canonical_one([c / n for c in q])


# K = 4 q q^T is linear in R: entry (i, j) of K is values[..., _K_INDEX[i, j]] below.
_K_INDEX = np.array([[0, 4, 5, 6], [4, 1, 7, 8], [5, 7, 2, 9], [6, 8, 9, 3]])


def from_matrix(R: F64, out: F64 | None = None) -> F64:
    """Largest-component (Shepperd) conversion; canonical unit quaternions.

    The four squares 4w^2 = 1 + tr, 4x^2 = 1 - tr + 2 R_00, ... are the
    diagonal of K = 4 q q^T, whose off-diagonal entries are sums and
    differences of R's off-diagonal entries. The row of K at its largest
    diagonal entry is proportional to q with the largest possible pivot:
    every component keeps full precision.
    """
    d0, d1, d2 = R[..., 0, 0], R[..., 1, 1], R[..., 2, 2]
    tr = d0 + d1 + d2
    m = 1.0 - tr
    values = np.empty(R.shape[:-2] + (10,))
    np.add(1.0, tr, out=values[..., 0])
    values[..., 1] = m + 2.0 * d0
    values[..., 2] = m + 2.0 * d1
    values[..., 3] = m + 2.0 * d2
    np.subtract(R[..., 2, 1], R[..., 1, 2], out=values[..., 4])
    np.subtract(R[..., 0, 2], R[..., 2, 0], out=values[..., 5])
    np.subtract(R[..., 1, 0], R[..., 0, 1], out=values[..., 6])
    np.add(R[..., 1, 0], R[..., 0, 1], out=values[..., 7])
    np.add(R[..., 2, 0], R[..., 0, 2], out=values[..., 8])
    np.add(R[..., 2, 1], R[..., 1, 2], out=values[..., 9])
    pivot = values[..., :4].argmax(axis=-1)
    flat = values.reshape(-1, 10)
    rows = _K_INDEX[pivot.reshape(-1)]
    rows += np.arange(0, flat.size, 10)[:, None]  # flat indices of the pivot row of K
    q = flat.ravel().take(rows).reshape(values.shape[:-1] + (4,))
    q /= np.sqrt(_numerics.sq_norm(q))[..., None]
    w = q[..., 0]
    if np.count_nonzero(w == 0):
        res = canonical(q)
    else:  # the sign of w decides alone
        res = np.where((w < 0)[..., None], 0.0 - q, q)
    if out is not None:
        out[...] = res
        return out
    return res


# ---------------------------------------------------------------------------
# Rotating vectors
# ---------------------------------------------------------------------------


def rotate_one(q: list[float], v: list[float], check: bool = False) -> list[float]:
    """v' = v + s (w t + u x t) with t = u x v and s = 2 / |q|^2 (see :func:`rotate`), non-zero ``q``.

    ``check``: the input is unvalidated; raise OutOfRange unless Q_LO <= |q|^2 <= Q_HI.
    """
    w, ux, uy, uz = q
    n2 = (w * w + ux * ux) + (uy * uy + uz * uz)
    if not _numerics.Q_LO <= n2 <= _numerics.Q_HI:  # NaN and inf fail too
        if check:
            raise _numerics.OutOfRange
        w, ux, uy, uz = _numerics.unit_floats(q) or q
        n2 = (w * w + ux * ux) + (uy * uy + uz * uz)
    s = 2.0 / n2
    vx, vy, vz = v
    tx = uy * vz - uz * vy
    ty = uz * vx - ux * vz
    tz = ux * vy - uy * vx
    return [
        vx + (w * tx + (uy * tz - uz * ty)) * s,
        vy + (w * ty + (uz * tx - ux * tz)) * s,
        vz + (w * tz + (ux * ty - uy * tx)) * s,
    ]


def rotate(q: F64, v: F64, out: F64 | None = None, check: bool = False) -> F64:
    r""":func:`rotate_one` on arrays, with the normalization folded into one factor.

    For a non-zero :math:`q = (w, \mathbf u)` and :math:`s = 2 / \lVert q\rVert^2`,

    .. math:: \mathbf v' = \mathbf v + s\,\bigl(w\,\mathbf t + \mathbf u \times \mathbf t\bigr),
              \qquad \mathbf t = \mathbf u \times \mathbf v,

    :func:`rotate_one`'s formula for the unit quaternion :math:`q / \lVert q\rVert`
    (both terms are quadratic in q), without dividing q. Squared norms outside
    [Q_LO, Q_HI] (tiny, huge, zero or non-finite q) raise OutOfRange when
    ``check`` is set, and are normalized first, exactly scaled, otherwise.
    """
    n2 = _numerics.sq_norm(q)
    lo, hi = (np.minimum.reduce(n2, axis=None), np.maximum.reduce(n2, axis=None)) if n2.size else (1.0, 1.0)
    if not (lo >= _numerics.Q_LO and hi <= _numerics.Q_HI):  # NaN fails too
        if check:
            raise _numerics.OutOfRange
        q, _ = _numerics.unit_rows(q)
        n2 = _numerics.sq_norm(q)
    s = np.divide(2.0, n2, out=n2)
    w, ux, uy, uz = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    vx, vy, vz = v[..., 0], v[..., 1], v[..., 2]
    tx = uy * vz - uz * vy
    ty = uz * vx - ux * vz
    tz = ux * vy - uy * vx
    r = np.empty(_numerics.batch_shape(q.shape[:-1], v.shape[:-1]) + (3,)) if out is None else out
    for i, (t, c) in enumerate(((tx, uy * tz - uz * ty), (ty, uz * tx - ux * tz), (tz, ux * ty - uy * tx))):
        t *= w
        t += c
        t *= s
        np.add(v[..., i], t, out=r[..., i])
    return r


# ---------------------------------------------------------------------------
# Rotation vectors and axis-angle
# ---------------------------------------------------------------------------


def to_rotvec_one(q: list[float]) -> list[float]:
    """Rotation vector of a unit quaternion; sign-invariant (canonical sign first)."""
    w, x, y, z = canonical_one(q)
    u = _numerics.unit_floats([x, y, z])
    if u is None:
        return [0.0, 0.0, 0.0]
    s = math.hypot(x, y, z)
    angle = 2.0 * math.atan2(s, w)
    return [u[0] * angle, u[1] * angle, u[2] * angle]


def to_rotvec(q: F64, out: F64 | None = None) -> F64:
    q = canonical(q)
    k, s = _numerics.unit_rows(q[..., 1:])
    angle = 2.0 * np.arctan2(s, q[..., 0])
    if out is None:
        out = np.empty(q.shape[:-1] + (3,))
    np.multiply(k, angle[..., None], out=out)
    return out


def to_axis_angle_one(q: list[float]) -> tuple[list[float], float]:
    """(unit axis, angle in [0, pi]) of a unit quaternion; axis (1, 0, 0) at angle 0."""
    w, x, y, z = canonical_one(q)
    u = _numerics.unit_floats([x, y, z])
    if u is None:
        return [1.0, 0.0, 0.0], 0.0
    return u, 2.0 * math.atan2(math.hypot(x, y, z), w)


def to_axis_angle(q: F64, out: tuple[F64, F64] | None = None) -> tuple[F64, F64]:
    q = canonical(q)
    k, s = _numerics.unit_rows(q[..., 1:])
    angle = 2.0 * np.arctan2(s, q[..., 0])
    axis = np.where((s > 0)[..., None], k, [1.0, 0.0, 0.0])
    if out is not None:
        out[0][...] = axis
        out[1][...] = angle
        return out
    return axis, angle


def from_axis_angle_one(k: list[float], theta: float) -> list[float]:
    """(cos theta/2, k sin theta/2), k the normalized axis (a zero axis gives the identity at theta 0)."""
    c, s = _numerics.half_sincos_float(theta)
    k = _numerics.unit_floats(k) or [0.0, 0.0, 0.0]
    return [c, k[0] * s, k[1] * s, k[2] * s]


def from_axis_angle(k: F64, theta: F64, out: F64 | None = None) -> F64:
    """:func:`from_axis_angle_one` on arrays: axes of any scale."""
    k, _ = _numerics.unit_rows(k)
    return _from_unit_axis(k, theta, out)


def _from_unit_axis(k: F64, theta: F64, out: F64 | None = None) -> F64:
    c, s = _numerics.half_sincos(theta)
    q = np.empty(_numerics.batch_shape(k.shape[:-1], theta.shape) + (4,)) if out is None else out
    q[..., 0] = c
    np.multiply(k, s[..., None], out=q[..., 1:])
    return q


def from_rotvec_one(v: list[float], check: bool = False) -> list[float]:
    r"""Unit quaternion :math:`(\cos\frac\theta2, \mathbf v \sin\frac\theta2 / \theta)` of a rotation vector.

    :math:`\theta = \lVert\mathbf v\rVert` (finite). Vectors shorter than
    1e-150 or longer than 1e150 go through the exactly scaled unit axis
    instead, so that tiny vectors keep their direction to full precision.
    ``check``: the input is unvalidated; raise OutOfRange for those instead
    (a norm in [TINY, HUGE] proves the entries finite).
    """
    x, y, z = v
    theta = math.sqrt((x * x + y * y) + z * z)
    if _numerics.TINY <= theta <= _numerics.HUGE:
        c, s = _numerics.half_sincos_float(theta)
        h = s / theta
        return [c, x * h, y * h, z * h]
    if check:  # NaN and inf fail the test above too
        raise _numerics.OutOfRange
    return from_axis_angle_one(v, math.hypot(*v))


def from_rotvec(v: F64, out: F64 | None = None, check: bool = False) -> F64:
    """:func:`from_rotvec_one` on arrays (..., 3) of vectors with finite norms.

    ``check``: as :func:`from_rotvec_one`.
    """
    n = v.size // 3
    q = np.empty(v.shape[:-1] + (4,)) if out is None else out
    q.reshape(n, 4).T[...] = rotvec_rows(v.reshape(n, 3).T, check=check)
    return q


def rotvec_rows(c: F64, unit: bool = True, check: bool = False) -> F64:
    """:func:`from_rotvec_one` on component rows: (3, n) rows x, y, z in, (4, n) rows w, x, y, z out.

    ``unit=False`` returns the same quaternions scaled by a positive factor per
    row (:func:`rotlib._numerics.half_turn_pair`: one ``tan`` instead of a
    ``sin`` and a ``cos``), for the matrix kernel, which normalizes anyway.
    """
    c = np.ascontiguousarray(c)
    with np.errstate(over="ignore"):  # huge vectors: recomputed below, scaled
        t2 = c[0] * c[0]
        t2 += c[1] * c[1]
        t2 += c[2] * c[2]
    theta = np.sqrt(t2, out=t2)
    Q = np.empty((4, c.shape[1]))
    if theta.size == 0:
        return Q
    extreme = not (np.minimum.reduce(theta) >= _numerics.TINY and np.maximum.reduce(theta) <= _numerics.HUGE)
    if extreme and check:
        raise _numerics.OutOfRange
    if extreme:
        bad = ~((theta >= _numerics.TINY) & (theta <= _numerics.HUGE))
        theta[bad] = 0.0  # placeholders, recomputed below
    if not unit:
        cw, s = _numerics.half_turn_pair(theta)
    elif theta.size > FEW:
        cw, s = _numerics.half_sincos_tan(theta)
    else:
        cw, s = _numerics.half_sincos(theta)
    Q[0] = cw
    if extreme:  # sin(theta / 2) / theta is 1/2 at the placeholders
        h = np.divide(s, theta, out=np.full(theta.shape, 0.5), where=theta > 0)
    else:  # every theta >= TINY: a plain quotient
        h = np.divide(s, theta, out=s)
    np.multiply(c, h, out=Q[1:])
    if extreme:
        k, th = _numerics.unit_rows(np.ascontiguousarray(c[:, bad].T))
        cb, sb = _numerics.half_sincos(th)
        Q[0, bad] = cb
        Q[1:, bad] = (k * sb[:, None]).T
    return Q


def angle_between_one(p: list[float], q: list[float]) -> float:
    p = _numerics.unit_floats(p) or p
    q = _numerics.unit_floats(q) or q
    if sum(a * b for a, b in zip(p, q, strict=True)) < 0:
        q = [-c for c in q]
    d = math.hypot(*(a - b for a, b in zip(p, q, strict=True)))
    return 4.0 * math.atan2(d, math.hypot(*(a + b for a, b in zip(p, q, strict=True))))


def angle_between(p: F64, q: F64, out: F64 | None = None) -> F64:
    """4 atan2(|p - q'|, |p + q'|) with q' = +-q on p's hemisphere, p and q normalized."""
    p, _ = _numerics.unit_rows(p)
    q, _ = _numerics.unit_rows(q)
    d = _numerics.dot(p, q)
    q = np.where((d < 0)[..., None], -q, q)
    res = np.arctan2(_numerics.norm(p - q), _numerics.norm(p + q), out=out)
    res *= 4.0
    return np.asarray(res)
