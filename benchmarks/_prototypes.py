"""Prototypes of faster rotlib kernels (copies, not edits, of rotlib's functions).

Run ``python benchmarks/_prototypes.py`` to check each prototype against the
current rotlib function (agreement to <= 1e-15 and the same ValueErrors) and
time both, plus SciPy, in the same run.

Three independent ideas, each measurable on its own:

1. **Cache blocking** (N large). rotlib's kernels work on strided views of
   the ``(N, 4)`` / ``(N, 3, 3)`` arrays and write each output entry with a
   separate strided store (``R[..., i, j] = ...``). At N = 10**6 every such
   temporary (8 MB) and every store pass (touching all 72 MB of cache lines
   of ``R``) goes to main memory: ~40 passes for ``to_matrix``. Running the
   *same* expressions on blocks of 4096 rotations keeps every temporary in
   L2, so memory sees one read of the input and one write of the output.
   The arithmetic is unchanged, so results are bit-identical.
2. **Cheaper validation.** ``np.isfinite(arr).all()`` is one pass plus a
   bool temporary; ``np.isfinite(arr.sum())`` is a single SIMD reduction
   (any NaN/inf makes the sum non-finite; an overflowing sum of finite values
   only sends us to the exact check). Quaternions need no separate pass at
   all: the norm they compute anyway is NaN/inf iff a component is (or it
   overflowed, which the existing rescaling path handles). Rotation checks
   (``R^T R - I`` by batched matmul on a transposed view, then ``det3`` with
   ~20 temporaries) move into the blocked loop.
3. **Single-rotation fast path** (N = 1). A NumPy call costs ~0.5-1 us even
   on 4 numbers, and rotlib's kernels make 30-80 of them. For an unbatched
   input (``ndim`` of the tail alone) the same formulas in Python floats
   (``math``) cost a few microseconds. Same formulas, same branches; results
   agree with the vectorized path to <= 1 ulp (libm vs NumPy's SIMD
   transcendental functions), not bit for bit.

``matrix -> quaternion`` additionally becomes branch-free: the four Shepperd
branches all use the same ten numbers, which are the entries of the
symmetric matrix ``K = 4 q q^T``; the quaternion is the row of ``K`` at the
largest diagonal entry, picked with ``take_along_axis`` instead of four
boolean-mask gathers and scatters (``Rf[m]`` copies).
"""

from __future__ import annotations

import math
import statistics
import sys
import time
import warnings

import numpy as np

import rotlib as rl
from rotlib import _validation as V
from rotlib import euler as _euler
from rotlib.quaternion import _canonical_unit

BLOCK = 4096
EXP_HALF = True  # blocked exp: half-angle form (faster, not bit-identical); False: rotlib's

# ---------------------------------------------------------------------------
# 2. Validation
# ---------------------------------------------------------------------------


def as_array_fast(x, name: str, tail: tuple[int, ...] = ()) -> np.ndarray:
    """rotlib._validation.as_array with a one-reduction finiteness test."""
    arr = np.asarray(x)
    if arr.dtype != np.float64:
        return V.as_array(x, name, tail)  # the rare conversions: keep the original code
    if tail:
        n = len(tail)
        if arr.ndim < n or arr.shape[arr.ndim - n:] != tail:
            raise ValueError(
                f"{name} must have shape {V._describe(tail)}, got shape {arr.shape}"
            )
    # Fast path: a finite sum proves every entry finite. A non-finite sum is
    # either a NaN/inf entry or an overflow; the exact test decides.
    if not math.isfinite(arr.sum()) and not np.isfinite(arr).all():
        raise ValueError(f"{name} contains non-finite values (NaN or inf)")
    return arr


def as_quaternion_fast(q, name: str = "q") -> np.ndarray:
    """Normalized quaternions; finiteness comes free with the norm."""
    arr = np.asarray(q)
    if arr.dtype != np.float64 or arr.ndim < 1 or arr.shape[-1] != 4:
        return V.as_quaternion(q, name)  # conversions and shape errors: original code
    n = np.sqrt(np.einsum("...i,...i->...", arr, arr))
    # NaN fails both comparisons; inf/overflow/underflow/zero fail one:
    # all go to the original code, which raises or rescales.
    if n.size and not (1e-150 < n.min() and n.max() < 1e150):
        return V.as_quaternion(q, name)
    return arr / n[..., None]


def _rotation_errors_block(R: np.ndarray):
    """(max |R^T R - I| per matrix, det < 0 per matrix) for a (b, 3, 3) block."""
    c0, c1, c2 = R[:, :, 0], R[:, :, 1], R[:, :, 2]
    err = np.abs(np.einsum("ij,ij->i", c0, c0) - 1.0)
    for a, b in ((c1, c1), (c2, c2)):
        np.maximum(err, np.abs(np.einsum("ij,ij->i", a, b) - 1.0), out=err)
    for a, b in ((c0, c1), (c0, c2), (c1, c2)):
        np.maximum(err, np.abs(np.einsum("ij,ij->i", a, b)), out=err)
    return err, V.det3(R) < 0


def as_rotation_matrix_fast(R, name: str = "R", atol: float | None = None) -> np.ndarray:
    """Same contract as rotlib._validation.as_rotation_matrix, blocked."""
    arr = as_array_fast(R, name, (3, 3))
    tol = V.rotation_atol(np.asarray(R)) if atol is None else atol
    flat = arr.reshape(-1, 3, 3)
    n = flat.shape[0]
    if n < BLOCK:
        problem = V.rotation_problem(arr, tol)
        if problem is not None:
            raise ValueError(f"{name} {problem}")
        return arr
    worst, reflection = 0.0, False
    for s in range(0, n, BLOCK):
        err, neg = _rotation_errors_block(flat[s:s + BLOCK])
        worst = max(worst, float(err.max()))
        reflection |= bool(neg.any())
    if worst > tol or reflection:
        # Let the original code build the message (index of the worst, etc.).
        problem = V.rotation_problem(arr, tol)
        raise ValueError(f"{name} {problem}")
    return arr


# ---------------------------------------------------------------------------
# 1. Blocked kernels (same expressions as rotlib, on blocks that fit in L2)
# ---------------------------------------------------------------------------


def _to_matrix_block(q, o):
    """rotlib's _to_matrix_unit on a block, writing each entry in place (out=).

    ``x * (y + y)`` is exactly ``2 * (x * y)`` (doubling is exact), so this is
    bit-identical to ``2.0 * (xy - wz)`` etc. with 24 ufunc calls instead of
    30 and no temporary copied into ``o`` afterwards.
    """
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    x2, y2, z2 = x + x, y + y, z + z
    xx, yy, zz = x * x2, y * y2, z * z2
    xy, xz, yz = x * y2, x * z2, y * z2
    wx, wy, wz = w * x2, w * y2, w * z2
    for (i, a, b) in ((0, yy, zz), (1, xx, zz), (2, xx, yy)):
        d = o[:, i, i]
        np.add(a, b, out=d)
        np.subtract(1.0, d, out=d)
    np.subtract(xy, wz, out=o[:, 0, 1])
    np.add(xy, wz, out=o[:, 1, 0])
    np.add(xz, wy, out=o[:, 0, 2])
    np.subtract(xz, wy, out=o[:, 2, 0])
    np.subtract(yz, wx, out=o[:, 1, 2])
    np.add(yz, wx, out=o[:, 2, 1])


class _Fallback(Exception):
    """A block needs the original (rescaling or raising) validation path."""


def _unit_block(q):
    """Normalize a block of quaternions as rotlib's as_quaternion does (same ops)."""
    n = np.sqrt(np.einsum("ij,ij->i", q, q))
    if not (1e-150 < n.min() and n.max() < 1e150):  # NaN, inf, zero, extreme scale
        raise _Fallback
    return q / n[:, None]


def _q_to_matrix_block(q, o):
    _to_matrix_block(_unit_block(q), o)


def _soa_to_matrix(q):
    """Quaternions (n, 4), unnormalized -> matrices, blocked *and* structure-of-arrays.

    Each block is transposed once into contiguous rows (w, x, y, z), all
    arithmetic runs on contiguous rows into preallocated scratch (out=), and
    the 9 entries are written to the output with one transposed copy. The
    norm is (w^2 + y^2) + (x^2 + z^2), the order in which this NumPy build's
    einsum sums four products, so the result is bit-identical to rotlib's.
    """
    n = q.shape[0]
    out = np.empty((n, 3, 3))
    o9 = out.reshape(n, 9)
    Q = np.empty((4, BLOCK))
    T = np.empty((9, BLOCK))
    S = np.empty((9, BLOCK))
    for s0 in range(0, n, BLOCK):
        b = min(BLOCK, n - s0)
        Qb, t, Sb = Q[:, :b], T[:, :b], S[:, :b]
        np.copyto(Qb, q[s0:s0 + b].T)
        w, x, y, z = Qb
        # normalize (the range test also catches NaN and inf)
        nrm = t[0]
        np.multiply(w, w, out=nrm)
        np.add(nrm, np.multiply(y, y, out=t[1]), out=nrm)
        np.add(np.multiply(x, x, out=t[1]), np.multiply(z, z, out=t[2]), out=t[1])
        np.add(nrm, t[1], out=nrm)
        np.sqrt(nrm, out=nrm)
        if not (1e-150 < nrm.min() and nrm.max() < 1e150):
            raise _Fallback
        np.divide(Qb, nrm, out=Qb)
        x2, y2, z2 = t[0], t[1], t[2]
        np.add(x, x, out=x2)
        np.add(y, y, out=y2)
        np.add(z, z, out=z2)
        xx, yy, zz, xy, xz, yz = t[3], t[4], t[5], t[6], t[7], t[8]
        np.multiply(x, x2, out=xx)
        np.multiply(y, y2, out=yy)
        np.multiply(z, z2, out=zz)
        np.multiply(x, y2, out=xy)
        np.multiply(x, z2, out=xz)
        np.multiply(y, z2, out=yz)
        wx, wy, wz = x2, y2, z2  # reuse the scratch rows
        np.multiply(w, x2, out=wx)
        np.multiply(w, y2, out=wy)
        np.multiply(w, z2, out=wz)
        for k, a, c in ((0, yy, zz), (4, xx, zz), (8, xx, yy)):
            np.add(a, c, out=Sb[k])
            np.subtract(1.0, Sb[k], out=Sb[k])
        np.subtract(xy, wz, out=Sb[1])
        np.add(xy, wz, out=Sb[3])
        np.add(xz, wy, out=Sb[2])
        np.subtract(xz, wy, out=Sb[6])
        np.subtract(yz, wx, out=Sb[5])
        np.add(yz, wx, out=Sb[7])
        np.copyto(o9[s0:s0 + b], Sb.T)
    return out


def _soa_exp(v):
    """Rotation vectors (n, 3) -> matrices: half-angle form, blocked, structure-of-arrays."""
    n = v.shape[0]
    out = np.empty((n, 3, 3))
    o9 = out.reshape(n, 9)
    V3 = np.empty((3, BLOCK))
    T = np.empty((10, BLOCK))
    S = np.empty((9, BLOCK))
    for s0 in range(0, n, BLOCK):
        b = min(BLOCK, n - s0)
        Vb, t, Sb = V3[:, :b], T[:, :b], S[:, :b]
        np.copyto(Vb, v[s0:s0 + b].T)
        x, y, z = Vb
        theta, sn, cs, h, a, bb, cth = t[0], t[1], t[2], t[3], t[4], t[5], t[6]
        np.multiply(x, x, out=theta)
        np.add(theta, np.multiply(y, y, out=t[7]), out=theta)
        np.add(theta, np.multiply(z, z, out=t[7]), out=theta)
        np.sqrt(theta, out=theta)
        np.multiply(theta, 0.5, out=t[7])
        np.sin(t[7], out=sn)
        np.cos(t[7], out=cs)
        h.fill(0.5)
        np.divide(sn, theta, out=h, where=theta > 0)
        np.add(cs, cs, out=a)
        np.multiply(a, h, out=a)              # sin(t)/t = 2 c h
        np.add(h, h, out=bb)
        np.multiply(bb, h, out=bb)            # (1 - cos t)/t^2 = 2 h^2
        np.add(sn, sn, out=cth)
        np.multiply(cth, sn, out=cth)
        np.subtract(1.0, cth, out=cth)        # cos t = 1 - 2 s^2
        bx, by, bz = t[7], t[8], t[9]
        np.multiply(bb, x, out=bx)
        np.multiply(bb, y, out=by)
        np.multiply(bb, z, out=bz)
        for k, bi, vi in ((0, bx, x), (4, by, y), (8, bz, z)):
            np.multiply(bi, vi, out=Sb[k])
            np.add(cth, Sb[k], out=Sb[k])
        ax, ay, az = theta, sn, cs            # reuse rows that are no longer needed
        np.multiply(a, x, out=ax)
        np.multiply(a, y, out=ay)
        np.multiply(a, z, out=az)
        bxy, bxz, byz = h, bb, a
        np.multiply(bx, y, out=bxy)
        np.multiply(bx, z, out=bxz)
        np.multiply(by, z, out=byz)
        np.subtract(bxy, az, out=Sb[1])
        np.add(bxy, az, out=Sb[3])
        np.add(bxz, ay, out=Sb[2])
        np.subtract(bxz, ay, out=Sb[6])
        np.subtract(byz, ax, out=Sb[5])
        np.add(byz, ax, out=Sb[7])
        np.copyto(o9[s0:s0 + b], Sb.T)
    return out


def _blocked(kernel, inputs, out_tail, batch):
    """Apply ``kernel(*blocks, out_block)`` over blocks of the flattened batch."""
    flat = [a.reshape((-1,) + a.shape[len(batch):]) for a in inputs]
    n = flat[0].shape[0]
    out = np.empty((n,) + out_tail)
    for s in range(0, n, BLOCK):
        kernel(*(a[s:s + BLOCK] for a in flat), out[s:s + BLOCK])
    return out.reshape(batch + out_tail)


def _from_matrix_block(R, o):
    """Branch-free Shepperd: the row of K = 4 q q^T at the largest diagonal."""
    b = R.shape[0]
    d0, d1, d2 = R[:, 0, 0], R[:, 1, 1], R[:, 2, 2]
    tr = d0 + d1 + d2
    K = np.empty((b, 4, 4))
    K[:, 0, 0] = 1.0 + tr
    K[:, 1, 1] = 1.0 - tr + 2.0 * d0
    K[:, 2, 2] = 1.0 - tr + 2.0 * d1
    K[:, 3, 3] = 1.0 - tr + 2.0 * d2
    K[:, 0, 1] = K[:, 1, 0] = R[:, 2, 1] - R[:, 1, 2]
    K[:, 0, 2] = K[:, 2, 0] = R[:, 0, 2] - R[:, 2, 0]
    K[:, 0, 3] = K[:, 3, 0] = R[:, 1, 0] - R[:, 0, 1]
    K[:, 1, 2] = K[:, 2, 1] = R[:, 1, 0] + R[:, 0, 1]
    K[:, 1, 3] = K[:, 3, 1] = R[:, 2, 0] + R[:, 0, 2]
    K[:, 2, 3] = K[:, 3, 2] = R[:, 2, 1] + R[:, 1, 2]
    choice = np.stack([tr, d0, d1, d2], axis=-1).argmax(axis=-1)
    q = np.take_along_axis(K, choice[:, None, None], axis=1)[:, 0, :]
    q /= np.sqrt(np.einsum("ij,ij->i", q, q))[:, None]
    if (q[:, 0] == 0).any():
        o[...] = _canonical_unit(q)
    else:
        np.multiply(q, np.where(q[:, :1] < 0, -1.0, 1.0), out=o)


def _rotate_block(q, v, o):
    q = _unit_block(q)
    w, ux, uy, uz = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    vx, vy, vz = v[:, 0], v[:, 1], v[:, 2]
    tx = 2.0 * (uy * vz - uz * vy)
    ty = 2.0 * (uz * vx - ux * vz)
    tz = 2.0 * (ux * vy - uy * vx)
    for i, vi, ti, c in ((0, vx, tx, uy * tz - uz * ty), (1, vy, ty, uz * tx - ux * tz),
                         (2, vz, tz, ux * ty - uy * tx)):
        d = o[:, i]
        np.multiply(w, ti, out=d)
        np.add(vi, d, out=d)
        np.add(d, c, out=d)


def _exp_block(v, o):
    """rotlib.axis_angle.exp on a block, entries written in place (bit-identical)."""
    theta = np.sqrt(np.einsum("ij,ij->i", v, v))
    half = np.sinc(theta / (2.0 * np.pi))
    cos, a, b = np.cos(theta), np.sinc(theta / np.pi), 0.5 * half * half
    x, y, z = v[:, 0], v[:, 1], v[:, 2]
    bx, by, bz = b * x, b * y, b * z
    ax, ay, az = a * x, a * y, a * z
    for i, bi, vi in ((0, bx, x), (1, by, y), (2, bz, z)):
        d = o[:, i, i]
        np.multiply(bi, vi, out=d)
        np.add(cos, d, out=d)
    bxy, bxz, byz = bx * y, bx * z, by * z
    np.subtract(bxy, az, out=o[:, 0, 1])
    np.add(bxy, az, out=o[:, 1, 0])
    np.add(bxz, ay, out=o[:, 0, 2])
    np.subtract(bxz, ay, out=o[:, 2, 0])
    np.subtract(byz, ax, out=o[:, 1, 2])
    np.add(byz, ax, out=o[:, 2, 1])


def _exp_half_block(v, o):
    """exp from sin and cos of theta/2 only (2 transcendental calls instead of 3).

    sin(t)/t = 2 c h, (1 - cos t)/t^2 = 2 h^2, cos t = 1 - 2 s^2 with
    s, c = sin(t/2), cos(t/2) and h = s/t (-> 1/2 at t = 0). Not bit-identical
    to rotlib's sinc form, but as accurate (more so near pi, see check()).
    """
    theta = np.sqrt(np.einsum("ij,ij->i", v, v))
    half = 0.5 * theta
    s, c = np.sin(half), np.cos(half)
    h = np.divide(s, theta, out=np.full_like(s, 0.5), where=theta > 0)
    a = (c + c) * h
    b = (h + h) * h
    cos = 1.0 - (s + s) * s
    x, y, z = v[:, 0], v[:, 1], v[:, 2]
    bx, by, bz = b * x, b * y, b * z
    ax, ay, az = a * x, a * y, a * z
    for i, bi, vi in ((0, bx, x), (1, by, y), (2, bz, z)):
        d = o[:, i, i]
        np.multiply(bi, vi, out=d)
        np.add(cos, d, out=d)
    bxy, bxz, byz = bx * y, bx * z, by * z
    np.subtract(bxy, az, out=o[:, 0, 1])
    np.add(bxy, az, out=o[:, 1, 0])
    np.add(bxz, ay, out=o[:, 0, 2])
    np.subtract(bxz, ay, out=o[:, 2, 0])
    np.subtract(byz, ax, out=o[:, 1, 2])
    np.add(byz, ax, out=o[:, 2, 1])


def _to_rotvec_block(q, o):
    # rotlib.quaternion._to_rotvec_unit, on a block.
    q = np.where(q[:, :1] < 0, -q, q)
    v = q[:, 1:]
    s = np.sqrt(np.einsum("ij,ij->i", v, v))
    w = q[:, 0]
    angle = 2.0 * np.arctan2(s, w)
    ratio = np.where(s > 0, angle / np.where(s > 0, s, 1.0), 2.0 / np.where(w > 0, w, 1.0))
    np.multiply(v, ratio[:, None], out=o)


def _log_block(R, o):
    q = np.empty((R.shape[0], 4))
    _from_matrix_block(R, q)
    _to_rotvec_block(q, o)


def _euler_from_matrix_block_factory(axes, intrinsic, locked_acc):
    def kernel(R, o):
        q = np.empty((R.shape[0], 4))
        _from_matrix_block(R, q)
        angles, locked = _euler._from_quaternion(q, axes, intrinsic)
        o[...] = angles
        locked_acc.append(int(locked.sum()))
    return kernel


def _euler_to_matrix_block_factory(axes, intrinsic):
    def kernel(a, o):
        _to_matrix_block(_euler._to_quaternion(a, axes, intrinsic), o)
    return kernel


# ---------------------------------------------------------------------------
# 3. Single rotation in Python floats
# ---------------------------------------------------------------------------


def _finite(vals, name):
    for v in vals:
        if not math.isfinite(v):
            raise ValueError(f"{name} contains non-finite values (NaN or inf)")


def _quat1(arr, name):
    w, x, y, z = vals = arr.tolist()
    _finite(vals, name)
    n = math.sqrt(w * w + x * x + y * y + z * z)
    if not 1e-150 < n < 1e150:
        return V.as_quaternion(arr, name).tolist()  # zero / extreme scale: original code
    return [w / n, x / n, y / n, z / n]


def _mat1_from_quat(w, x, y, z):
    xx, yy, zz = x * x, y * y, z * z
    xy, xz, yz = x * y, x * z, y * z
    wx, wy, wz = w * x, w * y, w * z
    return np.array([
        1.0 - 2.0 * (yy + zz), 2.0 * (xy - wz), 2.0 * (xz + wy),
        2.0 * (xy + wz), 1.0 - 2.0 * (xx + zz), 2.0 * (yz - wx),
        2.0 * (xz - wy), 2.0 * (yz + wx), 1.0 - 2.0 * (xx + yy),
    ]).reshape(3, 3)


def _rot1(arr, name, tol=1e-6):
    """Validate one float64 (3, 3) rotation in Python floats; return its 9 entries."""
    r = arr.ravel().tolist()
    _finite(r, name)
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    g = (
        abs(r00 * r00 + r10 * r10 + r20 * r20 - 1.0),
        abs(r01 * r01 + r11 * r11 + r21 * r21 - 1.0),
        abs(r02 * r02 + r12 * r12 + r22 * r22 - 1.0),
        abs(r00 * r01 + r10 * r11 + r20 * r21),
        abs(r00 * r02 + r10 * r12 + r20 * r22),
        abs(r01 * r02 + r11 * r12 + r21 * r22),
    )
    det = (r00 * (r11 * r22 - r12 * r21) - r01 * (r10 * r22 - r12 * r20)
           + r02 * (r10 * r21 - r11 * r20))
    if max(g) > tol or det < 0:
        V.as_rotation_matrix(arr, name)  # raises with the original message
    return r


def _quat1_from_rot(r):
    r00, r01, r02, r10, r11, r12, r20, r21, r22 = r
    tr = r00 + r11 + r22
    cands = (tr, r00, r11, r22)
    c = cands.index(max(cands))  # first maximum, like argmax
    if c == 0:
        q = [1.0 + tr, r21 - r12, r02 - r20, r10 - r01]
    elif c == 1:
        q = [r21 - r12, 1.0 - tr + 2.0 * r00, r10 + r01, r20 + r02]
    elif c == 2:
        q = [r02 - r20, r01 + r10, 1.0 - tr + 2.0 * r11, r21 + r12]
    else:
        q = [r10 - r01, r02 + r20, r12 + r21, 1.0 - tr + 2.0 * r22]
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    q = [c_ / n for c_ in q]
    key = next((c_ for c_ in q if c_ != 0), 1.0)
    return [-c_ for c_ in q] if key < 0 else q


def _sinc1(x):
    if x == 0:
        return 1.0
    y = math.pi * x
    return math.sin(y) / y


# ---------------------------------------------------------------------------
# Public-function prototypes (same signatures and contracts as rotlib)
# ---------------------------------------------------------------------------


def quaternion_to_matrix(q):
    arr = np.asarray(q)
    if arr.shape == (4,) and arr.dtype == np.float64:
        return _mat1_from_quat(*_quat1(arr, "q"))
    if arr.dtype == np.float64 and arr.ndim >= 2 and arr.shape[-1] == 4 and arr.size >= 4 * BLOCK:
        try:  # validation and normalization happen block by block
            return _soa_to_matrix(arr.reshape(-1, 4)).reshape(arr.shape[:-1] + (3, 3))
        except _Fallback:
            pass
    return rl.quaternion._to_matrix_unit(as_quaternion_fast(q, "q"))


def quaternion_from_matrix(R):
    arr = np.asarray(R)
    if arr.shape == (3, 3) and arr.dtype == np.float64:
        return np.array(_quat1_from_rot(_rot1(arr, "R")))
    Ra = as_rotation_matrix_fast(R, "R")
    if Ra.size < 9 * BLOCK:
        return rl.quaternion._from_matrix_unchecked(Ra)
    return _blocked(_from_matrix_block, [Ra], (4,), Ra.shape[:-2])


def axis_angle_exp(rotvec):
    arr = np.asarray(rotvec)
    if arr.shape == (3,) and arr.dtype == np.float64:
        x, y, z = vals = arr.tolist()
        _finite(vals, "rotvec")
        theta = math.sqrt(x * x + y * y + z * z)
        half = _sinc1(theta / (2.0 * math.pi))
        c, a, b = math.cos(theta), _sinc1(theta / math.pi), 0.5 * half * half
        bx, by, bz = b * x, b * y, b * z
        ax, ay, az = a * x, a * y, a * z
        return np.array([
            c + bx * x, bx * y - az, bx * z + ay,
            bx * y + az, c + by * y, by * z - ax,
            bx * z - ay, by * z + ax, c + bz * z,
        ]).reshape(3, 3)
    v = as_array_fast(rotvec, "rotvec", (3,))
    if v.size < 3 * BLOCK:
        return rl.axis_angle.exp(v)
    if EXP_HALF:
        return _soa_exp(v.reshape(-1, 3)).reshape(v.shape[:-1] + (3, 3))
    return _blocked(_exp_block, [v], (3, 3), v.shape[:-1])


def axis_angle_log(R):
    arr = np.asarray(R)
    if arr.shape == (3, 3) and arr.dtype == np.float64:
        w, x, y, z = _quat1_from_rot(_rot1(arr, "R"))
        if w < 0:
            w, x, y, z = -w, -x, -y, -z
        s = math.sqrt(x * x + y * y + z * z)
        angle = 2.0 * math.atan2(s, w)
        ratio = angle / s if s > 0 else 2.0 / (w if w > 0 else 1.0)
        return np.array([x * ratio, y * ratio, z * ratio])
    Ra = as_rotation_matrix_fast(R, "R")
    if Ra.size < 9 * BLOCK:
        return rl.axis_angle.log(Ra)
    return _blocked(_log_block, [Ra], (3,), Ra.shape[:-2])


def quaternion_rotate(q, v):
    qa, va = np.asarray(q), np.asarray(v)
    if qa.shape == (4,) and va.shape == (3,) and va.dtype == qa.dtype == np.float64:
        w, ux, uy, uz = _quat1(qa, "q")
        vx, vy, vz = vals = va.tolist()
        _finite(vals, "v")
        tx = 2.0 * (uy * vz - uz * vy)
        ty = 2.0 * (uz * vx - ux * vz)
        tz = 2.0 * (ux * vy - uy * vx)
        return np.array([vx + w * tx + (uy * tz - uz * ty),
                         vy + w * ty + (uz * tx - ux * tz),
                         vz + w * tz + (ux * ty - uy * tx)])
    va = as_array_fast(v, "v", (3,))
    if (qa.dtype == np.float64 and qa.ndim >= 2 and qa.shape[-1] == 4
            and qa.shape[:-1] == va.shape[:-1] and qa.size >= 4 * BLOCK):
        try:
            return _blocked(_rotate_block, [qa, va], (3,), qa.shape[:-1])
        except _Fallback:
            pass
    # broadcasting cases, small batches, bad quaternions: original code
    return rl.quaternion._rotate_unit(as_quaternion_fast(q, "q"), va)


def _q1_mul(p, q):
    pw, px, py, pz = p
    qw, qx, qy, qz = q
    return [pw * qw - px * qx - py * qy - pz * qz,
            pw * qx + px * qw + py * qz - pz * qy,
            pw * qy - px * qz + py * qw + pz * qx,
            pw * qz + px * qy - py * qx + pz * qw]


def euler_to_matrix(angles, seq):
    axes, intrinsic = _euler._parse(seq)
    arr = np.asarray(angles)
    if arr.shape == (3,) and arr.dtype == np.float64:
        vals = arr.tolist()
        _finite(vals, "angles")
        qs = []
        for ang, ax in zip(vals, axes, strict=True):
            e = [math.cos(0.5 * ang), 0.0, 0.0, 0.0]
            e[1 + ax] = math.sin(0.5 * ang)
            qs.append(e)
        if intrinsic:
            q = _q1_mul(_q1_mul(qs[0], qs[1]), qs[2])
        else:
            q = _q1_mul(_q1_mul(qs[2], qs[1]), qs[0])
        return _mat1_from_quat(*q)
    a = as_array_fast(angles, "angles", (3,))
    if a.size < 3 * BLOCK:
        return rl.euler.to_matrix(a, seq)
    return _blocked(_euler_to_matrix_block_factory(axes, intrinsic), [a], (3, 3), a.shape[:-1])


def _wrap1(x):
    # Python's float % has np.remainder's semantics (sign of the divisor).
    return math.pi - (math.pi - x) % (2.0 * math.pi)


def _euler_from_quat1(q, axes, intrinsic):
    """rotlib.euler._from_quaternion for one quaternion, in Python floats."""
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
    lock0 = n_cd <= _euler._LOCK_TOL * n_ab
    lock_pi = n_ab <= _euler._LOCK_TOL * n_cd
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
    out = [_wrap1(first), middle, _wrap1(third)]
    if intrinsic:
        out = out[::-1]
    return np.array(out), lock0 or lock_pi


def euler_from_matrix(R, seq):
    axes, intrinsic = _euler._parse(seq)
    arr = np.asarray(R)
    if arr.shape == (3, 3) and arr.dtype == np.float64:
        angles, locked = _euler_from_quat1(_quat1_from_rot(_rot1(arr, "R")), axes, intrinsic)
    else:
        Ra = as_rotation_matrix_fast(R, "R")
        if Ra.size < 9 * BLOCK:
            return rl.euler.from_matrix(Ra, seq)
        acc: list[int] = []
        angles = _blocked(_euler_from_matrix_block_factory(axes, intrinsic, acc), [Ra], (3,),
                          Ra.shape[:-2])
        locked = np.array(sum(acc) > 0)
    if np.any(locked):
        warnings.warn(f"gimbal lock in {seq!r}: the third angle was set to 0",
                      rl.GimbalLockWarning, stacklevel=2)
    return angles


# ---------------------------------------------------------------------------
# Checks and timings
# ---------------------------------------------------------------------------


def _median_time(fn, number, repeats):
    ts = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        ts.append((time.perf_counter() - t0) / number)
    return statistics.median(ts)


def check(rng) -> None:
    """Blocked paths: bit-identical to rotlib. Single-rotation paths: errors against
    mpmath on the adversarial sets of accuracy.py, next to rotlib's. Same ValueErrors."""
    import accuracy as acc

    # --- blocked paths: bit for bit, on random and (tiled) adversarial data
    items = acc.axis_angle_set(acc.SMALL + acc.NEAR_PI, rng)
    K = np.array([k for k, _ in items])
    TH = np.array([t for _, t in items])
    qa = np.concatenate([np.cos(TH / 2)[:, None], K * np.sin(TH / 2)[:, None]], axis=1)
    lock = np.array(acc.gimbal_angles("ZYX", rng))
    reps = 3 * BLOCK // len(qa) + 1
    qr = rng.standard_normal((3 * BLOCK + 17, 4))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rl.GimbalLockWarning)
        for q in (qr, np.tile(qa, (reps, 1))):
            R = rl.quaternion.to_matrix(q)
            rv = rl.quaternion.to_rotvec(q)
            v = rng.standard_normal((len(q), 3))
            A = np.resize(np.concatenate([lock, v]), (len(q), 3))
            RA = rl.euler.to_matrix(A, "ZYX")
            pairs = [
                (quaternion_to_matrix(q), rl.quaternion.to_matrix(q)),
                (quaternion_from_matrix(R), rl.quaternion.from_matrix(R)),
                (axis_angle_log(R), rl.axis_angle.log(R)),
                (euler_to_matrix(A, "ZYX"), rl.euler.to_matrix(A, "ZYX")),
                (euler_from_matrix(RA, "ZYX"), rl.euler.from_matrix(RA, "ZYX")),
                (quaternion_rotate(q, v), rl.quaternion.rotate(q, v)),
            ]
            for a, b in pairs:
                assert np.array_equal(a, b)
            e = np.abs(axis_angle_exp(rv) - rl.axis_angle.exp(rv)).max()
            # two results each within ~1e-15 of the truth (accuracy: see below)
            assert e <= 2e-15 and (EXP_HALF or e == 0)
    print("blocked paths: bit-identical to rotlib (random and adversarial, "
          f"{len(qr)} and {reps * len(qa)} rotations); exp (half-angle form) within 2e-15 of it")
    # batched exp, half-angle form: accuracy against mpmath on the adversarial set
    rand = rng.standard_normal((300, 3))
    rand *= rng.uniform(0, np.pi, (300, 1)) / np.linalg.norm(rand, axis=1, keepdims=True)
    rv_adv = np.concatenate([np.array([k * t for k, t in items]), rand])
    ref = [acc.mp_qmat(acc.mp_rotvec_quat(x)) for x in rv_adv]
    tiled = np.tile(rv_adv, (reps, 1))
    e_new = max(acc.E(acc.mat_err, axis_angle_exp(tiled)[: len(rv_adv)], ref))
    e_old = max(acc.E(acc.mat_err, rl.axis_angle.exp(rv_adv), ref))
    print(f"batched exp vs mpmath (theta near 0 and pi, mixed-sign axes, random): prototype "
          f"{e_new:.2e}, rotlib {e_old:.2e}")
    assert e_new <= acc.TARGET

    # --- single-rotation paths: accuracy against mpmath, prototype vs rotlib
    q_ref = [acc.mp_axis_angle_quat(k, t) for k, t in items]
    R_ref = [acc.mp_qmat(x) for x in q_ref]
    R_in = [acc.to_float_matrix(x) for x in R_ref]
    qm_ref = [acc.mp_quat_to_mat(x) for x in qa]
    rv_in = K * TH[:, None]
    rv_ref = [acc.mp_qmat(acc.mp_rotvec_quat(x)) for x in rv_in]
    v_in = rng.standard_normal((len(qa), 3))
    e_ref = [acc.mp_qmat(acc.mp_euler_quat(t, "ZYX")) for t in lock]
    e_in = [acc.to_float_matrix(x) for x in e_ref]
    res = {}

    def rec(name, impl, err):
        res.setdefault(name, [0.0, 0.0])
        res[name][impl] = max(res[name][impl], err)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rl.GimbalLockWarning)
        for impl, (q2m, m2q, ex, lg, rot, e2m, m2e) in enumerate([
            (quaternion_to_matrix, quaternion_from_matrix, axis_angle_exp, axis_angle_log,
             quaternion_rotate, euler_to_matrix, euler_from_matrix),
            (rl.quaternion.to_matrix, rl.quaternion.from_matrix, rl.axis_angle.exp,
             rl.axis_angle.log, rl.quaternion.rotate, rl.euler.to_matrix, rl.euler.from_matrix),
        ]):
            for i in range(len(qa)):
                rec("quat -> matrix", impl, acc.mat_err(q2m(qa[i]), qm_ref[i]))
                rec("matrix -> quat", impl, acc.quat_err(m2q(R_in[i]), acc.mp_normalize(
                    [float(c) for c in q_ref[i]])))
                rec("exp", impl, acc.mat_err(ex(rv_in[i]), rv_ref[i]))
                rec("log (rot-angle)", impl, acc.rotvec_err(lg(R_in[i]), R_ref[i]))
                out = rot(qa[i], v_in[i])
                ref = [acc.mp.fsum(qm_ref[i][r][c] * acc.M(v_in[i][c]) for c in range(3))
                       for r in range(3)]
                rec("rotate", impl, max(float(abs(acc.M(out[r]) - ref[r])) for r in range(3)))
            for i in range(len(lock)):
                rec("Euler -> matrix (locks)", impl, acc.mat_err(e2m(lock[i], "ZYX"), e_ref[i]))
                a = m2e(e_in[i], "ZYX")
                rec("matrix -> Euler (locks, rot-angle)", impl, acc.rot_angle_between(
                    acc.mp_qmat(acc.mp_euler_quat(a, "ZYX")), e_ref[i]))
    print("single-rotation paths, worst error vs mpmath on the adversarial sets:")
    print(f"  {'operation':<36} {'prototype':>10} {'rotlib':>10}")
    for k, (a, b) in res.items():
        print(f"  {k:<36} {a:10.2e} {b:10.2e}")
        assert a <= acc.TARGET, k

    # --- the error contract: the same ValueError messages as rotlib
    Rr = rl.quaternion.to_matrix(qr)
    big_bad = Rr.copy()
    big_bad[5, 0, 0] = np.nan
    refl = Rr.copy()
    refl[7] = -refl[7]
    skew = Rr.copy()
    skew[9, 0, 1] += 1e-3
    cases = [
        (quaternion_to_matrix, rl.quaternion.to_matrix, [np.array([np.nan, 0, 0, 1.0]),
                                                         np.zeros(4), np.ones(3),
                                                         np.full((5000, 4), np.inf)]),
        (quaternion_from_matrix, rl.quaternion.from_matrix,
         [big_bad, refl, skew, np.diag([1.0, 1, -1]), np.ones((3, 4)), np.eye(3) * 2]),
        (axis_angle_exp, rl.axis_angle.exp, [np.array([np.inf, 0, 0]), np.ones(4)]),
        (axis_angle_log, rl.axis_angle.log, [big_bad, refl, skew[9]]),
    ]
    for proto, ref, bads in cases:
        for bad in bads:
            msgs = []
            for f in (proto, ref):
                try:
                    f(bad)
                    msgs.append(None)
                except ValueError as exc:
                    msgs.append(str(exc))
            assert msgs[0] is not None and msgs[0] == msgs[1], (proto.__name__, msgs)
    print("error contract: identical ValueError messages on NaN/inf, zero quaternion, "
          "wrong shape, reflection, non-orthogonal (single and batched)")


def timings(rng, repeats=7) -> None:
    from scipy.spatial.transform import Rotation

    n = 10**6
    q = rng.standard_normal((n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    R = rl.quaternion.to_matrix(q)
    rv = rl.quaternion.to_rotvec(q)
    v = rng.standard_normal((n, 3))
    A = rl.euler.from_matrix(R, "ZYX")
    rows = [
        ("quat -> matrix", lambda d: rl.quaternion.to_matrix(d["q"]),
         lambda d: quaternion_to_matrix(d["q"]),
         lambda d: Rotation.from_quat(d["q"], scalar_first=True).as_matrix()),
        ("matrix -> quat", lambda d: rl.quaternion.from_matrix(d["R"]),
         lambda d: quaternion_from_matrix(d["R"]),
         lambda d: Rotation.from_matrix(d["R"]).as_quat(canonical=True, scalar_first=True)),
        ("Euler ZYX -> matrix", lambda d: rl.euler.to_matrix(d["A"], "ZYX"),
         lambda d: euler_to_matrix(d["A"], "ZYX"),
         lambda d: Rotation.from_euler("ZYX", d["A"]).as_matrix()),
        ("matrix -> Euler ZYX", lambda d: rl.euler.from_matrix(d["R"], "ZYX"),
         lambda d: euler_from_matrix(d["R"], "ZYX"),
         lambda d: Rotation.from_matrix(d["R"]).as_euler("ZYX")),
        ("axis-angle exp", lambda d: rl.axis_angle.exp(d["rv"]),
         lambda d: axis_angle_exp(d["rv"]),
         lambda d: Rotation.from_rotvec(d["rv"]).as_matrix()),
        ("axis-angle log", lambda d: rl.axis_angle.log(d["R"]),
         lambda d: axis_angle_log(d["R"]),
         lambda d: Rotation.from_matrix(d["R"]).as_rotvec()),
        ("rotate vectors", lambda d: rl.quaternion.rotate(d["q"], d["v"]),
         lambda d: quaternion_rotate(d["q"], d["v"]),
         lambda d: Rotation.from_quat(d["q"], scalar_first=True).apply(d["v"])),
    ]
    big = {"q": q, "R": R, "rv": rv, "v": v, "A": A}
    one = {k: x[0] for k, x in big.items()}
    head = (f"{'operation':<20} {'N':>7} {'rotlib now':>11} {'prototype':>11} {'SciPy':>11}"
            f" {'proto/now':>9} {'now/SciPy':>9} {'proto/SciPy':>11} {'(CPU)':>7}")
    print(head)
    print("-" * len(head))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for nn, d, number in [(1, one, 2000), (n, big, 1)]:
            for name, f_now, f_new, f_sp in rows:
                fns = [lambda f=f, d=d: f(d) for f in (f_now, f_new, f_sp)]
                for f in fns:
                    f()
                samples = [[], [], []]
                cpus = [[], [], []]
                for _ in range(repeats):  # interleaved
                    for f, s, c in zip(fns, samples, cpus, strict=True):
                        c0 = time.process_time()
                        s.append(_median_time(f, number, 1))
                        c.append(time.process_time() - c0)
                t = [statistics.median(s) for s in samples]
                ct = [statistics.median(c) for c in cpus]
                unit, k = ("us", 1e6) if nn == 1 else ("ms", 1e3)
                print(f"{name:<20} {nn:>7} {t[0] * k:8.2f} {unit} {t[1] * k:8.2f} {unit}"
                      f" {t[2] * k:8.2f} {unit} {t[1] / t[0]:9.2f} {t[0] / t[2]:9.2f}"
                      f" {t[1] / t[2]:11.2f} {ct[1] / ct[2]:7.2f}")


def main() -> int:
    sys.path.insert(0, __file__.rsplit("/", 1)[0])
    rng = np.random.default_rng(1)
    check(rng)
    print()
    timings(rng, repeats=int(sys.argv[1]) if len(sys.argv) > 1 else 7)
    return 0


if __name__ == "__main__":
    sys.exit(main())
