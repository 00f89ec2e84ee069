r"""Kernels of the chordal mean and of Wahba's problem (validated float64 input).

Both problems maximize :math:`\operatorname{tr}(R^\top B)` over :math:`R \in SO(3)`
for a 3x3 matrix :math:`B`: the weighted mean of rotation matrices for the
chordal mean, the weighted sum of outer products :math:`a_i b_i^\top` for
Wahba's problem. The maximizer is the projection of :math:`B` onto SO(3),
computed here by SVD (:func:`project`). The quaternion form of the chordal
mean is the dominant eigenvector of :math:`\sum_i w_i q_i q_i^\top`
(:func:`quaternion_mean`). These work on whole sets, so they have no
Python-float twin for a single rotation.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .. import _numerics
from .._numerics import det3
from .so3 import orthonormalize_polar

F64 = NDArray[np.float64]
EPS = float(np.finfo(np.float64).eps)
GAP_TOL = 64 * EPS
"""Relative gap below which the maximizer is taken as not unique."""


def project(B: F64) -> tuple[F64, F64]:
    r"""Rotation maximizing :math:`\operatorname{tr}(R^\top B)`, and its uniqueness gap.

    With :math:`B = U \Sigma V^\top` and :math:`d = \operatorname{sign}\det(U V^\top)`,
    :math:`R = U \operatorname{diag}(1, 1, d) V^\top`. The maximizer is unique
    exactly when :math:`\sigma_2 + d\,\sigma_3 > 0`; the returned gap is
    :math:`(\sigma_2 + d\,\sigma_3) / \sigma_1` (0 when :math:`B = 0`).

    Returns ``(R, gap)`` with shapes ``(..., 3, 3)`` and ``(...)``.
    """
    # R: Newton's polar iteration (the polar factor is the maximizer when det B > 0, to
    # about an ulp, where LAPACK's factors give a few); the SVD for the other matrices.
    R, _ = orthonormalize_polar(B)
    s = np.linalg.svd(B, compute_uv=False)
    d = np.sign(det3(B))  # sign det(U V^T); where det B = 0, sigma_3 = 0 and d does not matter
    top = s[..., 0]
    gap = np.divide(s[..., 1] + d * s[..., 2], top, out=np.zeros_like(top), where=top > 0)
    return R, gap


def matrix_mean(R: F64, w: F64) -> tuple[F64, F64]:
    """Chordal L2 mean of ``R`` (..., n, 3, 3) with normalized weights ``w`` (..., n)."""
    B = np.einsum("...n,...nij->...ij", w, R)
    return project(B)


def quaternion_mean(q: F64, w: F64) -> tuple[F64, F64]:
    r"""Markley's mean: dominant eigenvector of :math:`K = \sum_i w_i q_i q_i^\top`.

    ``q`` (..., n, 4) unit quaternions, ``w`` (..., n) normalized weights.
    Returns ``(q_mean, gap)``: the eigenvector (sign not fixed) and the
    relative gap :math:`(\lambda_1 - \lambda_2) / \lambda_1` between the two
    largest eigenvalues (the mean is unique exactly when it is positive).
    """
    K = np.einsum("...n,...ni,...nj->...ij", w, q, q)
    lam, vec = np.linalg.eigh(K)
    top = lam[..., 3]
    gap = np.divide(top - lam[..., 2], top, out=np.zeros_like(top), where=top > 0)
    return vec[..., :, 3], gap


def wahba(a: F64, b: F64, w: F64) -> tuple[F64, F64]:
    r"""Weighted Kabsch: the rotation maximizing :math:`\sum_i w_i\, a_i \cdot R b_i`.

    ``a``, ``b`` (..., n, 3), ``w`` (..., n). Returns ``(R, gap)`` as :func:`project`,
    for :math:`B = \sum_i w_i a_i b_i^\top`.
    """
    B = np.einsum("...n,...ni,...nj->...ij", w, a, b)
    return project(B)


def minimal_rotation(a: F64, b: F64) -> F64:
    r"""Smallest rotation turning the direction of ``b`` into that of ``a``, as a matrix.

    ``a``, ``b`` (..., 3), non-zero. Axis :math:`b \times a`, angle
    :math:`\operatorname{atan2}(|\hat b \times \hat a|, \hat b \cdot \hat a)`.
    For exactly opposite directions the axis is :math:`\hat b \times e_k`
    normalized, with :math:`e_k` the coordinate axis of the smallest
    :math:`|b_k|`.
    """
    ua = a / np.linalg.norm(a, axis=-1, keepdims=True)
    ub = b / np.linalg.norm(b, axis=-1, keepdims=True)
    c = np.cross(ub, ua)
    s = np.linalg.norm(c, axis=-1)
    cos = _numerics.dot(ub, ua)
    angle = np.arctan2(s, cos)
    k = np.argmin(np.abs(ub), axis=-1)
    e = np.eye(3)[k]
    perp = np.cross(ub, e)
    perp /= np.linalg.norm(perp, axis=-1, keepdims=True)
    axis = np.where((s > 0)[..., None], c / np.where(s > 0, s, 1.0)[..., None], perp)
    # Rodrigues: R = I + sin(t) K + (1 - cos(t)) K^2, with 1 - cos(t) = 2 sin^2(t/2).
    x, y, z = axis[..., 0], axis[..., 1], axis[..., 2]
    K = np.zeros(axis.shape[:-1] + (3, 3))
    K[..., 0, 1], K[..., 0, 2], K[..., 1, 2] = -z, y, -x
    K[..., 1, 0], K[..., 2, 0], K[..., 2, 1] = z, -y, x
    sin = np.sin(angle)[..., None, None]
    vers = (2.0 * np.sin(0.5 * angle) ** 2)[..., None, None]
    out: F64 = np.eye(3) + sin * K + vers * np.matmul(K, K)
    return out


def rms_residual(a: F64, b: F64, R: F64, w: F64) -> F64:
    r"""Weighted RMS of :math:`|a_i - R b_i|` over the set axis (weights ``w`` sum to 1)."""
    res = a - np.einsum("...ij,...nj->...ni", R, b)
    out: F64 = np.sqrt(np.einsum("...n,...n->...", w, _numerics.sq_norm(res)))
    return out
