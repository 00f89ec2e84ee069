"""Scale-safe numerics under every kernel: norms, unit vectors, determinants, exact sines.

The lowest layer of rotlib (public modules -> ``_batch`` -> ``_kernels`` ->
``_numerics``): no validation, no error messages, only arithmetic on
validated float64 values, each helper in an array form and, where the
single-rotation path needs it, a Python-float form beside it.

Scale safety: the plain ``sqrt(sum(v**2))`` overflows to inf above ~1e154 and
underflows to 0 below ~1e-154. Rows outside ``[TINY, HUGE]`` are recomputed
after an exact scaling by a power of two, so unit vectors keep full precision
from the smallest subnormal to the largest finite float.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

F64 = NDArray[np.float64]

TINY = 1e-150
HUGE = 1e150

Q_LO, Q_HI = 1e-290, 1e290
"""Squared quaternion norms the quaternion kernels take as they are (no rescaling)."""


class OutOfRange(ArithmeticError):
    """Raised by a kernel that tests its own input range (cheaper than a separate pass) when the
    input leaves it: the public function then validates in full (raising the named error, or
    rescaling) and calls the plain kernel. Never reaches users."""

SQRT_HALF = 0.7071067811865476  # the float nearest sqrt(1/2)
HALF_PI = 0.5 * math.pi

# cos and sin of k * pi / 4 (k = 0..7) and of k * pi / 2 (k = 0..3), exact to rounding:
# cos(pi/4) and sin(pi/4) in libm differ by an ulp, these are equal.
_HALF_COS = (1.0, SQRT_HALF, 0.0, -SQRT_HALF, -1.0, -SQRT_HALF, 0.0, SQRT_HALF)
_HALF_SIN = (0.0, SQRT_HALF, 1.0, SQRT_HALF, 0.0, -SQRT_HALF, -1.0, -SQRT_HALF)
_HALF_COS_A = np.array(_HALF_COS)
_HALF_SIN_A = np.array(_HALF_SIN)
_QUARTERS = 8  # quarter turns recognised as exact: |angle| <= 8 * (pi / 2)


def batch_shape(*shapes: tuple[int, ...]) -> tuple[int, ...]:
    """``np.broadcast_shapes``, with equal shapes (the common case) returned at once."""
    if all(s == shapes[0] for s in shapes):
        return shapes[0]
    return np.broadcast_shapes(*shapes)


# ---------------------------------------------------------------------------
# Norms and unit vectors
# ---------------------------------------------------------------------------


_ONES = {n: np.ones(n) for n in (3, 4, 9)}


def dot(a: F64, b: F64) -> F64:
    """Dot products over the last axis, batch shapes broadcast (``einsum``: overflow gives inf, silently)."""
    return np.asarray(np.einsum("...i,...i->...", a, b))


def sq_norm(v: F64) -> F64:
    """Squared Euclidean norms over the last axis, as :func:`dot`."""
    return np.asarray(np.einsum("...i,...i->...", v, v))


def sq_norm_range(v: F64) -> tuple[float, float]:
    """``(min, max)`` of the squared norms over the last axis (length 3, 4 or 9), for range tests.

    Above a few thousand numbers, ``square(v) @ ones``: NumPy's matrix-vector
    product sums the few squares of each row about twice as fast as
    ``einsum``, but its rounding may depend on the array's size, so it serves
    only tests of the range, never values a result is computed from (those
    must not depend on how a batch is cut into blocks).
    """
    if v.size < 4096:
        n2 = sq_norm(v)
        return float(np.minimum.reduce(n2, axis=None)), float(np.maximum.reduce(n2, axis=None))
    k = v.shape[-1]
    flat = v.reshape(-1, k)
    ones = _ONES[k]
    lo, hi = math.inf, -math.inf
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        for s in range(0, flat.shape[0], 8192):  # blocks: no full-size temporary
            n2 = np.square(flat[s : s + 8192]) @ ones
            b_lo, b_hi = float(np.minimum.reduce(n2)), float(np.maximum.reduce(n2))
            if b_lo != b_lo:  # NaN (Python's min and max would drop it)
                return math.nan, math.nan
            lo, hi = min(lo, b_lo), max(hi, b_hi)
    return lo, hi


def _pow2_scaled(v: F64) -> tuple[F64, NDArray[np.int32]]:
    """Rows scaled exactly by ``2**-e`` so that their largest entry is in [0.5, 1); and ``e``."""
    _, e = np.frexp(np.abs(v).max(axis=-1))
    return np.ldexp(v, -e[:, None]), e


def norm(v: F64) -> F64:
    """Euclidean norm over the last axis, without underflow or overflow."""
    n = np.asarray(np.sqrt(sq_norm(v)))
    bad = ~((n >= TINY) & (n <= HUGE))
    if np.count_nonzero(bad):
        vs, e = _pow2_scaled(v[bad])
        with np.errstate(over="ignore"):  # a norm above the float limit is inf
            n[bad] = np.ldexp(np.sqrt(sq_norm(vs)), e)
    return n


def unit_rows(v: F64) -> tuple[F64, F64]:
    """``(v / |v|, |v|)`` over the last axis, exact for subnormal and huge rows.

    Zero rows give zero unit vectors (callers decide whether that is an error).
    Tiny and huge rows are scaled exactly into the normal range first and
    divided by the norm of the scaled row, so the result is a unit vector to
    rounding (dividing by a subnormal norm would not be).
    """
    n = np.asarray(np.sqrt(sq_norm(v)))
    bad = ~((n >= TINY) & (n <= HUGE))
    if not np.count_nonzero(bad):
        return v / n[..., None], n
    out = np.divide(v, n[..., None], out=np.zeros(v.shape), where=~bad[..., None])
    vs, e = _pow2_scaled(v[bad])
    ns = np.sqrt(sq_norm(vs))
    ok = ns > 0
    out[bad] = np.where(ok[:, None], vs / np.where(ok, ns, 1.0)[:, None], 0.0)
    with np.errstate(over="ignore"):
        n[bad] = np.ldexp(ns, e)
    return out, n


def unit_floats(c: list[float]) -> list[float] | None:
    """``c / |c|`` for a few floats; None for a zero vector.

    Tiny and huge vectors are first scaled exactly by a power of two, so the
    result is a unit vector to rounding at every scale.
    """
    n = math.hypot(*c)
    if TINY <= n <= HUGE:
        return [x / n for x in c]
    if n == 0.0:
        return None
    e = math.frexp(max(abs(x) for x in c))[1]
    s = [math.ldexp(x, -e) for x in c]
    n = math.hypot(*s)
    return [x / n for x in s]


# ---------------------------------------------------------------------------
# Matrices
# ---------------------------------------------------------------------------


def matrix_scale(M: F64) -> F64:
    """Power of two per (..., 3, 3) matrix that brings its largest entry into [0.5, 1) (1 for 0)."""
    m = np.abs(M).max(axis=(-2, -1)) if M.size else np.zeros(M.shape[:-2])
    _, e = np.frexp(m)
    return np.asarray(np.ldexp(1.0, -e))


def det3(R: F64) -> F64:
    """Determinant of (..., 3, 3) arrays by the triple product (no LAPACK call)."""
    a, b, c = R[..., 0, :], R[..., 1, :], R[..., 2, :]
    return (
        a[..., 0] * (b[..., 1] * c[..., 2] - b[..., 2] * c[..., 1])
        - a[..., 1] * (b[..., 0] * c[..., 2] - b[..., 2] * c[..., 0])
        + a[..., 2] * (b[..., 0] * c[..., 1] - b[..., 1] * c[..., 0])
    )


# Products on transposed rows of flattened matrices, T[A[k]] * T[B[k]]: for k = 3 m .. 3 m + 2
# the terms of column dot product m of R^T R (00, 11, 22, 01, 02, 12); then, from k = 18, the
# cofactor products b1 c2, b2 c1, b0 c2, b2 c0, b0 c1, b1 c0 of rows b = R[1], c = R[2].
_GRAM_COF_A = np.array([0, 3, 6, 1, 4, 7, 2, 5, 8, 0, 3, 6, 0, 3, 6, 1, 4, 7, 4, 5, 3, 5, 3, 4])
_GRAM_COF_B = np.array([0, 3, 6, 1, 4, 7, 2, 5, 8, 1, 4, 7, 2, 5, 8, 2, 5, 8, 8, 7, 8, 6, 7, 6])
FEW_MATRICES = 256
"""Up to this many matrices :func:`orthogonality_and_det` works on transposed rows (fewer calls)."""


def orthogonality_and_det(R: F64) -> tuple[F64, F64]:
    """:func:`orthogonality_error` and :func:`det3` of the same matrices, bit for bit.

    For at most :data:`FEW_MATRICES` matrices, the 18 products of the six
    column dot products and the 6 of the first row's cofactors are one gather
    and one multiply on transposed rows (a dozen NumPy calls instead of some
    forty on strided columns); the determinant is then det3's arithmetic,
    :math:`(T_0 C_0 - T_1 C_1) + T_2 C_2`.
    """
    n = R.size // 9
    if not 0 < n <= FEW_MATRICES:
        return orthogonality_error(R), det3(R)
    T = np.ascontiguousarray(R.reshape(n, 9).T)
    P = T.take(_GRAM_COF_A, axis=0)
    P *= T.take(_GRAM_COF_B, axis=0)
    D = np.add.reduce(P[:18].reshape(6, 3, n), axis=1)
    D[:3] -= 1.0
    err = np.abs(D, out=D).max(axis=0)
    C = np.subtract(P[18::2], P[19::2], out=P[18::2])  # cofactors b1c2 - b2c1, b0c2 - b2c0, b0c1 - b1c0
    C *= T[:3]
    det = np.subtract(C[0], C[1], out=C[0])
    det += C[2]
    shape = R.shape[:-2]
    return _inf_for_nan(err).reshape(shape), det.reshape(shape)


def orthogonality_error(R: F64) -> F64:
    """max |R^T R - I| per matrix from the six column dot products (inf if they overflow)."""
    c0, c1, c2 = R[..., :, 0], R[..., :, 1], R[..., :, 2]
    err = np.abs(dot(c0, c0) - 1.0)
    for a, b in ((c1, c1), (c2, c2)):
        err = np.fmax(err, np.abs(dot(a, b) - 1.0))
    for a, b in ((c0, c1), (c0, c2), (c1, c2)):
        err = np.fmax(err, np.abs(dot(a, b)))
    return _inf_for_nan(err)


def _inf_for_nan(err: F64) -> F64:
    """inf - inf in an overflowing dot product is NaN: report it as inf (not a rotation)."""
    return np.where(np.isnan(err), np.inf, err)


def is_rotation_floats(r: list[float], atol: float) -> bool:
    """The rotation test of ``_validate`` on nine floats (row-major); False on NaN."""
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    errs = (
        abs(r00 * r00 + r10 * r10 + r20 * r20 - 1.0),
        abs(r01 * r01 + r11 * r11 + r21 * r21 - 1.0),
        abs(r02 * r02 + r12 * r12 + r22 * r22 - 1.0),
        abs(r00 * r01 + r10 * r11 + r20 * r21),
        abs(r00 * r02 + r10 * r12 + r20 * r22),
        abs(r01 * r02 + r11 * r12 + r21 * r22),
    )
    det = r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20) + r02 * (r10 * r21 - r11 * r20)
    # written so that NaN fails every comparison
    return all(e <= atol for e in errs) and det > 0.0


# ---------------------------------------------------------------------------
# Sines and cosines, exact at exact quarter turns
# ---------------------------------------------------------------------------


def half_sincos(angle: F64) -> tuple[F64, F64]:
    r"""``(cos(angle / 2), sin(angle / 2))``, exact where ``angle`` is a float multiple of pi/2.

    An angle equal to ``k * (pi / 2)`` in float64 (|k| <= 8) is taken as the
    exact quarter turn it names: its half-angle cosine and sine come from a
    table (:func:`_exact_quarter_turns`), so that the matrices built from them
    have exact zeros and ones.
    """
    if angle.ndim == 0:
        c0, s0 = half_sincos(angle.reshape(1))
        return c0.reshape(()), s0.reshape(())
    h = np.multiply(angle, 0.5)
    c, s = np.cos(h), np.sin(h)
    _exact_quarter_turns(angle, c, s, h)
    return np.asarray(c), np.asarray(s)


def _exact_quarter_turns(angle: F64, c: F64, s: F64, buf: F64, half: bool = True) -> None:
    """Overwrite ``c`` and ``s`` with the exact table values where ``angle`` is ``k * (pi / 2)``.

    ``k * (pi / 2)`` in float64 (|k| <= 8) counts as the exact quarter turn it
    names; the table values are the cosine and sine of half the angle
    (``half``) or of the angle. The test costs three elementwise passes and a
    count, the lookup runs only where it finds one. ``buf`` (same shape, free
    to overwrite) saves an allocation.
    """
    k = np.multiply(angle, 1.0 / HALF_PI, out=buf)
    np.rint(k, out=k)
    k *= HALF_PI
    exact: NDArray[np.bool_] = np.equal(k, angle)
    if not np.count_nonzero(exact):
        return
    exact &= np.abs(angle) <= _QUARTERS * HALF_PI  # |k| <= 8 (the product is exact)
    i = np.rint(angle[exact] * (1.0 / HALF_PI)).astype(np.int64)
    i = i % 8 if half else (i % 4) * 2  # the table is of k pi/4: a full angle k pi/2 is entry 2 k
    c[exact] = _HALF_COS_A[i]
    s[exact] = _HALF_SIN_A[i]


def half_sincos_float(angle: float) -> tuple[float, float]:
    """:func:`half_sincos` for one Python float."""
    k = round(angle / HALF_PI)
    if k * HALF_PI == angle and abs(k) <= _QUARTERS:
        return _HALF_COS[k % 8], _HALF_SIN[k % 8]
    h = 0.5 * angle
    return math.cos(h), math.sin(h)


def half_turn_pair(angle: F64) -> tuple[F64, F64]:
    r"""A pair proportional to ``(cos(angle / 2), sin(angle / 2))``, for formulas that normalize.

    One transcendental instead of two: with :math:`\tau = \tan(\theta/4)`,

    .. math:: (1 - \tau^2,\; 2\tau) = (1 + \tau^2)
              \left(\cos\tfrac{\theta}{2},\; \sin\tfrac{\theta}{2}\right).

    NumPy's float64 ``tan`` is vectorized and within an ulp; its ``sin`` and
    ``cos`` are not, and cost three to four times as much together. The pair
    is exact in direction to a few ulps at every angle (:math:`\tau` stays
    finite: the float nearest a pole gives :math:`|\tau| \approx 1.6\cdot
    10^{16}`, whose square is far from overflow), but its length is
    :math:`1 + \tau^2`, so it is for callers that normalize anyway, such as
    the matrix of a quaternion with its normalization folded in (where the
    quaternion itself is the output, :func:`half_sincos` keeps it unit to an
    ulp). Exact quarter turns give the exact table pair, as in :func:`half_sincos`.
    """
    if angle.ndim == 0:
        a0, b0 = half_turn_pair(angle.reshape(1))
        return a0.reshape(()), b0.reshape(())
    buf = np.empty((2,) + angle.shape)
    a, b = buf[0], buf[1]
    tau = np.multiply(angle, 0.25, out=b)
    np.tan(tau, out=tau)
    np.multiply(tau, tau, out=a)
    np.subtract(1.0, a, out=a)
    tau *= 2.0
    _exact_quarter_turns(angle, a, b, np.empty(angle.shape))
    return a, b


def half_sincos_tan(angle: F64) -> tuple[F64, F64]:
    """:func:`half_sincos` from :func:`half_turn_pair`: the pair divided by its computed length.

    Unit to an ulp like ``cos`` and ``sin`` (dividing by ``1 + tau**2`` would
    leave two), exact at quarter turns (the table pair has length 1 to
    rounding), and cheaper on long arrays: one ``tan`` and five cheap passes
    against NumPy's unvectorized ``sin`` and ``cos``. On short ones the extra
    calls cost more than they save, so :func:`half_sincos` stays there.
    """
    a, b = half_turn_pair(angle)
    r = np.multiply(a, a)
    r += b * b
    np.sqrt(r, out=r)
    a /= r
    b /= r
    return a, b


def sincos(angle: F64) -> tuple[F64, F64]:
    """``(cos(angle), sin(angle))`` with exact 0 and +-1 at float multiples of pi/2."""
    if angle.ndim == 0:
        c0, s0 = sincos(angle.reshape(1))
        return c0.reshape(()), s0.reshape(())
    c, s = np.cos(angle), np.sin(angle)
    _exact_quarter_turns(angle, c, s, np.empty(angle.shape), half=False)
    return np.asarray(c), np.asarray(s)
